/* csection.c - open natural cubic spline (chord-length parameter) and its sweep.
 * The conventions are in csection.h. */
#include "csection.h"

#include <math.h>
#include <string.h>

#include "../core/alloc.h"
#include "../core/orient.h"
#include "section.h"

#define CSECTION_CHORDS 64   /* chords a piece for the arc-length table */

void
csection_opts_default(CSectOpts *o)
{
    memset(o, 0, sizeof *o);
}

void
csection_free(CSection *cs)
{
    if (!cs) {
        return;
    }
    img_free(cs->img);
    alloc_free(cs->pos);
    alloc_free(cs->pt);
    alloc_free(cs->knot);
    alloc_free(cs->m2);
    alloc_free(cs);
}

void
csection_curve_at(const CSection *cs, double t, double p[3])
{
    int n = cs->n_points;
    const double *k = cs->knot;
    t = t < 0 ? 0 : (t > k[n - 1] ? k[n - 1] : t);
    int lo = 0, hi = n - 2;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (k[mid] <= t) {
            lo = mid;
        } else {
            hi = mid - 1;
        }
    }
    int i = lo;
    double h = k[i + 1] - k[i], a = (k[i + 1] - t) / h, b = (t - k[i]) / h;
    for (int j = 0; j < 3; j++) {
        double y0 = cs->pt[3 * i + j], y1 = cs->pt[3 * (i + 1) + j];
        double m0 = cs->m2[3 * i + j], m1 = cs->m2[3 * (i + 1) + j];
        p[j] = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
    }
}

/* Natural end conditions: M_0 = M_{n-1} = 0; the inner rows by the Thomas
 * algorithm (diagonally dominant, no pivoting needed). */
static int
cs_fit(CSection *cs, Err *e)
{
    int n = cs->n_points;
    memset(cs->m2, 0, 3 * (size_t)n * sizeof(double));
    if (n < 3) {
        return ERR_OK;
    }
    double *cp = alloc_array((size_t)n, sizeof(double), "curve spline", e);
    double *dp = alloc_array(3 * (size_t)n, sizeof(double), "curve spline", e);
    if (!cp || !dp) {
        alloc_free(cp);
        alloc_free(dp);
        return ERR_NOMEM;
    }
    const double *k = cs->knot;
    for (int i = 1; i < n - 1; i++) {
        double h0 = k[i] - k[i - 1], h1 = k[i + 1] - k[i];
        double a = h0, b = 2 * (h0 + h1), c = h1;
        double den = b - (i > 1 ? a * cp[i - 1] : 0);
        cp[i] = c / den;
        for (int j = 0; j < 3; j++) {
            double r = 6 * ((cs->pt[3 * (i + 1) + j] - cs->pt[3 * i + j]) / h1 -
                            (cs->pt[3 * i + j] - cs->pt[3 * (i - 1) + j]) / h0);
            dp[3 * i + j] = (r - (i > 1 ? a * dp[3 * (i - 1) + j] : 0)) / den;
        }
    }
    for (int i = n - 2; i >= 1; i--) {
        for (int j = 0; j < 3; j++) {
            cs->m2[3 * i + j] = dp[3 * i + j] - (i < n - 2 ? cp[i] * cs->m2[3 * (i + 1) + j] : 0);
        }
    }
    alloc_free(cp);
    alloc_free(dp);
    return ERR_OK;
}

bool
csection_folds(const CSection *cs)
{
    int n = cs->n_points, ns = (n - 1) * CSECTION_CHORDS;
    double *dir = alloc_array((size_t)ns, 3 * sizeof(double), "curve directions", NULL);
    if (!dir) {
        return false;
    }
    double prev[3], cur[3];
    csection_curve_at(cs, 0, prev);
    for (int s = 0; s < ns; s++) {
        csection_curve_at(cs, cs->knot[n - 1] * (s + 1) / ns, cur);
        double d[3] = { cur[0] - prev[0], cur[1] - prev[1], cur[2] - prev[2] };
        double l = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (int j = 0; j < 3; j++) {
            dir[3 * s + j] = l > 0 ? d[j] / l : 0;
        }
        memcpy(prev, cur, sizeof prev);
    }
    /* a turn of more than 120 degrees within one piece's worth of chords */
    bool fold = false;
    for (int s = 0; s < ns && !fold; s++) {
        for (int t = s + 1; t < ns && t <= s + CSECTION_CHORDS && !fold; t++) {
            fold = dir[3 * s] * dir[3 * t] + dir[3 * s + 1] * dir[3 * t + 1] +
                   dir[3 * s + 2] * dir[3 * t + 2] < -0.5;
        }
    }
    alloc_free(dir);
    return fold;
}

int
csection_extract(CSection **out, Vol *v, const Img *slice, const double *xy, int n,
                 const CSectOpts *o, Progress *pg, Err *e)
{
    *out = NULL;
    CSectOpts od;
    if (!o) {
        csection_opts_default(&od);
        o = &od;
    }
    if (!slice->has_pos) {
        return err_set(e, ERR_RANGE, "curved section: the slice has no patient positions");
    }
    if (n < 2) {
        return err_set(e, ERR_RANGE, "curved section: %d point given; a curve needs at least 2",
                       n);
    }
    if (n > CSECTION_MAX_POINTS) {
        return err_set(e, ERR_RANGE, "curved section: %d points; at most %d", n,
                       CSECTION_MAX_POINTS);
    }
    if (!isfinite(o->spacing) || o->spacing < 0 || !isfinite(o->depth) || o->depth < 0) {
        return err_set(e, ERR_RANGE, "curved section: spacing %g and depth %g mm must be "
                       "positive numbers", o->spacing, o->depth);
    }
    for (int i = 0; i < 2 * n; i++) {
        if (!isfinite(xy[i])) {
            return err_set(e, ERR_RANGE, "curved section: point %d is not finite", i / 2 + 1);
        }
    }
    Mat4 inv;
    if (!mat4_invert(&inv, &v->ijk_to_ras)) {
        return err_set(e, ERR_RANGE, "curved section: the volume's matrix is singular");
    }
    CSection *cs = alloc_zero(1, sizeof *cs, "curved section", e);
    if (!cs) {
        return ERR_NOMEM;
    }
    int rc = ERR_NOMEM;
    cs->pt = alloc_array(3 * (size_t)n, sizeof(double), "curve points", e);
    cs->knot = alloc_array((size_t)n, sizeof(double), "curve knots", e);
    cs->m2 = alloc_array(3 * (size_t)n, sizeof(double), "curve spline", e);
    if (!cs->pt || !cs->knot || !cs->m2) {
        goto fail;
    }
    double ext = 0;
    for (int i = 0; i < 3; i++) {
        ext += fabs(slice->ux[i]) * slice->w + fabs(slice->uy[i]) * slice->h;
    }
    int m = 0;
    for (int i = 0; i < n; i++) {
        double p[3];
        for (int j = 0; j < 3; j++) {
            p[j] = slice->org[j] + xy[2 * i] * slice->ux[j] + xy[2 * i + 1] * slice->uy[j];
        }
        double dl = 0;
        if (m > 0) {
            double *q = cs->pt + 3 * (m - 1);
            dl = sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                      (p[2] - q[2]) * (p[2] - q[2]));
            if (dl <= 1e-9 * (ext + 1)) {
                continue;   /* a repeated point: dropped */
            }
        }
        memcpy(cs->pt + 3 * m, p, sizeof p);
        cs->knot[m] = m ? cs->knot[m - 1] + dl : 0;
        m++;
    }
    cs->n_points = m;
    if (m < 2) {
        rc = err_set(e, ERR_RANGE, "curved section: the %d points are all the same; a curve "
                     "needs 2 distinct points", n);
        goto fail;
    }
    if ((rc = cs_fit(cs, e))) {
        goto fail;
    }
    /* arc-length table */
    int ns = (m - 1) * CSECTION_CHORDS;
    double *tab_t = alloc_array((size_t)ns + 1, sizeof(double), "curve table", e);
    double *tab_s = alloc_array((size_t)ns + 1, sizeof(double), "curve table", e);
    if (!tab_t || !tab_s) {
        alloc_free(tab_t);
        alloc_free(tab_s);
        rc = ERR_NOMEM;
        goto fail;
    }
    double prev[3], cur[3];
    csection_curve_at(cs, 0, prev);
    tab_t[0] = tab_s[0] = 0;
    for (int s = 1; s <= ns; s++) {
        int piece = (s - 1) / CSECTION_CHORDS, sub = (s - 1) % CSECTION_CHORDS + 1;
        double t = cs->knot[piece] + (cs->knot[piece + 1] - cs->knot[piece]) * sub /
                   CSECTION_CHORDS;
        csection_curve_at(cs, t, cur);
        tab_t[s] = t;
        tab_s[s] = tab_s[s - 1] + sqrt((cur[0] - prev[0]) * (cur[0] - prev[0]) +
                                       (cur[1] - prev[1]) * (cur[1] - prev[1]) +
                                       (cur[2] - prev[2]) * (cur[2] - prev[2]));
        memcpy(prev, cur, sizeof prev);
    }
    cs->length_mm = tab_s[ns];
    /* sweep direction and depth range */
    double w[3] = { slice->ux[1] * slice->uy[2] - slice->ux[2] * slice->uy[1],
                    slice->ux[2] * slice->uy[0] - slice->ux[0] * slice->uy[2],
                    slice->ux[0] * slice->uy[1] - slice->ux[1] * slice->uy[0] };
    double wl = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    int dom = 0;
    for (int j = 0; j < 3; j++) {
        w[j] /= wl;
        dom = fabs(w[j]) > fabs(w[dom]) ? j : dom;
    }
    if (w[dom] < 0) {
        for (int j = 0; j < 3; j++) {
            w[j] = -w[j];
        }
    }
    memcpy(cs->w, w, sizeof w);
    if (o->depth > 0) {
        cs->dmin = -o->depth / 2;
        cs->dmax = o->depth / 2;
    } else {
        cs->dmin = INFINITY;
        cs->dmax = -INFINITY;
        for (int k = 0; k < 8; k++) {
            double ijk[3], r[3];
            for (int a = 0; a < 3; a++) {
                ijk[a] = (k >> a & 1) ? (double)(v->dim[a] - 1) : 0.0;
            }
            vol_index_to_ras(v, ijk, r);
            double d = 0;
            for (int j = 0; j < 3; j++) {
                d += (r[j] - slice->org[j]) * w[j];
            }
            cs->dmin = fmin(cs->dmin, d);
            cs->dmax = fmax(cs->dmax, d);
        }
    }
    double sp = o->spacing;
    if (sp == 0) {
        sp = INFINITY;
        for (int a = 0; a < 3; a++) {
            sp = fmin(sp, v->spacing[a]);
        }
    }
    double fw = floor(cs->length_mm / sp + 1e-9) + 1, fh = floor((cs->dmax - cs->dmin) / sp +
                                                                  1e-9) + 1;
    if (fw > IMG_DIM_MAX || fh > IMG_DIM_MAX || fw * fh > (double)SECTION_PIXELS_MAX) {
        alloc_free(tab_t);
        alloc_free(tab_s);
        rc = err_set(e, ERR_RANGE, "curved section: %.0fx%.0f pixels at %g mm is too big",
                     fw, fh, sp);
        goto fail;
    }
    int iw = (int)fw, ih = (int)fh;
    const float *f = vol_values(v, e);
    cs->img = f ? img_new(iw, ih, 1, e) : NULL;
    cs->pos = cs->img ? alloc_array((size_t)iw * (size_t)ih, 3 * sizeof(float), "curve "
                                    "positions", e) : NULL;
    if (!cs->pos) {
        alloc_free(tab_t);
        alloc_free(tab_s);
        rc = ERR_NOMEM;
        goto fail;
    }
    if (pg) {
        atomic_store(&pg->total, (unsigned long)iw);
    }
    int seg = 0;
    double wi[3];
    mat4_apply_dir(wi, &inv, w);
    for (int x = 0; x < iw; x++) {
        double s = x * sp;
        while (seg < ns - 1 && tab_s[seg + 1] < s) {
            seg++;
        }
        double ds = tab_s[seg + 1] - tab_s[seg];
        double fr = ds > 0 ? (s - tab_s[seg]) / ds : 0;
        fr = fr < 0 ? 0 : (fr > 1 ? 1 : fr);
        double c[3], ci[3];
        csection_curve_at(cs, tab_t[seg] + fr * (tab_t[seg + 1] - tab_t[seg]), c);
        mat4_apply(ci, &inv, c);
        for (int y = 0; y < ih; y++) {
            double d = cs->dmax - y * sp, q[3];
            float *pp = cs->pos + 3 * ((size_t)y * (size_t)iw + (size_t)x);
            for (int j = 0; j < 3; j++) {
                q[j] = ci[j] + d * wi[j];
                pp[j] = (float)(c[j] + d * w[j]);
            }
            *img_px(cs->img, x, y) = (float)section_sample_index(v, f, q);
        }
        if (progress_step(pg, 1)) {
            alloc_free(tab_t);
            alloc_free(tab_s);
            rc = err_set(e, ERR_CANCELLED, "curved section: cancelled");
            goto fail;
        }
    }
    alloc_free(tab_t);
    alloc_free(tab_s);
    cs->img->spacing[0] = cs->img->spacing[1] = sp;
    double nw[3] = { -w[0], -w[1], -w[2] };
    cs->img->edge[IMG_EDGE_TOP][0] = orient_letter(w);
    cs->img->edge[IMG_EDGE_BOTTOM][0] = orient_letter(nw);
    *out = cs;
    return ERR_OK;
fail:
    csection_free(cs);
    return rc;
}

int
csection_mesh(Mesh *out, float **val, const CSection *cs, int step, Err *e)
{
    return section_grid_mesh(out, val, cs->img, cs->pos, step, e);
}
