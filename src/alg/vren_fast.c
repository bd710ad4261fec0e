/* vren_fast.c - the ray loops of the common case: no cut-away blocks, every
 * axis at least 2 voxels, and (composite modes) the per-volume gradient
 * cache.  The same samples, classification and compositing as vren_ray in
 * vren.c, computed in float with the value and gradient of a sample
 * interpolated together (one 4-float record per voxel: 7 vector lerps), a
 * ray walked brick by brick (a brick's lookup once, not per sample), a
 * table for the specular power, and where a ray can first meet an active
 * brick: per pixel from the active region's rasterised front faces
 * (orthographic), per 4 x 4 pixels from the bricks' bounding spheres
 * (perspective), so a ray starts at the head's front, not at the volume's.
 * All of it exact in the sense of doc/vren.md: skipping changes nothing in
 * the picture (tested against no_skip). */
#include <math.h>
#include <string.h>

#include "../core/alloc.h"
#include "vren_int.h"

typedef float v4f __attribute__((vector_size(16)));

/* ceil and floor without the libm call (x86-64's baseline has no rounding
 * instruction); |x| is far below 2^62 here (at most VREN_SAMPLES_MAX). */
static inline double
vf_ceil(double x)
{
    double i = (double)(long long)x;
    return i < x ? i + 1 : i;
}

static inline double
vf_floor(double x)
{
    double i = (double)(long long)x;
    return i > x ? i - 1 : i;
}

/* The first sample index past a brick's exit x = te / step, as
 * min(ceil(x), kend + 1), with x clamped to kk - 1 from below (the callers
 * read any tn <= kk the same): vf_ceil is only given |x| < 2^52, also for a
 * face far away along an axis the ray nearly runs parallel to. */
static inline double
vf_next_k(double x, double kk, double kend)
{
    return x < kend + 1 ? (x > kk - 1 ? vf_ceil(x) : kk - 1) : kend + 1;
}

static inline v4f
vf_load(const float *p)
{
    v4f r;
    memcpy(&r, p, sizeof r);
    return r;
}

static inline v4f
vf_splat(float x)
{
    v4f r = { x, x, x, x };
    return r;
}

/* The cell of a float index point and its fractions: clamped (border
 * bricks) or not (bricks whose samples all lie inside [0, n - 2], vf_inner). */
static inline size_t
vf_cell_f(const VCtx *c, const float p[3], float f[3], bool inner)
{
    /* written out per axis: a loop over the axes kept the indices and
     * fractions in memory (the compiler did not unroll it) */
    float x = p[0], y = p[1], z = p[2];
    if (!inner) {
        float hx = (float)(c->n[0] - 1), hy = (float)(c->n[1] - 1), hz = (float)(c->n[2] - 1);
        /* NaN clamps to 0 too ((int) of NaN is undefined) */
        x = x >= 0 ? (x > hx ? hx : x) : 0;
        y = y >= 0 ? (y > hy ? hy : y) : 0;
        z = z >= 0 ? (z > hz ? hz : z) : 0;
    }
    int ix = (int)x, iy = (int)y, iz = (int)z;
    if (!inner) {
        ix = ix > c->n[0] - 2 ? c->n[0] - 2 : ix;
        iy = iy > c->n[1] - 2 ? c->n[1] - 2 : iy;
        iz = iz > c->n[2] - 2 ? c->n[2] - 2 : iz;
    }
    f[0] = x - (float)ix;
    f[1] = y - (float)iy;
    f[2] = z - (float)iz;
    return (size_t)ix + (size_t)iy * c->sy + (size_t)iz * c->sz;
}

/* Whether every sample of brick b (and its exit plane) lies in [bs, n - 2]
 * on each axis: no clamping needed, and float rounding at the brick's faces
 * stays inside the volume. */
static inline bool
vf_inner(const VCtx *c, const int b[3])
{
    /* b in [1, inner_hi] on each axis: (b + 1) bs <= n - 2 */
    return (unsigned)(b[0] - 1) < (unsigned)c->inner_hi[0] &&
           (unsigned)(b[1] - 1) < (unsigned)c->inner_hi[1] &&
           (unsigned)(b[2] - 1) < (unsigned)c->inner_hi[2];
}

/* Value and gradient (patient units per mm) at a cell: the trilinear
 * interpolation of the 8 cached records. */
static inline v4f
vf_record(const VCtx *c, size_t at, const float f[3])
{
    const float *r = c->br->grad + 4 * at;
    size_t dy = 4 * c->sy, dz = 4 * c->sz;
    v4f fx = vf_splat(f[0]), fy = vf_splat(f[1]), fz = vf_splat(f[2]);
    v4f a0 = vf_load(r), a1 = vf_load(r + 4);
    v4f b0 = vf_load(r + dy), b1 = vf_load(r + dy + 4);
    v4f c0 = vf_load(r + dz), c1 = vf_load(r + dz + 4);
    v4f d0 = vf_load(r + dz + dy), d1 = vf_load(r + dz + dy + 4);
    v4f x00 = a0 + fx * (a1 - a0), x10 = b0 + fx * (b1 - b0);
    v4f x01 = c0 + fx * (c1 - c0), x11 = d0 + fx * (d1 - d0);
    v4f y0 = x00 + fy * (x10 - x00), y1 = x01 + fy * (x11 - x01);
    return y0 + fz * (y1 - y0);
}

/* The value alone from the plain floats (mip: a quarter of the memory). */
static inline float
vf_value(const VCtx *c, size_t at, const float f[3])
{
    const float *q = c->vals + at;
    size_t dy = c->sy, dz = c->sz;
    float c00 = q[0] + f[0] * (q[1] - q[0]);
    float c10 = q[dy] + f[0] * (q[dy + 1] - q[dy]);
    float c01 = q[dz] + f[0] * (q[dz + 1] - q[dz]);
    float c11 = q[dz + dy] + f[0] * (q[dz + dy + 1] - q[dz + dy]);
    float c0 = c00 + f[1] * (c10 - c00);
    float c1 = c01 + f[1] * (c11 - c01);
    return c0 + f[2] * (c1 - c0);
}

/* tf_classify in float for a sample of value f, gradient magnitude g and
 * ig = 1 / g (inf for g = 0): opacity, and the colour in *rgb.  mode is a
 * constant where it is called (one loop per mode). */
static inline float
vf_classify(const VCtx *c, int mode, float f, float g, float ig, const float **rgb)
{
    if (mode == TF_SURFACE) {
        float keep = 1, best = 0;
        for (int i = 0; i < c->nq; i++) {
            float d = fabsf(c->fqa[i] - f), a = 0;
            if (g > 0) {
                /* Levoy: a (1 - d / (r g)) for d <= r g */
                float u = d * c->fqw[i] * ig;
                a = u <= 1 ? c->qop[i] * (1 - u) : 0;
            } else if (d == 0) {
                a = c->qop[i];
            }
            if (a > best) {
                best = a;
                *rgb = c->qrgb[i];
            }
            keep *= 1 - a;
        }
        return 1 - keep;
    }
    int n = c->tf->n;
    if (f < c->tv[0] || f > c->tv[n - 1]) {
        return 0;
    }
    int i = 0;
    while (i + 1 < n - 1 && f > c->tv[i + 1]) {
        i++;
    }
    int j = i + 1 < n ? i + 1 : i;
    float span = c->tv[j] - c->tv[i];
    float u = span > 0 ? (f - c->tv[i]) / span : 0;
    float op = c->top[i] + u * (c->top[j] - c->top[i]);
    *rgb = u < 0.5f ? c->tf->t[i].rgb : c->tf->t[j].rgb;
    float gw = g * c->igref;
    op *= gw < 1 ? gw : 1;
    if (c->igmax > 0) {
        float hw = 2 - 2 * g * c->igmax;
        op *= hw < 0 ? 0 : (hw > 1 ? 1 : hw);
    }
    return op;
}

/* Phong (shade_terms) with the gradient g (|g| = gl) and view vector v. */
static inline void
vf_shade(const VCtx *c, v4f s, float gl, float ig, const float v[3], const float l[3],
         const float rgb[3], float out[3])
{
    const Shade *sh = &c->o->shade;
    float n[3];
    if (gl > 0 && isfinite(gl)) {
        float k = -ig;
        n[0] = s[1] * k;
        n[1] = s[2] * k;
        n[2] = s[3] * k;
        if (n[0] * v[0] + n[1] * v[1] + n[2] * v[2] < 0) {
            n[0] = -n[0];
            n[1] = -n[1];
            n[2] = -n[2];
        }
    } else {
        /* flat region: lit as facing the viewer (as vren_shade) */
        n[0] = v[0];
        n[1] = v[1];
        n[2] = v[2];
    }
    float ndl = n[0] * l[0] + n[1] * l[1] + n[2] * l[2];
    float spec = 0;
    if (ndl > 0) {
        float rv = (2 * ndl * n[0] - l[0]) * v[0] + (2 * ndl * n[1] - l[1]) * v[1] +
                   (2 * ndl * n[2] - l[2]) * v[2];
        if (rv > 0) {
            float x = (rv < 1 ? rv : 1) * VREN_SPEC_N;
            int i = (int)x;
            float u = x - (float)i;
            spec = c->spec[i] + u * (c->spec[i + 1] - c->spec[i]);
        }
    }
    float dif = (float)sh->ambient + (float)sh->diffuse * (ndl > 0 ? ndl : 0);
    for (int k = 0; k < 3; k++) {
        out[k] = rgb[k] * dif + 255.0f * spec;
    }
}

/* A ray's walk through the bricks (Amanatides and Woo's grid traversal at
 * brick level): the brick, and per axis the ray parameter of the next brick
 * face and the parameter between faces.  A sample belongs to the brick whose
 * parameter interval holds it; at a shared face both bricks' value and
 * gradient ranges hold the face's values (the aprons), so rounding there
 * cannot hide a sample. */
typedef struct VfWalk {
    int b[3], s[3], last[3], end[3];  /* end: the grid's last brick in the walk's direction */
    long long bi, stride[3];
    double tmax[3], tdel[3];
} VfWalk;

static inline void
vf_walk_init(const VCtx *c, VfWalk *w, const double p[3], const double oi[3],
             const double di[3], const double idi[3])
{
    const VrenLevel *L = c->lv;
    w->stride[0] = 1;
    w->stride[1] = L->nb[0];
    w->stride[2] = (long long)L->nb[0] * L->nb[1];
    w->bi = 0;
    for (int a = 0; a < 3; a++) {
        double q = p[a], hi = c->n[a] - 1;
        q = q >= 0 ? (q > hi ? hi : q) : 0;   /* NaN to 0 */
        int i = (int)q;
        i = i > c->n[a] - 2 ? c->n[a] - 2 : i;
        int b = i >> L->shift;
        w->b[a] = b;
        w->last[a] = (c->n[a] - 2) >> L->shift;
        w->bi += b * w->stride[a];
        w->tmax[a] = INFINITY;
        w->tdel[a] = INFINITY;
        w->s[a] = di[a] > 0 ? 1 : -1;
        w->end[a] = di[a] > 0 ? w->last[a] : 0;
        if (di[a] > 0 && b < w->last[a]) {
            w->tmax[a] = ((double)(b + 1) * L->bs - oi[a]) * idi[a];
            w->tdel[a] = L->bs * idi[a];
        } else if (di[a] < 0 && b > 0) {
            w->tmax[a] = ((double)b * L->bs - oi[a]) * idi[a];
            w->tdel[a] = -L->bs * idi[a];
        }
    }
}

static inline double
vf_walk_exit(const VfWalk *w)
{
    double t = w->tmax[0] < w->tmax[1] ? w->tmax[0] : w->tmax[1];
    return t < w->tmax[2] ? t : w->tmax[2];
}

/* To the next brick; false when the ray leaves the grid. */
static inline bool
vf_walk_next(const VCtx *c, VfWalk *w)
{
    int a = w->tmax[0] < w->tmax[1] ? (w->tmax[0] < w->tmax[2] ? 0 : 2)
                                    : (w->tmax[1] < w->tmax[2] ? 1 : 2);
    if (!(w->tmax[a] < INFINITY)) {
        return false;
    }
    w->b[a] += w->s[a];
    w->bi += w->s[a] * w->stride[a];
    if (w->b[a] == w->end[a]) {
        w->tmax[a] = INFINITY;   /* the grid's last brick on this axis */
    } else {
        w->tmax[a] += w->tdel[a];
    }
    (void)c;
    return true;
}

/* The ray's interval from the first-hit map (cell of the pixel point). */
static inline void
vf_fh_clip(const VCtx *c, double px, double py, double *t0, double *t1)
{
    if (!c->fh) {
        goto pix;
    }
    int cx = (int)(px / VREN_FH_CELL), cy = (int)(py / VREN_FH_CELL);
    cx = cx < 0 ? 0 : (cx >= c->fhw ? c->fhw - 1 : cx);
    cy = cy < 0 ? 0 : (cy >= c->fhh ? c->fhh - 1 : cy);
    const float *q = c->fh + 2 * ((size_t)cy * (size_t)c->fhw + (size_t)cx);
    *t0 = q[0] > *t0 ? q[0] : *t0;
    *t1 = q[1] < *t1 ? q[1] : *t1;
pix:
    if (c->fp) {
        int x = (int)px, y = (int)py;
        x = x < 0 ? 0 : (x >= c->o->view.w ? c->o->view.w - 1 : x);
        y = y < 0 ? 0 : (y >= c->o->view.h ? c->o->view.h - 1 : y);
        float f = c->fp[(size_t)y * (size_t)c->o->view.w + (size_t)x];
        *t0 = f > *t0 ? f : *t0;
    }
}

/* The ray through (px, py) in world (direction d) and index space (oi, di):
 * orthographic rays from the frame's linear map, others by camera_ray. */
static inline void
vf_ray(const VCtx *c, double px, double py, double d[3], double oi[3], double di[3])
{
    if (!c->cam.perspective) {
        for (int a = 0; a < 3; a++) {
            d[a] = c->cam.fwd[a];
            oi[a] = c->ro[a] + px * c->rx[a] + py * c->ry[a];
            di[a] = c->rd[a];
        }
        return;
    }
    double ow[3];
    camera_ray(&c->cam, px, py, ow, d);
    mat4_apply(oi, &c->to_ijk, ow);
    mat4_apply_dir(di, &c->to_ijk, d);
}

static inline void
vf_composite(const VCtx *c, int mode, bool one, double px, double py, float *pix, float *dep)
{
    const VrenOpts *o = c->o;
    double d[3], oi[3], di[3];
    vf_ray(c, px, py, d, oi, di);
    double dfwd = d[0] * c->cam.fwd[0] + d[1] * c->cam.fwd[1] + d[2] * c->cam.fwd[2];
    double t0, t1;
    bool in = vren_clip(c, oi, di, &t0, &t1);
    vf_fh_clip(c, px, py, &t0, &t1);
    float acc[3] = { 0, 0, 0 }, A = 0;
    double tdepth = NAN;
    if (in && !c->none && t0 <= t1) {
        float v[3] = { (float)-d[0], (float)-d[1], (float)-d[2] };
        float l[3] = { (float)c->light[0], (float)c->light[1], (float)c->light[2] };
        double step = c->step, istep = 1.0 / step;
        double idi[3] = { di[0] != 0 ? 1.0 / di[0] : 0, di[1] != 0 ? 1.0 / di[1] : 0,
                          di[2] != 0 ? 1.0 / di[2] : 0 };
        double kk = vf_ceil(t0 / step), kend = vf_floor(t1 / step);
        float ert = (float)o->ert, ratio = (float)c->ratio;
        bool shading = o->shading;
        VfWalk wk;
        {
            double p[3] = { oi[0] + kk * step * di[0], oi[1] + kk * step * di[1],
                            oi[2] + kk * step * di[2] };
            vf_walk_init(c, &wk, p, oi, di, idi);
        }
        /* one pass a brick: the walk's own end comes first, the count bounds it */
        for (int left = c->walk_max; kk <= kend && left > 0; left--) {
            double te = vf_walk_exit(&wk);
            bool on = o->no_skip || c->active[wk.bi];
            bool inner = vf_inner(c, wk.b);
            bool more = vf_walk_next(c, &wk);
            double tn = vf_next_k(te * istep, kk, kend);
            tn = tn < kend + 1 ? tn : kend + 1;
            if (tn <= kk || !on) {
                kk = tn > kk ? tn : kk;
                if (!more) {
                    break;
                }
                continue;
            }
            size_t at;
            float fr[3];
            /* positions from the segment's first sample, in float (the
             * segments are the bricks whether skipping or not) */
            double t0s = kk * step;
            float q[3] = { (float)(oi[0] + t0s * di[0]), (float)(oi[1] + t0s * di[1]),
                           (float)(oi[2] + t0s * di[2]) };
            float dq[3] = { (float)(di[0] * step), (float)(di[1] * step),
                            (float)(di[2] * step) };
            float fq = c->fqa[0], fw = c->fqw[0];
            int ns = (int)(tn - kk);
            for (int j = 0; j < ns; j++, q[0] += dq[0], q[1] += dq[1], q[2] += dq[2]) {
                at = vf_cell_f(c, q, fr, inner);
                v4f s = vf_record(c, at, fr);
                float f = s[0];
                v4f s2 = s * s;
                float g2 = s2[1] + s2[2] + s2[3];
                if (one) {
                    /* one isovalue: Levoy's opacity is 0 where |v - f| / r >=
                     * |g|, tested squared, before any square root */
                    float dw = fabsf(fq - f) * fw;
                    if (dw * dw >= g2 && !(g2 == 0 && dw == 0)) {
                        continue;
                    }
                }
                float gl = sqrtf(g2);
                float ig = 1 / gl;
                const float *rgb = NULL;
                float a = vf_classify(c, mode, f, gl, ig, &rgb);
                if (!(a > 0)) {
                    continue;
                }
                if (ratio != 1.0f) {
                    a = a >= 1 ? 1 : 1 - expf(log1pf(-a) * ratio);
                }
                float col[3];
                if (shading) {
                    vf_shade(c, s, gl, ig, v, l, rgb, col);
                } else {
                    memcpy(col, rgb, sizeof col);
                }
                float w = (1 - A) * a;
                acc[0] += w * col[0];
                acc[1] += w * col[1];
                acc[2] += w * col[2];
                A += w;
                if (A >= 0.5f && isnan(tdepth)) {
                    tdepth = (kk + j) * step;
                }
                if (A >= ert) {
                    goto done;
                }
            }
            kk = tn;
            if (!more) {
                break;
            }
        }
    }
done:
    for (int k = 0; k < 3; k++) {
        float x = acc[k] + (1 - A) * o->bg[k];
        pix[k] = x > 255 ? 255 : (x < 0 ? 0 : x);
    }
    if (dep) {
        *dep = isnan(tdepth) ? NAN : (float)(tdepth * dfwd);
    }
}

void
vren_ray_composite(const VCtx *c, double px, double py, float *pix, float *dep)
{
    if (c->tf->mode == TF_SURFACE && c->nq == 1) {
        vf_composite(c, TF_SURFACE, true, px, py, pix, dep);
    } else if (c->tf->mode == TF_SURFACE) {
        vf_composite(c, TF_SURFACE, false, px, py, pix, dep);
    } else {
        vf_composite(c, TF_TRANSPARENT, false, px, py, pix, dep);
    }
}

/* One run of samples of a mip ray: the brick's, from sample k0 to k1 - 1. */
typedef struct VfSeg {
    double k0, k1;
    long long bi;
    int b[3];
} VfSeg;

#define VF_SEGS 256

/* The samples of s: the ray's maximum *best, first reached at *tbest.  A
 * cell whose corners cannot give more than best (or best again before
 * tbest) is passed over with one load. */
static inline void
vf_mip_seg(const VCtx *c, const VfSeg *s, const double oi[3], const double di[3],
           float *best, double *tbest)
{
    const float *cmax = c->br->cmax;
    double step = c->step;
    int ns = (int)(s->k1 - s->k0);
    double t = s->k0 * step;
    float p0[3] = { (float)(oi[0] + t * di[0]), (float)(oi[1] + t * di[1]),
                    (float)(oi[2] + t * di[2]) };
    float dp[3] = { (float)(di[0] * step), (float)(di[1] * step), (float)(di[2] * step) };
    float b = *best;
    double tb = *tbest;
    bool inner = vf_inner(c, s->b);
    for (int j = 0; j < ns; j++) {
        float q[3] = { p0[0] + (float)j * dp[0], p0[1] + (float)j * dp[1],
                       p0[2] + (float)j * dp[2] };
        float fr[3];
        size_t at = vf_cell_f(c, q, fr, inner);
        if (cmax && cmax[at] <= b && (cmax[at] < b || (s->k0 + j) * step >= tb)) {
            continue;
        }
        float f = vf_value(c, at, fr);
        double ts = (s->k0 + j) * step;
        if (f > b || (f == b && !(ts >= tb))) {
            b = f;
            tb = ts;
        }
    }
    *best = b;
    *tbest = tb;
}

/* mip: the ray's bricks are listed first, the one with the largest maximum
 * sampled first, so that the ray's maximum is high early and the others
 * that cannot beat it (nor reach it earlier: the depth is that of the
 * first occurrence) are passed over.  The order changes no result: the
 * maximum is the largest sample, its depth the smallest parameter where it
 * occurs. */
void
vren_ray_mip(const VCtx *c, double px, double py, float *pix, float *dep)
{
    const VrenOpts *o = c->o;
    double d[3], oi[3], di[3];
    vf_ray(c, px, py, d, oi, di);
    double dfwd = d[0] * c->cam.fwd[0] + d[1] * c->cam.fwd[1] + d[2] * c->cam.fwd[2];
    double t0, t1;
    bool in = vren_clip(c, oi, di, &t0, &t1);
    float best = -INFINITY;
    double tbest = NAN;
    bool any = false;
    if (in) {
        double step = c->step, istep = 1.0 / step;
        double idi[3] = { di[0] != 0 ? 1.0 / di[0] : 0, di[1] != 0 ? 1.0 / di[1] : 0,
                          di[2] != 0 ? 1.0 / di[2] : 0 };
        double kk = vf_ceil(t0 / step), kend = vf_floor(t1 / step);
        const float *bmx = c->lv->mx;
        VfWalk wk;
        if (kk <= kend) {
            double t = kk * step;
            double p[3] = { oi[0] + t * di[0], oi[1] + t * di[1], oi[2] + t * di[2] };
            vf_walk_init(c, &wk, p, oi, di, idi);
            any = true;
        }
        VfSeg seg[VF_SEGS];
        int ns = 0, top = -1, left = c->walk_max;
        bool more = kk <= kend;
        /* one pass a brick (both loops): the count bounds the walk */
        for (; more && kk <= kend && left > 0; left--) {
            double te = vf_walk_exit(&wk);
            double tn = vf_next_k(te * istep, kk, kend);
            tn = tn < kend + 1 ? tn : kend + 1;
            if (tn > kk) {
                if (ns == VF_SEGS) {
                    break;      /* a very long ray: the rest in order below */
                }
                VfSeg *s = &seg[ns];
                s->k0 = kk;
                s->k1 = tn;
                s->bi = wk.bi;
                memcpy(s->b, wk.b, sizeof s->b);
                top = top < 0 || bmx[s->bi] > bmx[seg[top].bi] ? ns : top;
                ns++;
                kk = tn;
            }
            more = vf_walk_next(c, &wk);
        }
        if (top >= 0) {
            vf_mip_seg(c, &seg[top], oi, di, &best, &tbest);
        }
        for (int i = 0; i < ns; i++) {
            const VfSeg *s = &seg[i];
            float m = bmx[s->bi];
            if (i == top || (!o->no_skip && m <= best && (m < best || s->k0 * step >= tbest))) {
                continue;
            }
            vf_mip_seg(c, s, oi, di, &best, &tbest);
        }
        /* what did not fit the list, in order */
        for (; more && kk <= kend && left > 0; left--) {
            double te = vf_walk_exit(&wk);
            double tn = vf_next_k(te * istep, kk, kend);
            tn = tn < kend + 1 ? tn : kend + 1;
            VfSeg s = { kk, tn, wk.bi, { wk.b[0], wk.b[1], wk.b[2] } };
            float m = bmx[s.bi];
            if (tn > kk && (o->no_skip || m > best || (m == best && !(s.k0 * step >= tbest)))) {
                vf_mip_seg(c, &s, oi, di, &best, &tbest);
            }
            kk = tn > kk ? tn : kk;
            more = vf_walk_next(c, &wk);
        }
    }
    pix[0] = (any && best > -INFINITY) ? best : NAN;
    if (dep) {
        *dep = isnan(tbest) ? NAN : (float)(tbest * dfwd);
    }
}

/* --- per frame ------------------------------------------------------------------ */

/* A screen coordinate (an integer-valued double) as an int in [-1, n]: the
 * same rectangle after the callers clamp it to 0 .. n - 1, and no undefined
 * conversion for a point far off screen (a large zoom) or NaN (-1). */
static int
vf_icl(double x, int n)
{
    return x >= -1 ? (x <= n ? (int)x : n) : -1;
}

/* The first-hit map: for every active brick, the box its samples can lie
 * in (index [8b - 0.5, 8b + 8.5], within the footprint) projected to the
 * screen; its cells keep the smallest entry and largest exit bound of the
 * ray parameter (orthographic: the corners' depths, exact bounds since the
 * depth is linear; perspective: the distance to the box's centre -/+ its
 * half-diagonal).  A ray outside every active brick's box gets an empty
 * interval.  Conservative: never cuts a sample that an active brick holds. */
static int
vf_fh_build(VCtx *c, Err *e)
{
    int w = c->o->view.w, h = c->o->view.h;
    c->fhw = (w + VREN_FH_CELL - 1) / VREN_FH_CELL;
    c->fhh = (h + VREN_FH_CELL - 1) / VREN_FH_CELL;
    size_t nc = (size_t)c->fhw * (size_t)c->fhh;
    c->fh = alloc_array(nc, 2 * sizeof(float), "first-hit map", e);
    if (!c->fh) {
        return ERR_NOMEM;
    }
    for (size_t i = 0; i < nc; i++) {
        c->fh[2 * i] = INFINITY;
        c->fh[2 * i + 1] = -INFINITY;
    }
    const int *nb = c->lv->nb;
    const Mat4 *m = &c->v->ijk_to_ras;
    double (*pa)[4] = c->pa;
    for (int bz = 0; bz < nb[2]; bz++) {
        for (int by = 0; by < nb[1]; by++) {
            for (int bx = 0; bx < nb[0]; bx++) {
                size_t bi = (size_t)bx + (size_t)nb[0] * ((size_t)by + (size_t)nb[1] *
                                                          (size_t)bz);
                if (!c->active[bi]) {
                    continue;
                }
                int bb[3] = { bx, by, bz };
                double lo[3], hi[3];
                for (int a = 0; a < 3; a++) {
                    lo[a] = bb[a] * (double)c->lv->bs - 0.5;
                    hi[a] = lo[a] + c->lv->bs + 1.0;
                    lo[a] = lo[a] < -0.5 ? -0.5 : lo[a];
                    hi[a] = hi[a] > c->n[a] - 0.5 ? c->n[a] - 0.5 : hi[a];
                }
                double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
                double zmin = INFINITY, zmax = -INFINITY, ctr[3] = { 0, 0, 0 };
                bool behind = false;
                if (!c->cam.perspective) {
                    /* screen x, y and depth are affine in the index: the box's
                     * extremes are per-axis choices of lo or hi */
                    double r[3][2];
                    for (int j = 0; j < 3; j++) {
                        r[j][0] = r[j][1] = pa[j][3];
                        for (int a = 0; a < 3; a++) {
                            double u = pa[j][a] * lo[a], w2 = pa[j][a] * hi[a];
                            r[j][0] += u < w2 ? u : w2;
                            r[j][1] += u < w2 ? w2 : u;
                        }
                    }
                    xmin = r[0][0];
                    xmax = r[0][1];
                    ymin = r[1][0];
                    ymax = r[1][1];
                    zmin = r[2][0];
                    zmax = r[2][1];
                }
                for (int k = 0; k < 8 && c->cam.perspective; k++) {
                    double q[3] = { k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1],
                                    k & 4 ? hi[2] : lo[2] };
                    double pw[3], s[3];
                    mat4_apply(pw, m, q);
                    camera_project(&c->cam, pw, s);
                    for (int a = 0; a < 3; a++) {
                        ctr[a] += pw[a] / 8;
                    }
                    if (!(isfinite(s[0]) && isfinite(s[1]))) {
                        behind = true;
                        continue;
                    }
                    xmin = s[0] < xmin ? s[0] : xmin;
                    xmax = s[0] > xmax ? s[0] : xmax;
                    ymin = s[1] < ymin ? s[1] : ymin;
                    ymax = s[1] > ymax ? s[1] : ymax;
                    zmin = s[2] < zmin ? s[2] : zmin;
                    zmax = s[2] > zmax ? s[2] : zmax;
                }
                double ta = zmin, tb = zmax;
                if (c->cam.perspective) {
                    double rr = 0, dd = 0;
                    for (int k = 0; k < 8; k++) {
                        double q[3] = { k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1],
                                        k & 4 ? hi[2] : lo[2] }, pw[3];
                        mat4_apply(pw, m, q);
                        double r2 = 0;
                        for (int a = 0; a < 3; a++) {
                            r2 += (pw[a] - ctr[a]) * (pw[a] - ctr[a]);
                        }
                        rr = r2 > rr ? r2 : rr;
                    }
                    for (int a = 0; a < 3; a++) {
                        dd += (ctr[a] - c->cam.eye[a]) * (ctr[a] - c->cam.eye[a]);
                    }
                    ta = sqrt(dd) - sqrt(rr);
                    tb = sqrt(dd) + sqrt(rr);
                }
                /* margins for the rounding of rays and projections */
                ta -= 1e-3 * (1 + fabs(ta));
                tb += 1e-3 * (1 + fabs(tb));
                int x0, x1, y0, y1;
                if (behind) {
                    x0 = y0 = 0;
                    x1 = c->fhw - 1;
                    y1 = c->fhh - 1;
                } else {
                    /* a ray at px in [x, x + 1) uses the cell of floor(px): one
                     * pixel of margin either side */
                    x0 = vf_icl(floor((xmin - 1) / VREN_FH_CELL), c->fhw);
                    x1 = vf_icl(floor((xmax + 1) / VREN_FH_CELL), c->fhw);
                    y0 = vf_icl(floor((ymin - 1) / VREN_FH_CELL), c->fhh);
                    y1 = vf_icl(floor((ymax + 1) / VREN_FH_CELL), c->fhh);
                    x0 = x0 < 0 ? 0 : x0;
                    y0 = y0 < 0 ? 0 : y0;
                    x1 = x1 >= c->fhw ? c->fhw - 1 : x1;
                    y1 = y1 >= c->fhh ? c->fhh - 1 : y1;
                }
                float fa = (float)ta, fb = (float)tb;
                /* float rounding: outward */
                fa = (double)fa > ta ? nextafterf(fa, -INFINITY) : fa;
                fb = (double)fb < tb ? nextafterf(fb, INFINITY) : fb;
                for (int y = y0; y <= y1; y++) {
                    float *q = c->fh + 2 * ((size_t)y * (size_t)c->fhw);
                    for (int x = x0; x <= x1; x++) {
                        q[2 * x] = fa < q[2 * x] ? fa : q[2 * x];
                        q[2 * x + 1] = fb > q[2 * x + 1] ? fb : q[2 * x + 1];
                    }
                }
            }
        }
    }
    return ERR_OK;
}

/* The front map (orthographic): per pixel, the ray parameter where the ray
 * enters the union of the active bricks, from that union's front-facing
 * boundary faces (an active brick's face whose neighbour is inactive or
 * outside the grid, facing the eye), each rasterised as a parallelogram with
 * its linear depth.  Conservative: a pixel counts as covered when its square
 * meets the face (the face grown by half the pixel's extent in the face's
 * coordinates), and its depth is the plane's smallest over the square.  The
 * faces lie on the brick planes the walk uses (multiples of bs, and -0.5,
 * n - 0.5 at the grid's ends), so a ray meets no active brick's sample before
 * the map's value.  Much tighter than the cell map where the bricks'
 * bounding rectangles overlap (oblique views). */
static int
vf_fp_build(VCtx *c, Err *e)
{
    int w = c->o->view.w, h = c->o->view.h;
    c->fp = alloc_array((size_t)w * (size_t)h, sizeof(float), "front map", e);
    if (!c->fp) {
        return ERR_NOMEM;
    }
    for (size_t i = 0; i < (size_t)w * (size_t)h; i++) {
        c->fp[i] = INFINITY;
    }
    const VrenLevel *L = c->lv;
    const int *nb = L->nb;
    int last[3];
    for (int a = 0; a < 3; a++) {
        last[a] = (c->n[a] - 2) >> L->shift;
    }
    long long st[3] = { 1, nb[0], (long long)nb[0] * nb[1] };
    double (*pa)[4] = c->pa;
    for (int bz = 0; bz <= last[2]; bz++) {
        for (int by = 0; by <= last[1]; by++) {
            for (int bx = 0; bx <= last[0]; bx++) {
                int bb[3] = { bx, by, bz };
                long long bi = bx + st[1] * by + st[2] * bz;
                if (!c->active[bi]) {
                    continue;
                }
                double lo[3], hi[3];
                for (int a = 0; a < 3; a++) {
                    lo[a] = bb[a] == 0 ? -0.5 : (double)bb[a] * L->bs;
                    hi[a] = bb[a] == last[a] ? c->n[a] - 0.5 : (double)(bb[a] + 1) * L->bs;
                }
                for (int a = 0; a < 3; a++) {
                    /* the face the rays enter by: low side when they run +a */
                    if (c->rd[a] == 0) {
                        continue;
                    }
                    int side = c->rd[a] > 0 ? 0 : 1;
                    int nbk = bb[a] + (side ? 1 : -1);
                    if (nbk >= 0 && nbk <= last[a] && c->active[bi + (side ? st[a] : -st[a])]) {
                        continue;
                    }
                    int u = (a + 1) % 3, v = (a + 2) % 3;
                    double p0[3];
                    p0[a] = side ? hi[a] : lo[a];
                    p0[u] = lo[u];
                    p0[v] = lo[v];
                    /* screen (x, y, t) of the corner and along the face's edges */
                    double s0[3], eu[3], ev[3];
                    for (int j = 0; j < 3; j++) {
                        s0[j] = pa[j][3] + pa[j][0] * p0[0] + pa[j][1] * p0[1] +
                                pa[j][2] * p0[2];
                        eu[j] = pa[j][u] * (hi[u] - lo[u]);
                        ev[j] = pa[j][v] * (hi[v] - lo[v]);
                    }
                    double det = eu[0] * ev[1] - eu[1] * ev[0];
                    if (!(fabs(det) > 1e-9)) {
                        continue;   /* edge-on: the rays enter by another face */
                    }
                    /* (x, y) -> face coordinates (fu, fv) */
                    double iu0 = ev[1] / det, iu1 = -ev[0] / det;
                    double iv0 = -eu[1] / det, iv1 = eu[0] / det;
                    double gu = 0.5 * (fabs(iu0) + fabs(iu1)), gv = 0.5 * (fabs(iv0) + fabs(iv1));
                    /* depth along x and y on the face's plane */
                    double zx = eu[2] * iu0 + ev[2] * iv0, zy = eu[2] * iu1 + ev[2] * iv1;
                    double zpad = 0.5 * (fabs(zx) + fabs(zy));
                    double xs[4] = { s0[0], s0[0] + eu[0], s0[0] + ev[0], s0[0] + eu[0] + ev[0] };
                    double ys[4] = { s0[1], s0[1] + eu[1], s0[1] + ev[1], s0[1] + eu[1] + ev[1] };
                    double xa = xs[0], xb = xs[0], ya = ys[0], yb = ys[0];
                    for (int k = 1; k < 4; k++) {
                        xa = xs[k] < xa ? xs[k] : xa;
                        xb = xs[k] > xb ? xs[k] : xb;
                        ya = ys[k] < ya ? ys[k] : ya;
                        yb = ys[k] > yb ? ys[k] : yb;
                    }
                    int x0 = vf_icl(floor(xa - 1), w), x1 = vf_icl(floor(xb + 1), w);
                    int y0 = vf_icl(floor(ya - 1), h), y1 = vf_icl(floor(yb + 1), h);
                    x0 = x0 < 0 ? 0 : x0;
                    y0 = y0 < 0 ? 0 : y0;
                    x1 = x1 >= w ? w - 1 : x1;
                    y1 = y1 >= h ? h - 1 : y1;
                    for (int y = y0; y <= y1; y++) {
                        double dy = y + 0.5 - s0[1];
                        float *row = c->fp + (size_t)y * (size_t)w;
                        for (int x = x0; x <= x1; x++) {
                            double dx = x + 0.5 - s0[0];
                            double fu = iu0 * dx + iu1 * dy, fv = iv0 * dx + iv1 * dy;
                            if (fu < -gu || fu > 1 + gu || fv < -gv || fv > 1 + gv) {
                                continue;
                            }
                            double t = s0[2] + zx * dx + zy * dy - zpad;
                            t -= 1e-3 * (1 + fabs(t));
                            float ft = (float)t;
                            ft = (double)ft > t ? nextafterf(ft, -INFINITY) : ft;
                            row[x] = ft < row[x] ? ft : row[x];
                        }
                    }
                }
            }
        }
    }
    return ERR_OK;
}

int
vren_fast_setup(VCtx *c, Err *e)
{
    const VrenOpts *o = c->o;
    c->fast = VREN_FAST_NONE;
    c->fh = NULL;
    c->fp = NULL;
    if (o->n_cuts > 0 || c->n[0] < 2 || c->n[1] < 2 || c->n[2] < 2) {
        return ERR_OK;
    }
    for (int a = 0; a < 3; a++) {
        /* bricks 1 .. inner_hi[a] (so inner_hi[a] of them) need no clamping */
        int hi = (c->n[a] - 2) / c->lv->bs - 1;
        c->inner_hi[a] = hi > 0 ? hi : 0;
    }
    if (!c->cam.perspective) {
        /* orthographic rays: origin affine in (px, py), one direction */
        double ow[3], d[3], o1[3];
        camera_ray(&c->cam, 0, 0, ow, d);
        mat4_apply(c->ro, &c->to_ijk, ow);
        mat4_apply_dir(c->rd, &c->to_ijk, d);
        camera_ray(&c->cam, 1, 0, ow, d);
        mat4_apply(o1, &c->to_ijk, ow);
        for (int a = 0; a < 3; a++) {
            c->rx[a] = o1[a] - c->ro[a];
        }
        camera_ray(&c->cam, 0, 1, ow, d);
        mat4_apply(o1, &c->to_ijk, ow);
        for (int a = 0; a < 3; a++) {
            c->ry[a] = o1[a] - c->ro[a];
        }
    }
    /* orthographic: screen x, y and depth as affine maps of the index */
    double (*pa)[4] = c->pa;
    const Mat4 *m = &c->v->ijk_to_ras;
    if (!c->cam.perspective) {
        double q0[3] = { 0, 0, 0 }, w0[3], s0[3];
        mat4_apply(w0, m, q0);
        camera_project(&c->cam, w0, s0);
        for (int a = 0; a < 3; a++) {
            double q[3] = { a == 0, a == 1, a == 2 }, w1[3], s1[3];
            mat4_apply(w1, m, q);
            camera_project(&c->cam, w1, s1);
            for (int j = 0; j < 3; j++) {
                pa[j][a] = s1[j] - s0[j];
            }
        }
        for (int j = 0; j < 3; j++) {
            pa[j][3] = s0[j];
        }
    }
    if (o->tf.mode == TF_MIP) {
        c->fast = VREN_FAST_MIP;
        return ERR_OK;
    }
    if (!c->br->grad) {
        return ERR_OK;
    }
    int k = 0;
    for (int i = 0; i < o->tf.n; i++) {
        const TfTissue *t = &o->tf.t[i];
        c->tv[i] = (float)t->value;
        c->top[i] = (float)t->opacity;
        if (o->tf.mode == TF_SURFACE && t->opacity > 0) {
            c->fqa[k] = (float)t->value;
            c->fqw[k] = (float)(1 / t->width);
            c->qop[k] = (float)t->opacity;
            memcpy(c->qrgb[k], t->rgb, sizeof c->qrgb[k]);
            k++;
        }
    }
    c->igref = o->tf.grad_ref > 0 ? (float)(1 / o->tf.grad_ref) : 0;
    c->igmax = o->tf.grad_max > 0 ? (float)(1 / o->tf.grad_max) : 0;
    for (int i = 0; i <= VREN_SPEC_N + 1; i++) {
        double x = (double)i / VREN_SPEC_N;
        c->spec[i] = (float)(o->shade.specular * pow(x < 1 ? x : 1, o->shade.shininess));
    }
    if (!o->no_skip && !c->none) {
        /* orthographic: the front map is tighter, and the cell map's exit
         * bound saves less than it costs */
        int rc = c->cam.perspective ? vf_fh_build(c, e) : ERR_OK;
        if (!rc && !c->cam.perspective) {
            rc = vf_fp_build(c, e);
        }
        if (rc) {
            return rc;
        }
    }
    c->fast = VREN_FAST_COMPOSITE;
    return ERR_OK;
}

void
vren_fast_free(VCtx *c)
{
    alloc_free(c->fh);
    alloc_free(c->fp);
    c->fh = NULL;
    c->fp = NULL;
}
