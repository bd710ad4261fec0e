#include "bspline.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/alloc.h"

void
bspline_free(BSpline *s)
{
    if (s) {
        alloc_free(s->pt);
        alloc_free(s->ctl);
        alloc_free(s->coef);
        alloc_free(s);
    }
}

/* Solves C_{i-1} + 4 C_i + C_{i+1} = r_i (cyclic) for one coordinate with
 * Sherman-Morrison: A = B + u v^T, B tridiagonal with the corners folded
 * into its first and last diagonal entries.  w holds 3n scratch doubles. */
static void
bspline_cyclic_solve(double *x, const double *r, int n, double *w)
{
    const double gamma = -4.0;
    double *c = w, *y = w + n, *z = w + 2 * n;
    /* Thomas algorithm on B (diag 4, with B00 = 4 - gamma, Bnn = 4 - 1/gamma),
     * solving B y = r and B z = u at once (u = gamma e_0 + e_{n-1}). */
    double diag0 = 4.0 - gamma, diagn = 4.0 - 1.0 / gamma;
    double b = diag0;
    c[0] = 1.0 / b;
    y[0] = r[0] / b;
    z[0] = gamma / b;
    for (int i = 1; i < n; i++) {
        double di = i == n - 1 ? diagn : 4.0;
        double m = di - c[i - 1];
        c[i] = 1.0 / m;
        double ui = i == n - 1 ? 1.0 : 0.0;
        y[i] = (r[i] - y[i - 1]) / m;
        z[i] = (ui - z[i - 1]) / m;
    }
    for (int i = n - 2; i >= 0; i--) {
        y[i] -= c[i] * y[i + 1];
        z[i] -= c[i] * z[i + 1];
    }
    double vy = y[0] + y[n - 1] / gamma, vz = z[0] + z[n - 1] / gamma;
    double f = vy / (1.0 + vz);
    for (int i = 0; i < n; i++) {
        x[i] = y[i] - f * z[i];
    }
}

int
bspline_points_clean(double *dst, int *m_out, const double *xy, int n, const char *what, Err *e)
{
    *m_out = 0;
    if (n < 3) {
        return err_set(e, ERR_RANGE, "%s needs at least 3 points, got %d", what, n);
    }
    if (n > BSPLINE_MAX_POINTS) {
        return err_set(e, ERR_RANGE, "%s takes at most %d points, got %d", what,
                       BSPLINE_MAX_POINTS, n);
    }
    double lo[2] = { INFINITY, INFINITY }, hi[2] = { -INFINITY, -INFINITY };
    for (int i = 0; i < n; i++) {
        for (int k = 0; k < 2; k++) {
            double v = xy[2 * i + k];
            if (!isfinite(v)) {
                return err_set(e, ERR_RANGE, "point %d of %s is not finite", i + 1, what);
            }
            lo[k] = v < lo[k] ? v : lo[k];
            hi[k] = v > hi[k] ? v : hi[k];
        }
    }
    double ext = fmax(hi[0] - lo[0], hi[1] - lo[1]);
    double tol = 1e-9 * (ext > 0 ? ext : 1.0);
    /* drop consecutive repeats, then closing copies of the first point */
    int m = 0;
    for (int i = 0; i < n; i++) {
        const double *p = xy + 2 * i;
        if (m > 0 && fabs(p[0] - dst[2 * m - 2]) <= tol && fabs(p[1] - dst[2 * m - 1]) <= tol) {
            continue;
        }
        dst[2 * m] = p[0];
        dst[2 * m + 1] = p[1];
        m++;
    }
    while (m > 1 && fabs(dst[0] - dst[2 * m - 2]) <= tol
           && fabs(dst[1] - dst[2 * m - 1]) <= tol) {
        m--;
    }
    if (m < 3) {
        return err_set(e, ERR_RANGE, "%s needs at least 3 distinct points, got %d (repeated "
                       "points are dropped)", what, m);
    }
    /* collinear: every point within tol of the line from P_0 to the farthest point */
    int far = 0;
    double fd = 0;
    for (int i = 1; i < m; i++) {
        double dx = dst[2 * i] - dst[0], dy = dst[2 * i + 1] - dst[1];
        if (dx * dx + dy * dy > fd) {
            fd = dx * dx + dy * dy;
            far = i;
        }
    }
    double lx = dst[2 * far] - dst[0], ly = dst[2 * far + 1] - dst[1];
    double len = sqrt(fd), maxd = 0;
    for (int i = 1; i < m; i++) {
        double dx = dst[2 * i] - dst[0], dy = dst[2 * i + 1] - dst[1];
        maxd = fmax(maxd, fabs(lx * dy - ly * dx) / len);
    }
    if (maxd <= tol) {
        return err_set(e, ERR_RANGE, "the %d points of %s lie on one line, so it would "
                       "enclose no area", m, what);
    }
    *m_out = m;
    return ERR_OK;
}

int
bspline_fit(BSpline **out, const double *xy, int n, Err *e)
{
    *out = NULL;
    if (n < 3 || n > BSPLINE_MAX_POINTS) {
        int m;
        return bspline_points_clean(NULL, &m, xy, n, "a closed b-spline", e);
    }
    BSpline *s = alloc_zero(1, sizeof *s, "b-spline", e);
    if (!s) {
        return ERR_NOMEM;
    }
    s->pt = alloc_array((size_t)n, 2 * sizeof(double), "b-spline points", e);
    if (!s->pt) {
        bspline_free(s);
        return ERR_NOMEM;
    }
    int m, rc = bspline_points_clean(s->pt, &m, xy, n, "a closed b-spline", e);
    if (rc) {
        bspline_free(s);
        return rc;
    }
    s->n = m;
    s->ctl = alloc_array((size_t)m, 2 * sizeof(double), "b-spline control points", e);
    s->coef = alloc_array((size_t)m, 8 * sizeof(double), "b-spline coefficients", e);
    double *w = alloc_array((size_t)m, 6 * sizeof(double), "b-spline scratch", e);
    if (!s->ctl || !s->coef || !w) {
        alloc_free(w);
        bspline_free(s);
        return ERR_NOMEM;
    }
    double *r = w + 3 * m, *x = w + 4 * m;
    for (int k = 0; k < 2; k++) {
        for (int i = 0; i < m; i++) {
            r[i] = 6.0 * s->pt[2 * i + k];
        }
        bspline_cyclic_solve(x, r, m, w);
        for (int i = 0; i < m; i++) {
            s->ctl[2 * i + k] = x[i];
        }
    }
    alloc_free(w);
    for (int i = 0; i < m; i++) {
        int im = (i + m - 1) % m, i1 = (i + 1) % m, i2 = (i + 2) % m;
        for (int k = 0; k < 2; k++) {
            double c0 = s->ctl[2 * im + k], c1 = s->ctl[2 * i + k];
            double c2 = s->ctl[2 * i1 + k], c3 = s->ctl[2 * i2 + k];
            double *q = s->coef + 8 * i + 4 * k;
            q[0] = (c0 + 4.0 * c1 + c2) / 6.0;
            q[1] = (c2 - c0) / 2.0;
            q[2] = (c0 - 2.0 * c1 + c2) / 2.0;
            q[3] = (-c0 + 3.0 * c1 - 3.0 * c2 + c3) / 6.0;
        }
    }
    *out = s;
    return ERR_OK;
}

void
bspline_piece(const BSpline *s, int i, double cx[4], double cy[4])
{
    memcpy(cx, s->coef + 8 * i, 4 * sizeof(double));
    memcpy(cy, s->coef + 8 * i + 4, 4 * sizeof(double));
}

void
bspline_eval_piece(const BSpline *s, int i, double t, double p[2], double d1[2], double d2[2])
{
    for (int k = 0; k < 2; k++) {
        const double *q = s->coef + 8 * i + 4 * k;
        if (p) {
            p[k] = q[0] + t * (q[1] + t * (q[2] + t * q[3]));
        }
        if (d1) {
            d1[k] = q[1] + t * (2.0 * q[2] + t * 3.0 * q[3]);
        }
        if (d2) {
            d2[k] = 2.0 * q[2] + 6.0 * q[3] * t;
        }
    }
}

void
bspline_eval(const BSpline *s, double u, double p[2], double d1[2], double d2[2])
{
    double f = floor(u);
    double i = fmod(f, (double)s->n);
    if (i < 0) {
        i += s->n;
    }
    bspline_eval_piece(s, (int)i, u - f, p, d1, d2);
}

int
bspline_sample(const BSpline *s, int per_piece, double **xy, int *n_out, Err *e)
{
    *xy = NULL;
    *n_out = 0;
    if (per_piece < 1 || per_piece > 4096) {
        return err_set(e, ERR_RANGE, "b-spline samples per piece must be 1..4096, not %d",
                       per_piece);
    }
    size_t m = (size_t)s->n * (size_t)per_piece;
    if (m > 1u << 26) {
        return err_set(e, ERR_RANGE, "b-spline sampling would need %zu points", m);
    }
    double *o = alloc_array(m, 2 * sizeof(double), "b-spline samples", e);
    if (!o) {
        return ERR_NOMEM;
    }
    size_t k = 0;
    for (int i = 0; i < s->n; i++) {
        for (int j = 0; j < per_piece; j++, k++) {
            bspline_eval_piece(s, i, (double)j / per_piece, o + 2 * k, NULL, NULL);
        }
    }
    *xy = o;
    *n_out = (int)m;
    return ERR_OK;
}

int
bspline_samples_for_step(const BSpline *s, double step)
{
    /* the fastest |S'(t)| (checked on 64 points per piece plus a margin for
     * between them) bounds the distance covered by a parameter step */
    double vmax = 0;
    for (int i = 0; i < s->n; i++) {
        for (int j = 0; j <= 64; j++) {
            double d[2];
            bspline_eval_piece(s, i, j / 64.0, NULL, d, NULL);
            vmax = fmax(vmax, hypot(d[0], d[1]));
        }
    }
    double k = step > 0 ? ceil(1.01 * vmax / step) : 4096;
    return k < 4 ? 4 : (k > 4096 ? 4096 : (int)k);
}

/* sign of the cross product (b - a) x (c - a) */
static int
bspline_orient(const double *a, const double *b, const double *c)
{
    double v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    return (v > 0) - (v < 0);
}

static bool
bspline_on_seg(const double *a, const double *b, const double *p)
{
    return fmin(a[0], b[0]) <= p[0] && p[0] <= fmax(a[0], b[0]) && fmin(a[1], b[1]) <= p[1]
           && p[1] <= fmax(a[1], b[1]);
}

static bool
bspline_seg_cross(const double *a, const double *b, const double *c, const double *d)
{
    int o1 = bspline_orient(a, b, c), o2 = bspline_orient(a, b, d);
    int o3 = bspline_orient(c, d, a), o4 = bspline_orient(c, d, b);
    if (o1 != o2 && o3 != o4 && o1 * o2 <= 0 && o3 * o4 <= 0) {
        if (o1 && o2 && o3 && o4) {
            return true;
        }
    }
    return (o1 == 0 && bspline_on_seg(a, b, c)) || (o2 == 0 && bspline_on_seg(a, b, d))
           || (o3 == 0 && bspline_on_seg(c, d, a)) || (o4 == 0 && bspline_on_seg(c, d, b));
}

/* Adjacent edges a-b, b-c overlap when they fold back along one line. */
static bool
bspline_fold(const double *a, const double *b, const double *c)
{
    if (bspline_orient(a, b, c) != 0) {
        return false;
    }
    double dot = (a[0] - b[0]) * (c[0] - b[0]) + (a[1] - b[1]) * (c[1] - b[1]);
    return dot > 0;
}

typedef struct BsplineEdge {
    double lo, hi;
    int k;
} BsplineEdge;

static int
bspline_edge_cmp(const void *pa, const void *pb)
{
    const BsplineEdge *a = pa, *b = pb;
    return (a->lo > b->lo) - (a->lo < b->lo);
}

bool
bspline_poly_self_intersects(const double *xy, int n, int *ea, int *eb)
{
    if (n < 3) {
        return false;
    }
    for (int k = 0; k < n; k++) {
        const double *a = xy + 2 * ((k + n - 1) % n), *b = xy + 2 * k, *c = xy + 2 * ((k + 1) % n);
        if (bspline_fold(a, b, c)) {
            if (ea) {
                *ea = (k + n - 1) % n;
            }
            if (eb) {
                *eb = k;
            }
            return true;
        }
    }
    /* sweep over x: only edges whose x ranges overlap are compared */
    Err e;
    BsplineEdge *ed = alloc_array((size_t)n, sizeof *ed, "polygon edges", &e);
    if (!ed) {
        return false;
    }
    for (int k = 0; k < n; k++) {
        double x0 = xy[2 * k], x1 = xy[2 * ((k + 1) % n)];
        ed[k].lo = fmin(x0, x1);
        ed[k].hi = fmax(x0, x1);
        ed[k].k = k;
    }
    qsort(ed, (size_t)n, sizeof *ed, bspline_edge_cmp);
    bool hit = false;
    for (int i = 0; i < n && !hit; i++) {
        int ki = ed[i].k;
        const double *a = xy + 2 * ki, *b = xy + 2 * ((ki + 1) % n);
        double ylo = fmin(a[1], b[1]), yhi = fmax(a[1], b[1]);
        for (int j = i + 1; j < n && ed[j].lo <= ed[i].hi; j++) {
            int kj = ed[j].k;
            int dk = abs(ki - kj);
            if (dk == 1 || dk == n - 1) {
                continue; /* neighbours share a vertex; folds were checked above */
            }
            const double *c = xy + 2 * kj, *d = xy + 2 * ((kj + 1) % n);
            if (fmax(c[1], d[1]) < ylo || fmin(c[1], d[1]) > yhi) {
                continue;
            }
            if (bspline_seg_cross(a, b, c, d)) {
                if (ea) {
                    *ea = ki < kj ? ki : kj;
                }
                if (eb) {
                    *eb = ki < kj ? kj : ki;
                }
                hit = true;
                break;
            }
        }
    }
    alloc_free(ed);
    return hit;
}

bool
bspline_self_intersects(const BSpline *s, int per_piece, int *piece_a, int *piece_b)
{
    double *xy;
    int m, ea, eb;
    Err e;
    if (bspline_sample(s, per_piece, &xy, &m, &e)) {
        return false;
    }
    bool hit = bspline_poly_self_intersects(xy, m, &ea, &eb);
    alloc_free(xy);
    if (hit) {
        if (piece_a) {
            *piece_a = ea / per_piece;
        }
        if (piece_b) {
            *piece_b = eb / per_piece;
        }
    }
    return hit;
}
