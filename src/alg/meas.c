/* meas.c - volumetrics (see meas.h for the formulas). */
#include "meas.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../core/alloc.h"

double
meas_spline_area_signed(const BSpline *s)
{
    double sum = 0.0;
    for (int i = 0; i < s->n; i++) {
        double cx[4], cy[4];
        bspline_piece(s, i, cx, cy);
        /* int_0^1 t^j * k t^(k-1) dt = k / (j + k): exact for the cubic pieces */
        for (int j = 0; j < 4; j++) {
            for (int k = 0; k < 4; k++) {
                if (j + k > 0 && j != k) {
                    sum += cx[j] * cy[k] * (double)(k - j) / (double)(j + k);
                }
            }
        }
    }
    return 0.5 * sum;
}

/* Fits and checks that the curve is simple. */
static int
meas_fit_simple(BSpline **out, const double *xy, int n, Err *e)
{
    int rc = bspline_fit(out, xy, n, e);
    if (rc) {
        return rc;
    }
    int per = bspline_samples_for_step(*out, 0.25);
    int pa = -1, pb = -1;
    if (bspline_self_intersects(*out, per, &pa, &pb)) {
        bspline_free(*out);
        *out = NULL;
        return err_set(e, ERR_RANGE, "the closed b-spline crosses itself (pieces %d and %d); "
                       "an area needs a simple curve", pa, pb);
    }
    return ERR_OK;
}

int
meas_area(double *px2, double *mm2, const double *xy, int n, double sx, double sy, Err *e)
{
    if (!(sx > 0) || !(sy > 0) || !isfinite(sx) || !isfinite(sy)) {
        return err_set(e, ERR_RANGE, "pixel spacing %g x %g mm is not positive", sx, sy);
    }
    BSpline *s;
    int rc = meas_fit_simple(&s, xy, n, e);
    if (rc) {
        return rc;
    }
    double a = fabs(meas_spline_area_signed(s));
    bspline_free(s);
    if (px2) {
        *px2 = a;
    }
    if (mm2) {
        *mm2 = a * sx * sy;
    }
    return ERR_OK;
}

static int
meas_cmp_contour(const void *a, const void *b)
{
    const MeasContour *x = *(const MeasContour *const *)a, *y = *(const MeasContour *const *)b;
    return (x->slice > y->slice) - (x->slice < y->slice);
}

/* Sorted pointers to the contours, after checking the stack rules. */
static int
meas_stack_check(const MeasContour ***sorted, const MeasStack *st, Err *e)
{
    if (st->n_c < 1 || st->n_c > MEAS_MAX_CONTOURS) {
        return err_set(e, ERR_RANGE, "a stack needs 1..%d contours (got %d)", MEAS_MAX_CONTOURS,
                       st->n_c);
    }
    if (!(st->thickness > 0) || !isfinite(st->thickness) || !(st->gap >= 0)
        || !isfinite(st->gap)) {
        return err_set(e, ERR_RANGE, "slice thickness %g mm must be > 0 and gap %g mm >= 0",
                       st->thickness, st->gap);
    }
    if (!(st->sx > 0) || !(st->sy > 0) || !isfinite(st->sx) || !isfinite(st->sy)) {
        return err_set(e, ERR_RANGE, "pixel spacing %g x %g mm is not positive", st->sx, st->sy);
    }
    const MeasContour **p = alloc_array((size_t)st->n_c, sizeof *p, "contour list", e);
    if (!p) {
        return ERR_NOMEM;
    }
    for (int i = 0; i < st->n_c; i++) {
        p[i] = &st->c[i];
    }
    qsort(p, (size_t)st->n_c, sizeof *p, meas_cmp_contour);
    for (int i = 1; i < st->n_c; i++) {
        if (p[i]->slice == p[i - 1]->slice) {
            int dup = p[i]->slice;
            alloc_free(p);
            return err_set(e, ERR_RANGE, "slice %d has two contours; give one per slice", dup);
        }
        if (p[i]->slice != p[i - 1]->slice + 1) {
            int miss = p[i - 1]->slice + 1, lo = p[0]->slice, hi = p[st->n_c - 1]->slice;
            alloc_free(p);
            return err_set(e, ERR_RANGE, "slice %d has no contour (the stack runs %d..%d); "
                           "contours must be on consecutive slices", miss, lo, hi);
        }
    }
    *sorted = p;
    return ERR_OK;
}

int
meas_stack_volume(MeasVolume *out, const MeasStack *st, Err *e)
{
    memset(out, 0, sizeof *out);
    const MeasContour **p;
    int rc = meas_stack_check(&p, st, e);
    if (rc) {
        return rc;
    }
    double *area = alloc_array((size_t)st->n_c, sizeof *area, "contour areas", e);
    if (!area) {
        alloc_free(p);
        return ERR_NOMEM;
    }
    for (int i = 0; i < st->n_c; i++) {
        if ((rc = meas_area(NULL, &area[i], p[i]->xy, p[i]->n, st->sx, st->sy, e))) {
            err_wrap(e, "slice %d", p[i]->slice);
            alloc_free(area);
            alloc_free(p);
            return rc;
        }
    }
    double d = st->thickness + st->gap, v = 0.0;
    for (int i = 0; i + 1 < st->n_c; i++) {
        v += d * 0.5 * (area[i] + area[i + 1]);
    }
    v += 0.5 * st->thickness * (area[0] + area[st->n_c - 1]);
    out->volume_mm3 = v;
    out->n_slices = st->n_c;
    out->first_slice = p[0]->slice;
    out->last_slice = p[st->n_c - 1]->slice;
    out->area_mm2 = area;
    alloc_free(p);
    return ERR_OK;
}

void
meas_volume_free(MeasVolume *v)
{
    if (v) {
        alloc_free(v->area_mm2);
        v->area_mm2 = NULL;
    }
}

/* N points at equal arc length along a fine polyline of the spline, in the
 * orientation with positive signed area, centroid in c[2]. */
static int
meas_ring(double *ring, int N, double c[2], const BSpline *s, Err *e)
{
    double *poly;
    int np;
    int rc = bspline_sample(s, 64, &poly, &np, e);
    if (rc) {
        return rc;
    }
    bool rev = meas_spline_area_signed(s) < 0;
    double *cum = alloc_array((size_t)np + 1, sizeof *cum, "loft ring", e);
    if (!cum) {
        alloc_free(poly);
        return ERR_NOMEM;
    }
    cum[0] = 0.0;
    for (int k = 0; k < np; k++) {
        int a = rev ? (np - k) % np : k, b = rev ? (np - k - 1 + np) % np : (k + 1) % np;
        cum[k + 1] = cum[k] + hypot(poly[2 * b] - poly[2 * a], poly[2 * b + 1] - poly[2 * a + 1]);
    }
    double len = cum[np];
    int k = 0;
    c[0] = c[1] = 0.0;
    for (int j = 0; j < N; j++) {
        double target = len * (double)j / (double)N;
        while (k < np - 1 && cum[k + 1] < target) {
            k++;
        }
        int a = rev ? (np - k) % np : k, b = rev ? (np - k - 1 + np) % np : (k + 1) % np;
        double seg = cum[k + 1] - cum[k], f = seg > 0 ? (target - cum[k]) / seg : 0.0;
        ring[2 * j] = poly[2 * a] + f * (poly[2 * b] - poly[2 * a]);
        ring[2 * j + 1] = poly[2 * a + 1] + f * (poly[2 * b + 1] - poly[2 * a + 1]);
        c[0] += ring[2 * j] / N;
        c[1] += ring[2 * j + 1] / N;
    }
    alloc_free(cum);
    alloc_free(poly);
    return ERR_OK;
}

/* The cyclic shift of q (about its centroid) closest to p (about its). */
static int
meas_best_shift(const double *p, const double cp[2], const double *q, const double cq[2], int N)
{
    int best = 0;
    double bestc = INFINITY;
    for (int k = 0; k < N; k++) {
        double cost = 0.0;
        for (int j = 0; j < N && cost < bestc; j++) {
            int m = (j + k) % N;
            double dx = (q[2 * m] - cq[0]) - (p[2 * j] - cp[0]);
            double dy = (q[2 * m + 1] - cq[1]) - (p[2 * j + 1] - cp[1]);
            cost += dx * dx + dy * dy;
        }
        if (cost < bestc) {
            bestc = cost;
            best = k;
        }
    }
    return best;
}

static void
meas_map_default(void *ctx, double x, double y, double z, float out[3])
{
    const MeasStack *st = ctx;
    out[0] = (float)(x * st->sx);
    out[1] = (float)(y * st->sy);
    out[2] = (float)(z * (st->thickness + st->gap));
}

int
meas_loft(Mesh *out, const MeasStack *st, int ring, MeasMapFn map, void *ctx, Err *e)
{
    const MeasContour **p;
    int rc = meas_stack_check(&p, st, e);
    if (rc) {
        return rc;
    }
    int nc = st->n_c;
    BSpline **sp = alloc_zero((size_t)nc, sizeof *sp, "loft splines", e);
    double *rings = NULL, *cen = NULL;
    if (!sp) {
        rc = ERR_NOMEM;
        goto done;
    }
    int autoring = 32;
    for (int i = 0; i < nc; i++) {
        if ((rc = meas_fit_simple(&sp[i], p[i]->xy, p[i]->n, e))) {
            err_wrap(e, "slice %d", p[i]->slice);
            goto done;
        }
        int need = sp[i]->n * bspline_samples_for_step(sp[i], 0.5);
        autoring = need > autoring ? need : autoring;
    }
    if (ring == 0) {
        ring = autoring < 512 ? autoring : 512;
    }
    if (ring < 3 || ring > MEAS_LOFT_MAX_RING) {
        rc = err_set(e, ERR_RANGE, "a loft ring needs 3..%d points (got %d)", MEAS_LOFT_MAX_RING,
                     ring);
        goto done;
    }
    int N = ring;
    rings = alloc_array((size_t)nc * (size_t)N * 2, sizeof *rings, "loft rings", e);
    cen = alloc_array((size_t)nc * 2, sizeof *cen, "loft centroids", e);
    if (!rings || !cen) {
        rc = ERR_NOMEM;
        goto done;
    }
    for (int i = 0; i < nc; i++) {
        double *r = rings + (size_t)i * N * 2;
        if ((rc = meas_ring(r, N, cen + 2 * i, sp[i], e))) {
            goto done;
        }
        if (i > 0) {
            int k = meas_best_shift(r - 2 * N, cen + 2 * (i - 1), r, cen + 2 * i, N);
            if (k) {
                double *tmp = alloc_array((size_t)N * 2, sizeof *tmp, "loft ring", e);
                if (!tmp) {
                    rc = ERR_NOMEM;
                    goto done;
                }
                for (int j = 0; j < N; j++) {
                    tmp[2 * j] = r[2 * ((j + k) % N)];
                    tmp[2 * j + 1] = r[2 * ((j + k) % N) + 1];
                }
                memcpy(r, tmp, (size_t)N * 2 * sizeof *r);
                alloc_free(tmp);
            }
        }
    }
    if (!map) {
        map = meas_map_default;
        ctx = (void *)st;
    }
    /* rings: the first contour T/2 below its plane, every contour on its plane,
     * the last T/2 above; then the two cap centres */
    int nr = nc + 2;
    double half = 0.5 * st->thickness / (st->thickness + st->gap);
    if ((rc = mesh_reserve(out, (size_t)nr * N + 2, (size_t)(nr - 1) * N * 2 + 2 * (size_t)N,
                           e))) {
        goto done;
    }
    size_t base = out->n_vert;
    for (int r = 0; r < nr; r++) {
        int ci = r == 0 ? 0 : (r == nr - 1 ? nc - 1 : r - 1);
        double z = p[ci]->slice + (r == 0 ? -half : (r == nr - 1 ? half : 0.0));
        const double *rr = rings + (size_t)ci * N * 2;
        for (int j = 0; j < N; j++) {
            float v[3];
            map(ctx, rr[2 * j], rr[2 * j + 1], z, v);
            if (mesh_vert_add(out, v, NULL, e) < 0) {
                rc = e ? e->code : ERR_NOMEM;
                goto done;
            }
        }
    }
    float v[3];
    map(ctx, cen[0], cen[1], p[0]->slice - half, v);
    uint32_t c0 = (uint32_t)out->n_vert;
    mesh_vert_add(out, v, NULL, e);
    map(ctx, cen[2 * (nc - 1)], cen[2 * (nc - 1) + 1], p[nc - 1]->slice + half, v);
    uint32_t c1 = (uint32_t)out->n_vert;
    if (mesh_vert_add(out, v, NULL, e) < 0) {
        rc = e ? e->code : ERR_NOMEM;
        goto done;
    }
    size_t t0 = out->n_tri;
    for (int r = 0; r + 1 < nr; r++) {
        for (int j = 0; j < N; j++) {
            uint32_t a = (uint32_t)(base + (size_t)r * N + j);
            uint32_t b = (uint32_t)(base + (size_t)r * N + (j + 1) % N);
            uint32_t c = a + (uint32_t)N, d = b + (uint32_t)N;
            if ((rc = mesh_tri_add(out, a, b, d, e)) || (rc = mesh_tri_add(out, a, d, c, e))) {
                goto done;
            }
        }
    }
    for (int j = 0; j < N; j++) {
        uint32_t a0 = (uint32_t)(base + j), b0 = (uint32_t)(base + (j + 1) % N);
        uint32_t a1 = a0 + (uint32_t)((nr - 1) * N), b1 = b0 + (uint32_t)((nr - 1) * N);
        if ((rc = mesh_tri_add(out, c0, b0, a0, e)) || (rc = mesh_tri_add(out, c1, a1, b1, e))) {
            goto done;
        }
    }
    /* the signed volume tells whether the map mirrored: flip to face outward */
    double vol = 0.0;
    for (size_t t = t0; t < out->n_tri; t++) {
        const float *A = out->pos + 3 * out->tri[3 * t], *B = out->pos + 3 * out->tri[3 * t + 1];
        const float *C = out->pos + 3 * out->tri[3 * t + 2];
        vol += (double)A[0] * ((double)B[1] * C[2] - (double)B[2] * C[1])
             - (double)A[1] * ((double)B[0] * C[2] - (double)B[2] * C[0])
             + (double)A[2] * ((double)B[0] * C[1] - (double)B[1] * C[0]);
    }
    if (vol < 0) {
        for (size_t t = t0; t < out->n_tri; t++) {
            uint32_t tmp = out->tri[3 * t + 1];
            out->tri[3 * t + 1] = out->tri[3 * t + 2];
            out->tri[3 * t + 2] = tmp;
        }
    }
done:
    if (sp) {
        for (int i = 0; i < nc; i++) {
            bspline_free(sp[i]);
        }
    }
    alloc_free(sp);
    alloc_free(rings);
    alloc_free(cen);
    alloc_free(p);
    return rc;
}

int
meas_voxel_volume(size_t *count, double *mm3, const Vol *v, double lo, double hi, Err *e)
{
    if (isnan(lo) || isnan(hi) || lo > hi) {
        return err_set(e, ERR_RANGE, "threshold range %g..%g is empty", lo, hi);
    }
    const float *f = vol_values((Vol *)v, e);
    if (!f) {
        return e ? e->code : ERR_NOMEM;
    }
    size_t n = vol_count(v), c = 0;
    for (size_t i = 0; i < n; i++) {
        c += (f[i] >= lo && f[i] <= hi);
    }
    const double (*m)[4] = v->ijk_to_ras.m;
    double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
               - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
               + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if (count) {
        *count = c;
    }
    if (mm3) {
        *mm3 = (double)c * fabs(det);
    }
    return ERR_OK;
}

double
meas_distance(const double a[3], const double b[3])
{
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

int
meas_angle(double *deg, const double at[3], const double a[3], const double b[3], Err *e)
{
    double u[3], w[3];
    for (int i = 0; i < 3; i++) {
        u[i] = a[i] - at[i];
        w[i] = b[i] - at[i];
    }
    double nu = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    double nw = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    if (!(nu > 0) || !(nw > 0)) {
        return err_set(e, ERR_RANGE, "an angle needs both points away from the vertex");
    }
    double c[3] = { u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                    u[0] * w[1] - u[1] * w[0] };
    /* atan2 of |u x w| and u.w: accurate at 0 and 180 degrees, unlike acos */
    double s = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    double d = u[0] * w[0] + u[1] * w[1] + u[2] * w[2];
    *deg = atan2(s, d) * 180.0 / M_PI;
    return ERR_OK;
}
