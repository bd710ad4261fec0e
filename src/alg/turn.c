/* turn.c - turning functions and the Arkin et al. 1991 metric (see turn.h). */
#include "turn.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "../core/alloc.h"

#define TURN_2PI (2.0 * M_PI)

void
turn_free(TurnFn *t)
{
    if (t) {
        alloc_free(t->s);
        alloc_free(t->theta);
        alloc_free(t->turn);
        memset(t, 0, sizeof *t);
    }
}

static double
turn_angle(double ax, double ay, double bx, double by)
{
    return atan2(ax * by - ay * bx, ax * bx + ay * by);
}

int
turn_from_polygon(TurnFn *out, const double *xy, int n, Err *e)
{
    memset(out, 0, sizeof *out);
    if (n < 3 || n > TURN_MAX_VERTS) {
        return err_set(e, ERR_RANGE, "a turning function needs 3..%d vertices (got %d)",
                       TURN_MAX_VERTS, n);
    }
    double *p = alloc_array((size_t)n * 2, sizeof *p, "polygon", e);
    if (!p) {
        return ERR_NOMEM;
    }
    int m = 0;
    double area = 0.0;
    for (int i = 0; i < n; i++) {
        if (!isfinite(xy[2 * i]) || !isfinite(xy[2 * i + 1])) {
            alloc_free(p);
            return err_set(e, ERR_RANGE, "polygon vertex %d is not finite", i);
        }
        if (m > 0 && xy[2 * i] == p[2 * m - 2] && xy[2 * i + 1] == p[2 * m - 1]) {
            continue;
        }
        p[2 * m] = xy[2 * i];
        p[2 * m + 1] = xy[2 * i + 1];
        m++;
    }
    while (m > 1 && p[0] == p[2 * m - 2] && p[1] == p[2 * m - 1]) {
        m--;
    }
    for (int i = 0; i < m; i++) {
        int j = (i + 1) % m;
        area += p[2 * i] * p[2 * j + 1] - p[2 * j] * p[2 * i + 1];
    }
    if (m < 3 || !(fabs(area) > 0)) {
        alloc_free(p);
        return err_set(e, ERR_RANGE, "the polygon has %d distinct vertices and no area", m);
    }
    if (area < 0) {
        for (int i = 0, j = m - 1; i < j; i++, j--) {
            double tx = p[2 * i], ty = p[2 * i + 1];
            p[2 * i] = p[2 * j];
            p[2 * i + 1] = p[2 * j + 1];
            p[2 * j] = tx;
            p[2 * j + 1] = ty;
        }
    }
    /* drop vertices where the direction does not change (they add no step) */
    int k = 0;
    for (int i = 0; i < m; i++) {
        int a = (i + m - 1) % m, b = (i + 1) % m;
        double t = turn_angle(p[2 * i] - p[2 * a], p[2 * i + 1] - p[2 * a + 1],
                              p[2 * b] - p[2 * i], p[2 * b + 1] - p[2 * i + 1]);
        if (fabs(t) > 1e-12) {
            p[2 * k] = p[2 * i];
            p[2 * k + 1] = p[2 * i + 1];
            k++;
        }
    }
    m = k;
    if (m < 3) {
        alloc_free(p);
        return err_set(e, ERR_RANGE, "the polygon has fewer than 3 corners");
    }
    out->s = alloc_array((size_t)m, sizeof(double), "turning function", e);
    out->theta = alloc_array((size_t)m, sizeof(double), "turning function", e);
    out->turn = alloc_array((size_t)m, sizeof(double), "turning function", e);
    if (!out->s || !out->theta || !out->turn) {
        alloc_free(p);
        turn_free(out);
        return ERR_NOMEM;
    }
    double per = 0.0;
    for (int i = 0; i < m; i++) {
        int j = (i + 1) % m;
        out->s[i] = per;
        per += hypot(p[2 * j] - p[2 * i], p[2 * j + 1] - p[2 * i + 1]);
    }
    double total = 0.0;
    for (int i = 0; i < m; i++) {
        int a = (i + m - 1) % m, b = (i + 1) % m;
        out->turn[i] = turn_angle(p[2 * i] - p[2 * a], p[2 * i + 1] - p[2 * a + 1],
                                  p[2 * b] - p[2 * i], p[2 * b + 1] - p[2 * i + 1]);
        total += out->turn[i];
        out->s[i] /= per;
    }
    if (fabs(total - TURN_2PI) > 1e-6) {
        alloc_free(p);
        turn_free(out);
        return err_set(e, ERR_RANGE, "the polygon turns %.4g times around, not once; a turning "
                       "function needs a simple polygon", total / TURN_2PI);
    }
    out->theta[0] = atan2(p[3] - p[1], p[2] - p[0]);
    for (int i = 1; i < m; i++) {
        out->theta[i] = out->theta[i - 1] + out->turn[i];
    }
    /* keep the wrap consistent: the jump at vertex 0 closes the loop to 2 pi */
    out->turn[0] = out->theta[0] + TURN_2PI - out->theta[m - 1];
    out->n = m;
    double integ = 0.0;
    for (int i = 0; i < m; i++) {
        double len = (i + 1 < m ? out->s[i + 1] : 1.0) - out->s[i];
        integ += out->theta[i] * len;
    }
    out->integral = integ;
    alloc_free(p);
    return ERR_OK;
}

int
turn_hist_polygon(double **xy, int *n, const double *count, int bins, Err *e)
{
    if (bins < 1 || bins > TURN_MAX_VERTS - 8) {
        return err_set(e, ERR_RANGE, "a histogram polygon needs 1..%d bins (got %d)",
                       TURN_MAX_VERTS - 8, bins);
    }
    double peak = 0.0;
    for (int b = 0; b < bins; b++) {
        if (!(count[b] >= 0) || !isfinite(count[b])) {
            return err_set(e, ERR_RANGE, "histogram bin %d holds %g; counts must be >= 0", b,
                           count[b]);
        }
        peak = count[b] > peak ? count[b] : peak;
    }
    if (!(peak > 0)) {
        return err_set(e, ERR_RANGE, "the histogram is empty (every bin is zero)");
    }
    double *p = alloc_array((size_t)bins + 4, 2 * sizeof *p, "histogram polygon", e);
    if (!p) {
        return ERR_NOMEM;
    }
    int k = 0;
    p[k++] = 0.0;
    p[k++] = -TURN_PLINTH;
    p[k++] = 1.0;
    p[k++] = -TURN_PLINTH;
    p[k++] = 1.0;
    p[k++] = count[bins - 1] / peak;
    for (int b = bins - 1; b >= 0; b--) {
        p[k++] = (b + 0.5) / bins;
        p[k++] = count[b] / peak;
    }
    p[k++] = 0.0;
    p[k++] = count[0] / peak;
    *xy = p;
    *n = k / 2;
    return ERR_OK;
}

/* Theta_A(u) for u in [0, 2): the step containing u, lifted by 2 pi past 1. */
double
turn_sq_at(const TurnFn *a, const TurnFn *b, double t)
{
    /* f(s) = Theta_A(s + t): steps starting at s_k - t (s_k >= t), then at
     * s_k + 1 - t (s_k < t) lifted by 2 pi; merged with g's steps */
    int k0 = 0;
    while (k0 < a->n && a->s[k0] < t) {
        k0++;
    }
    int na = a->n;
    double fv = k0 > 0 ? a->theta[k0 - 1] : a->theta[na - 1] - TURN_2PI;
    int ia = 0;          /* next f step, 0 .. na-1 in shifted order */
    int jb = 1;          /* next g step */
    double gv = b->theta[0], pos = 0.0, sum = 0.0;
    for (;;) {
        double fa = 2.0, gb = 2.0;
        if (ia < na) {
            int k = (k0 + ia) % na;
            fa = k >= k0 ? a->s[k] - t : a->s[k] + 1.0 - t;
        }
        if (jb < b->n) {
            gb = b->s[jb];
        }
        double nx = fa < gb ? fa : gb;
        if (nx > 1.0) {
            nx = 1.0;
        }
        double d = fv - gv;
        sum += d * d * (nx - pos);
        pos = nx;
        if (pos >= 1.0) {
            break;
        }
        if (fa <= gb) {
            int k = (k0 + ia) % na;
            fv = a->theta[k] + (k >= k0 ? 0.0 : TURN_2PI);
            ia++;
        } else {
            gv = b->theta[jb];
            jb++;
        }
    }
    return sum;
}

typedef struct TurnEvent {
    double t, dslope;
} TurnEvent;

static int
turn_cmp_event(const void *x, const void *y)
{
    double a = ((const TurnEvent *)x)->t, b = ((const TurnEvent *)y)->t;
    return (a > b) - (a < b);
}

static double
turn_event_t(double sa, double sb)
{
    double t = sa - sb;
    return t < 0 ? t + 1.0 : t;
}

static void
turn_best(TurnMatch *out, const TurnFn *a, const TurnFn *b, double F, double t)
{
    double c = a->integral - b->integral + TURN_2PI * t;
    double h = F - c * c;
    if (h < out->dist) {
        out->dist = h;
        out->shift = t;
        out->rotation = -c;
    }
}

static void
turn_finish(TurnMatch *out)
{
    out->dist = sqrt(out->dist > 0 ? out->dist : 0.0);
    out->metric = turn_normalise(out->dist);
}

static int
turn_check(const TurnFn *a, const TurnFn *b, Err *e)
{
    if (a->n < 3 || b->n < 3) {
        return err_set(e, ERR_RANGE, "turning functions need at least 3 steps");
    }
    if ((double)a->n * (double)b->n > TURN_MAX_EVENTS) {
        return err_set(e, ERR_RANGE, "%d x %d vertices give more than %d events", a->n, b->n,
                       TURN_MAX_EVENTS);
    }
    return ERR_OK;
}

int
turn_distance(TurnMatch *out, const TurnFn *a, const TurnFn *b, Err *e)
{
    int rc = turn_check(a, b, e);
    if (rc) {
        return rc;
    }
    size_t ne = (size_t)a->n * (size_t)b->n;
    TurnEvent *ev = alloc_array(ne, sizeof *ev, "turning-function events", e);
    if (!ev) {
        return ERR_NOMEM;
    }
    size_t k = 0;
    for (int i = 0; i < a->n; i++) {
        for (int j = 0; j < b->n; j++) {
            double t = turn_event_t(a->s[i], b->s[j]);
            if (t > 0.0 && t < 1.0) {
                ev[k].t = t;
                ev[k].dslope = 2.0 * a->turn[i] * b->turn[j];
                k++;
            }
        }
    }
    qsort(ev, k, sizeof *ev, turn_cmp_event);
    /* slope of F at t = 0+: each step of A, just left of its vertex, sees
     * h- = Theta_A(s_i-) - Theta_B(s_i-) and adds turn_i (2 h- + turn_i) */
    double slope = 0.0;
    int j = 0;
    for (int i = 0; i < a->n; i++) {
        double hm;
        if (i == 0) {
            hm = a->theta[a->n - 1] - b->theta[b->n - 1];
        } else {
            while (j + 1 < b->n && b->s[j + 1] < a->s[i]) {
                j++;
            }
            hm = a->theta[i - 1] - b->theta[j];
        }
        slope += a->turn[i] * (2.0 * hm + a->turn[i]);
    }
    double F = turn_sq_at(a, b, 0.0), tp = 0.0;
    out->dist = INFINITY;
    turn_best(out, a, b, F, 0.0);
    for (size_t q = 0; q < k; q++) {
        F += slope * (ev[q].t - tp);
        tp = ev[q].t;
        slope += ev[q].dslope;
        turn_best(out, a, b, F, tp);
    }
    alloc_free(ev);
    turn_finish(out);
    return ERR_OK;
}

int
turn_distance_brute(TurnMatch *out, const TurnFn *a, const TurnFn *b, Err *e)
{
    int rc = turn_check(a, b, e);
    if (rc) {
        return rc;
    }
    out->dist = INFINITY;
    turn_best(out, a, b, turn_sq_at(a, b, 0.0), 0.0);
    for (int i = 0; i < a->n; i++) {
        for (int j = 0; j < b->n; j++) {
            double t = turn_event_t(a->s[i], b->s[j]);
            if (t > 0.0 && t < 1.0) {
                turn_best(out, a, b, turn_sq_at(a, b, t), t);
            }
        }
    }
    turn_finish(out);
    return ERR_OK;
}

double
turn_normalise(double dist)
{
    double m = dist / (0.5 * M_PI);
    return m < 1.0 ? (m > 0.0 ? m : 0.0) : 1.0;
}
