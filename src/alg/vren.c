/* vren.c - ray-cast volume rendering (see vren.h and doc/vren.md). */
#include "vren.h"

#include <math.h>
#include <stddef.h>
#include <stdatomic.h>
#include <string.h>
#include <unistd.h>

#include "../core/alloc.h"
#include "../core/mat.h"
#include "../core/orient.h"
#include "../core/par.h"
#include "vren_int.h"

/* --- bricks ---------------------------------------------------------------- */

typedef struct BCtx {
    VrenBricks *b;
    const float *vals;
    int n[3];
    size_t sy, sz;
    double gm[3][3];       /* index gradient -> patient gradient (M^-T) */
    int phase;             /* 0: the per-voxel records, 1: the bricks */
    atomic_int next;
} BCtx;

/* |M^-T g| of the central difference at voxel (x, y, z), neighbours clamped
 * (the same differences vren_grad interpolates). */
static void
vren_bricks_gvec(const BCtx *c, int x, int y, int z, float out[3])
{
    int xm = x > 0 ? x - 1 : 0, xp = x < c->n[0] - 1 ? x + 1 : x;
    int ym = y > 0 ? y - 1 : 0, yp = y < c->n[1] - 1 ? y + 1 : y;
    int zm = z > 0 ? z - 1 : 0, zp = z < c->n[2] - 1 ? z + 1 : z;
    const float *q = c->vals;
    size_t r = (size_t)y * c->sy + (size_t)z * c->sz;
    double g[3];
    g[0] = 0.5 * (q[r + (size_t)xp] - q[r + (size_t)xm]);
    size_t rx = (size_t)x + (size_t)z * c->sz;
    g[1] = 0.5 * (q[rx + (size_t)yp * c->sy] - q[rx + (size_t)ym * c->sy]);
    size_t rz = (size_t)x + (size_t)y * c->sy;
    g[2] = 0.5 * (q[rz + (size_t)zp * c->sz] - q[rz + (size_t)zm * c->sz]);
    for (int a = 0; a < 3; a++) {
        out[a] = (float)(c->gm[a][0] * g[0] + c->gm[a][1] * g[1] + c->gm[a][2] * g[2]);
    }
}

static double
vren_bricks_gvox(const BCtx *c, int x, int y, int z)
{
    float g[3];
    vren_bricks_gvec(c, x, y, z, g);
    /* the stored floats bound what the cached trilinear gradient can reach */
    return sqrt((double)g[0] * g[0] + (double)g[1] * g[1] + (double)g[2] * g[2]);
}

/* One z slab of bricks: value min/max over what the cells' samples and
 * gradient stencils read, and the largest voxel gradient the cells'
 * trilinear gradients interpolate (a convex combination: an exact bound). */
static void
vren_bricks_slab(BCtx *c, int bz)
{
    VrenBricks *b = c->b;
    VrenLevel *L = &b->lv[0];
    const int *n = c->n;
    int bs = L->bs;
    if (b->grad && c->phase == 0) {
        int z1 = bz * bs + bs;
        z1 = z1 > n[2] ? n[2] : z1;
        for (int z = bz * bs; z < z1; z++) {
            for (int y = 0; y < n[1]; y++) {
                size_t r = (size_t)z * c->sz + (size_t)y * c->sy;
                float *g = b->grad + 4 * r;
                for (int x = 0; x < n[0]; x++, g += 4) {
                    g[0] = c->vals[r + (size_t)x];
                    vren_bricks_gvec(c, x, y, z, g + 1);
                }
            }
        }
    }
    if (b->cmax && c->phase == 0) {
        int z1 = bz * bs + bs;
        z1 = z1 > n[2] ? n[2] : z1;
        for (int z = bz * bs; z < z1; z++) {
            int zp = z + 1 < n[2] ? z + 1 : z;
            for (int y = 0; y < n[1]; y++) {
                int yp = y + 1 < n[1] ? y + 1 : y;
                const float *r00 = c->vals + (size_t)z * c->sz + (size_t)y * c->sy;
                const float *r10 = c->vals + (size_t)z * c->sz + (size_t)yp * c->sy;
                const float *r01 = c->vals + (size_t)zp * c->sz + (size_t)y * c->sy;
                const float *r11 = c->vals + (size_t)zp * c->sz + (size_t)yp * c->sy;
                float *out = b->cmax + (size_t)z * c->sz + (size_t)y * c->sy;
                for (int x = 0; x < n[0]; x++) {
                    int xp = x + 1 < n[0] ? x + 1 : x;
                    float m = r00[x];
                    m = r00[xp] > m ? r00[xp] : m;
                    m = r10[x] > m ? r10[x] : m;
                    m = r10[xp] > m ? r10[xp] : m;
                    m = r01[x] > m ? r01[x] : m;
                    m = r01[xp] > m ? r01[xp] : m;
                    m = r11[x] > m ? r11[x] : m;
                    m = r11[xp] > m ? r11[xp] : m;
                    out[x] = m;
                }
            }
        }
    }
    if (c->phase == 0) {
        return;
    }
    for (int by = 0; by < L->nb[1]; by++) {
        for (int bx = 0; bx < L->nb[0]; bx++) {
            /* cells i0 in [bs b, bs b + bs - 1] read voxels i0 - 1 .. i0 + 2 */
            int lo[3], hi[3], glo[3], ghi[3], bb[3] = { bx, by, bz };
            for (int a = 0; a < 3; a++) {
                lo[a] = bb[a] * bs - 1;
                hi[a] = bb[a] * bs + bs + 1;
                lo[a] = lo[a] < 0 ? 0 : lo[a];
                hi[a] = hi[a] > n[a] - 1 ? n[a] - 1 : hi[a];
                glo[a] = bb[a] * bs;
                ghi[a] = glo[a] + bs;
                ghi[a] = ghi[a] > n[a] - 1 ? n[a] - 1 : ghi[a];
            }
            float mn = INFINITY, mx = -INFINITY;
            for (int z = lo[2]; z <= hi[2]; z++) {
                for (int y = lo[1]; y <= hi[1]; y++) {
                    const float *row = c->vals + (size_t)z * c->sz + (size_t)y * c->sy;
                    for (int x = lo[0]; x <= hi[0]; x++) {
                        float f = row[x];
                        mn = f < mn ? f : mn;
                        mx = f > mx ? f : mx;
                    }
                }
            }
            double gx = 0;
            if (mx > mn && b->grad) {
                /* from the records (phase 0 made them all): the largest
                 * squared magnitude, one square root */
                double g2 = 0;
                for (int z = glo[2]; z <= ghi[2]; z++) {
                    for (int y = glo[1]; y <= ghi[1]; y++) {
                        const float *r = b->grad + 4 * ((size_t)z * c->sz + (size_t)y * c->sy);
                        for (int x = glo[0]; x <= ghi[0]; x++) {
                            const float *g = r + 4 * x + 1;
                            double q = (double)g[0] * g[0] + (double)g[1] * g[1] +
                                       (double)g[2] * g[2];
                            g2 = q > g2 ? q : g2;
                        }
                    }
                }
                gx = sqrt(g2);
            } else if (mx > mn) {
                for (int z = glo[2]; z <= ghi[2]; z++) {
                    for (int y = glo[1]; y <= ghi[1]; y++) {
                        for (int x = glo[0]; x <= ghi[0]; x++) {
                            double g = vren_bricks_gvox(c, x, y, z);
                            gx = g > gx ? g : gx;
                        }
                    }
                }
            }
            size_t i = (size_t)bx + (size_t)L->nb[0] * ((size_t)by + (size_t)L->nb[1] *
                                                      (size_t)bz);
            L->mn[i] = mn;
            L->mx[i] = mx;
            /* margin for the rounding of the interpolation */
            L->gx[i] = (float)(gx * (1 + 1e-5));
        }
    }
}

/* Level 1 from level 0: brick B's value and gradient ranges are exactly the
 * union of its (up to) 8 children's, since the children's reads (apron
 * included) cover the parent's and stay inside it. */
static void
vren_bricks_merge(VrenBricks *b)
{
    const VrenLevel *f = &b->lv[0];
    VrenLevel *p = &b->lv[1];
    for (int z = 0; z < p->nb[2]; z++) {
        for (int y = 0; y < p->nb[1]; y++) {
            for (int x = 0; x < p->nb[0]; x++) {
                float mn = INFINITY, mx = -INFINITY, gx = 0;
                for (int k = 0; k < 8; k++) {
                    int cx = 2 * x + (k & 1), cy = 2 * y + ((k >> 1) & 1);
                    int cz = 2 * z + ((k >> 2) & 1);
                    if (cx >= f->nb[0] || cy >= f->nb[1] || cz >= f->nb[2]) {
                        continue;
                    }
                    size_t i = (size_t)cx + (size_t)f->nb[0] * ((size_t)cy + (size_t)f->nb[1] *
                                                                (size_t)cz);
                    mn = f->mn[i] < mn ? f->mn[i] : mn;
                    mx = f->mx[i] > mx ? f->mx[i] : mx;
                    gx = f->gx[i] > gx ? f->gx[i] : gx;
                }
                size_t j = (size_t)x + (size_t)p->nb[0] * ((size_t)y + (size_t)p->nb[1] *
                                                           (size_t)z);
                p->mn[j] = mn;
                p->mx[j] = mx;
                p->gx[j] = gx;
            }
        }
    }
}

static void
vren_bricks_worker(void *p, int worker)
{
    BCtx *c = p;
    for (;;) {
        int bz = atomic_fetch_add(&c->next, 1);
        if (bz >= c->b->lv[0].nb[2]) {
            break;
        }
        vren_bricks_slab(c, bz);
    }
}

int
vren_bricks_new(VrenBricks **out, Vol *v, Err *e)
{
    return vren_bricks_make(out, v, true, e);
}

int
vren_bricks_make(VrenBricks **out, Vol *v, bool grads, Err *e)
{
    *out = NULL;
    const float *vals = vol_values(v, e);
    if (!vals) {
        return e->code ? e->code : ERR_NOMEM;
    }
    Mat4 inv;
    if (!mat4_invert(&inv, &v->ijk_to_ras)) {
        return err_set(e, ERR_RANGE, "volume: the voxel-to-patient matrix is singular");
    }
    VrenBricks *b = alloc_zero(1, sizeof *b, "volume bricks", e);
    if (!b) {
        return ERR_NOMEM;
    }
    BCtx c;
    memset(&c, 0, sizeof c);
    for (int a = 0; a < 3; a++) {
        c.n[a] = (int)v->dim[a];
        for (int j = 0; j < 3; j++) {
            c.gm[a][j] = inv.m[j][a];
        }
    }
    for (int l = 0; l < 2; l++) {
        VrenLevel *L = &b->lv[l];
        L->shift = l == 0 ? 2 : 3;
        L->bs = 1 << L->shift;
        size_t nbt = 1;
        for (int a = 0; a < 3; a++) {
            L->nb[a] = (c.n[a] + L->bs - 1) / L->bs;
            nbt *= (size_t)L->nb[a];
        }
        L->mn = alloc_array(nbt, sizeof *L->mn, "volume bricks", e);
        L->mx = alloc_array(nbt, sizeof *L->mx, "volume bricks", e);
        L->gx = alloc_array(nbt, sizeof *L->gx, "volume bricks", e);
        if (!L->mn || !L->mx || !L->gx) {
            vren_bricks_free(b);
            return ERR_NOMEM;
        }
    }
    size_t nv = vol_count(v);
    if (grads && nv <= VREN_GRAD_MAX_BYTES / (4 * sizeof(float))) {
        Err e2;
        err_clear(&e2);
        /* optional: without the memory the gradients are computed per sample */
        b->grad = alloc_array(nv, 4 * sizeof(float), "volume gradients", &e2);
        err_clear(&e2);
        b->cmax = alloc_array(nv, sizeof(float), "volume cell maxima", &e2);
    }
    c.b = b;
    c.vals = vals;
    c.sy = (size_t)c.n[0];
    c.sz = (size_t)c.n[0] * (size_t)c.n[1];
    int nt = par_threads(0, b->lv[0].nb[2]);
    /* two passes over the z slabs: the records, then the bricks (whose
     * ranges reach into the next slab's records) */
    for (c.phase = 0; c.phase < 2; c.phase++) {
        atomic_init(&c.next, 0);
        par_run(nt, vren_bricks_worker, &c);
    }
    vren_bricks_merge(b);
    *out = b;
    return ERR_OK;
}

void
vren_bricks_free(VrenBricks *b)
{
    if (b) {
        for (int l = 0; l < 2; l++) {
            alloc_free(b->lv[l].mn);
            alloc_free(b->lv[l].mx);
            alloc_free(b->lv[l].gx);
        }
        alloc_free(b->grad);
        alloc_free(b->cmax);
        alloc_free(b);
    }
}

/* --- cuts -------------------------------------------------------------------- */

void
vren_cut_voxels(VrenCut *c, const Vol *v, const double lo[3], const double hi[3])
{
    Mat4 inv;
    if (!mat4_invert(&inv, &v->ijk_to_ras)) {
        mat4_identity(&inv);
    }
    for (int a = 0; a < 3; a++) {
        double len = hi[a] - lo[a] + 1.0;
        len = len > 1e-9 ? len : 1e-9;
        for (int j = 0; j < 4; j++) {
            c->m[a][j] = inv.m[a][j] / len;
        }
        c->m[a][3] -= (lo[a] - 0.5) / len;
    }
}

int
vren_cut_box(VrenCut *c, const double centre[3], const double axes[3][3], const double half[3],
             Err *e)
{
    for (int a = 0; a < 3; a++) {
        double l = sqrt(axes[a][0] * axes[a][0] + axes[a][1] * axes[a][1] +
                        axes[a][2] * axes[a][2]);
        if (!(l > 0) || !isfinite(l) || !(half[a] > 0) || !isfinite(half[a])) {
            return err_set(e, ERR_RANGE, "cut box: axis %d has length %g and half-size %g;"
                           " want both > 0", a + 1, l, half[a]);
        }
        /* u = (dot(p - centre, axis) / half + 1) / 2 */
        double s = 1.0 / (2.0 * half[a] * l), dc = 0;
        for (int j = 0; j < 3; j++) {
            c->m[a][j] = axes[a][j] * s;
            dc += axes[a][j] * s * centre[j];
        }
        c->m[a][3] = 0.5 - dc;
    }
    return ERR_OK;
}

/* Ray parameter interval inside the cut; false when the ray misses it. */
static bool
vren_cut_hit(const VrenCut *c, const double o[3], const double d[3], VCut *out)
{
    double t0 = -INFINITY, t1 = INFINITY;
    int axis = 0, side = 0;
    for (int a = 0; a < 3; a++) {
        double ob = c->m[a][0] * o[0] + c->m[a][1] * o[1] + c->m[a][2] * o[2] + c->m[a][3];
        double db = c->m[a][0] * d[0] + c->m[a][1] * d[1] + c->m[a][2] * d[2];
        if (db == 0) {
            if (ob < 0 || ob > 1) {
                return false;
            }
            continue;
        }
        double ta = (0 - ob) / db, tb = (1 - ob) / db;
        int sb = 1;
        if (ta > tb) {
            double s = ta;
            ta = tb;
            tb = s;
            sb = 0;
        }
        t0 = ta > t0 ? ta : t0;
        if (tb < t1) {
            t1 = tb;
            axis = a;
            side = sb;
        }
    }
    if (!(t0 < t1)) {
        return false;
    }
    out->t0 = t0;
    out->t1 = t1;
    out->axis = axis;
    out->side = side;
    return true;
}

/* --- sampling ----------------------------------------------------------------- */

static inline void
vren_cell(const VCtx *c, const double p[3], int i0[3], double f[3])
{
    for (int a = 0; a < 3; a++) {
        double q = p[a];
        int n = c->n[a];
        if (n == 1) {
            i0[a] = 0;
            f[a] = 0;
            continue;
        }
        /* written so that NaN clamps to 0 too: (int) of NaN is undefined */
        q = q >= 0 ? (q > n - 1 ? n - 1 : q) : 0;
        int i = (int)q;
        i = i > n - 2 ? n - 2 : i;
        i0[a] = i;
        f[a] = q - i;
    }
}

static inline double
vren_tri(const VCtx *c, const int i0[3], const double f[3])
{
    size_t dx = c->n[0] > 1 ? 1 : 0, dy = c->n[1] > 1 ? c->sy : 0, dz = c->n[2] > 1 ? c->sz : 0;
    const float *q = c->vals + (size_t)i0[0] + (size_t)i0[1] * c->sy + (size_t)i0[2] * c->sz;
    double c00 = q[0] + f[0] * (q[dx] - q[0]);
    double c10 = q[dy] + f[0] * (q[dy + dx] - q[dy]);
    double c01 = q[dz] + f[0] * (q[dz + dx] - q[dz]);
    double c11 = q[dz + dy] + f[0] * (q[dz + dy + dx] - q[dz + dy]);
    double c0 = c00 + f[1] * (c10 - c00);
    double c1 = c01 + f[1] * (c11 - c01);
    return c0 + f[2] * (c1 - c0);
}

double
vren_value_at(Vol *v, const float *vals, const double ijk[3])
{
    VCtx c;
    for (int a = 0; a < 3; a++) {
        c.n[a] = (int)v->dim[a];
    }
    c.sy = v->dim[0];
    c.sz = v->dim[0] * v->dim[1];
    c.vals = vals;
    int i0[3];
    double f[3];
    vren_cell(&c, ijk, i0, f);
    return vren_tri(&c, i0, f);
}

/* Central difference at voxel (x, y, z), neighbours clamped. */
static inline void
vren_grad_voxel(const VCtx *c, int x, int y, int z, double g[3])
{
    int xm = x > 0 ? x - 1 : 0, xp = x < c->n[0] - 1 ? x + 1 : x;
    int ym = y > 0 ? y - 1 : 0, yp = y < c->n[1] - 1 ? y + 1 : y;
    int zm = z > 0 ? z - 1 : 0, zp = z < c->n[2] - 1 ? z + 1 : z;
    size_t r = (size_t)y * c->sy + (size_t)z * c->sz;
    const float *q = c->vals;
    g[0] = 0.5 * (q[r + (size_t)xp] - q[r + (size_t)xm]);
    size_t rx = (size_t)x + (size_t)z * c->sz;
    g[1] = 0.5 * (q[rx + (size_t)yp * c->sy] - q[rx + (size_t)ym * c->sy]);
    size_t rz = (size_t)x + (size_t)y * c->sy;
    g[2] = 0.5 * (q[rz + (size_t)zp * c->sz] - q[rz + (size_t)zm * c->sz]);
}

/* Gradient in patient units (per mm), trilinear in the voxel gradients. */
static void
vren_grad(const VCtx *c, const int i0[3], const double f[3], double gw[3])
{
    double g[3] = { 0, 0, 0 };
    for (int k = 0; k < 8; k++) {
        int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
        int x = i0[0] + (c->n[0] > 1 ? dx : 0);
        int y = i0[1] + (c->n[1] > 1 ? dy : 0);
        int z = i0[2] + (c->n[2] > 1 ? dz : 0);
        double w = (dx ? f[0] : 1 - f[0]) * (dy ? f[1] : 1 - f[1]) * (dz ? f[2] : 1 - f[2]);
        if (w == 0) {
            continue;
        }
        double gv[3];
        vren_grad_voxel(c, x, y, z, gv);
        g[0] += w * gv[0];
        g[1] += w * gv[1];
        g[2] += w * gv[2];
    }
    for (int a = 0; a < 3; a++) {
        gw[a] = c->gm[a][0] * g[0] + c->gm[a][1] * g[1] + c->gm[a][2] * g[2];
    }
}

/* Whether a sample of value f whose gradient magnitude is at most gb can
 * be visible: tf_may_show for one value, inline, with the tissues that can
 * show listed per frame.  Consistent with tf_classify's tests. */
static inline bool
vren_may(const VCtx *c, double f, double gb)
{
    if (c->tf->mode == TF_SURFACE) {
        for (int i = 0; i < c->nq; i++) {
            if (fabs(c->qa[i] - f) <= c->qb[i] * gb) {
                return true;
            }
        }
        return false;
    }
    if (!(gb > 0)) {
        return false;
    }
    for (int i = 0; i < c->nq; i++) {
        if (f >= c->qa[i] && f <= c->qb[i]) {
            return true;
        }
    }
    return false;
}

/* vren_grad for a cell whose whole stencil lies inside the volume: the same
 * sums in the same order, with no clamping. */
static inline void
vren_grad_in(const VCtx *c, const int i0[3], const double f[3], double gw[3])
{
    const float *q = c->vals + (size_t)i0[0] + (size_t)i0[1] * c->sy + (size_t)i0[2] * c->sz;
    size_t sy = c->sy, sz = c->sz;
    double g[3] = { 0, 0, 0 };
    for (int k = 0; k < 8; k++) {
        int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
        double w = (dx ? f[0] : 1 - f[0]) * (dy ? f[1] : 1 - f[1]) * (dz ? f[2] : 1 - f[2]);
        if (w == 0) {
            continue;
        }
        const float *r = q + (size_t)dx + (dy ? sy : 0) + (dz ? sz : 0);
        g[0] += w * (0.5 * (r[1] - r[-1]));
        g[1] += w * (0.5 * (r[sy] - r[-(ptrdiff_t)sy]));
        g[2] += w * (0.5 * (r[sz] - r[-(ptrdiff_t)sz]));
    }
    for (int a = 0; a < 3; a++) {
        gw[a] = c->gm[a][0] * g[0] + c->gm[a][1] * g[1] + c->gm[a][2] * g[2];
    }
}

/* vren_tri from the cached records: the same value (the same floats, the
 * same arithmetic). */
static inline double
vren_tri_cached(const VCtx *c, const int i0[3], const double f[3])
{
    size_t dx = c->n[0] > 1 ? 4 : 0, dy = c->n[1] > 1 ? 4 * c->sy : 0;
    size_t dz = c->n[2] > 1 ? 4 * c->sz : 0;
    const float *q = c->br->grad + 4 * ((size_t)i0[0] + (size_t)i0[1] * c->sy +
                                        (size_t)i0[2] * c->sz);
    double c00 = q[0] + f[0] * (q[dx] - q[0]);
    double c10 = q[dy] + f[0] * (q[dy + dx] - q[dy]);
    double c01 = q[dz] + f[0] * (q[dz + dx] - q[dz]);
    double c11 = q[dz + dy] + f[0] * (q[dz + dy + dx] - q[dz + dy]);
    double c0 = c00 + f[1] * (c10 - c00);
    double c1 = c01 + f[1] * (c11 - c01);
    return c0 + f[2] * (c1 - c0);
}

/* The cached voxel gradients, trilinear (the same weights as vren_grad). */
static inline void
vren_grad_cached(const VCtx *c, const int i0[3], const double f[3], double gw[3])
{
    size_t dx = c->n[0] > 1 ? 4 : 0, dy = c->n[1] > 1 ? 4 * c->sy : 0;
    size_t dz = c->n[2] > 1 ? 4 * c->sz : 0;
    const float *q = c->br->grad + 4 * ((size_t)i0[0] + (size_t)i0[1] * c->sy +
                                        (size_t)i0[2] * c->sz) + 1;
    double fx = f[0], fy = f[1], fz = f[2];
    for (int a = 0; a < 3; a++) {
        const float *r = q + a;
        double c00 = r[0] + fx * (r[dx] - r[0]);
        double c10 = r[dy] + fx * (r[dy + dx] - r[dy]);
        double c01 = r[dz] + fx * (r[dz + dx] - r[dz]);
        double c11 = r[dz + dy] + fx * (r[dz + dy + dx] - r[dz + dy]);
        double c0 = c00 + fy * (c10 - c00);
        double c1 = c01 + fy * (c11 - c01);
        gw[a] = c0 + fz * (c1 - c0);
    }
}

/* --- one ray ------------------------------------------------------------------ */

static inline int
vren_brick_of(const VCtx *c, const int i0[3], int b[3])
{
    for (int a = 0; a < 3; a++) {
        b[a] = i0[a] >> c->lv->shift;
    }
    return b[0] + c->lv->nb[0] * (b[1] + c->lv->nb[1] * b[2]);
}

/* Ray parameter at which the ray (index space oi + t di) leaves brick b. */
static double
vren_brick_exit(const VCtx *c, const int b[3], const double oi[3], const double di[3],
                const double idi[3])
{
    double t = INFINITY;
    for (int a = 0; a < 3; a++) {
        if (di[a] > 0) {
            double hi = (b[a] + 1) * c->lv->bs;
            if (b[a] == c->lv->nb[a] - 1 || hi >= c->n[a] - 1) {
                hi = c->n[a] - 0.5;
            }
            double ta = (hi - oi[a]) * idi[a];
            t = ta < t ? ta : t;
        } else if (di[a] < 0) {
            double lo = b[a] * c->lv->bs;
            if (b[a] == 0) {
                lo = -0.5;
            }
            double ta = (lo - oi[a]) * idi[a];
            t = ta < t ? ta : t;
        }
    }
    return t;
}

static void
vren_shade(const VCtx *c, const double gw[3], const double d[3], const float rgb[3],
           double out[3])
{
    const VrenOpts *o = c->o;
    if (!o->shading) {
        out[0] = rgb[0];
        out[1] = rgb[1];
        out[2] = rgb[2];
        return;
    }
    double v[3] = { -d[0], -d[1], -d[2] };
    double gl = sqrt(gw[0] * gw[0] + gw[1] * gw[1] + gw[2] * gw[2]);
    double n[3];
    if (gl > 0 && isfinite(gl)) {
        n[0] = -gw[0] / gl;
        n[1] = -gw[1] / gl;
        n[2] = -gw[2] / gl;
        if (n[0] * v[0] + n[1] * v[1] + n[2] * v[2] < 0) {
            n[0] = -n[0];
            n[1] = -n[1];
            n[2] = -n[2];
        }
    } else {
        /* flat region: no normal; lit as if facing the viewer (decided) */
        n[0] = v[0];
        n[1] = v[1];
        n[2] = v[2];
    }
    double dif, spec;
    shade_terms(&o->shade, n, c->light, v, &dif, &spec);
    for (int k = 0; k < 3; k++) {
        out[k] = rgb[k] * dif + 255.0 * spec;
    }
}

bool
vren_clip(const VCtx *c, const double oi[3], const double di[3], double *t0_out,
          double *t1_out)
{
    double t0 = -INFINITY, t1 = INFINITY;
    for (int a = 0; a < 3; a++) {
        double lo = c->hull[0][a], hi = c->hull[1][a];
        if (di[a] == 0) {
            if (oi[a] < lo || oi[a] > hi) {
                t1 = -INFINITY;
            }
            continue;
        }
        double ta = (lo - oi[a]) / di[a], tb = (hi - oi[a]) / di[a];
        if (ta > tb) {
            double s = ta;
            ta = tb;
            tb = s;
        }
        t0 = ta > t0 ? ta : t0;
        t1 = tb < t1 ? tb : t1;
    }
    if (!c->cam.perspective || t0 < 0) {
        t0 = t0 < 0 && c->cam.perspective ? 0 : t0;
    }
    /* a chord of the footprint is at most its diagonal: the bound on the
     * samples of any ray (never reached but by rounding or a bad ray) */
    t1 = t1 - t0 > c->tspan ? t0 + c->tspan : t1;
    *t0_out = t0;
    *t1_out = t1;
    return t0 <= t1 && isfinite(t0) && isfinite(t1);
}

/* Casts the ray through (px, py): rgb[3] (or value) and depth. */
static void
vren_ray(const VCtx *c, double px, double py, float *pix, float *dep)
{
    const VrenOpts *o = c->o;
    const Tf *tf = c->tf;
    double ow[3], d[3], oi[3], di[3];
    camera_ray(&c->cam, px, py, ow, d);
    mat4_apply(oi, &c->to_ijk, ow);
    mat4_apply_dir(di, &c->to_ijk, d);
    bool mip = tf->mode == TF_MIP;
    double dfwd = d[0] * c->cam.fwd[0] + d[1] * c->cam.fwd[1] + d[2] * c->cam.fwd[2];
    double t0, t1;
    bool in_hull = vren_clip(c, oi, di, &t0, &t1);
    double acc[3] = { 0, 0, 0 }, A = 0, best = -INFINITY, tbest = NAN, tdepth = NAN;
    bool any = false;
    if (in_hull && !c->none) {
        VCut cuts[VREN_CUTS_MAX];
        int nc = 0;
        for (int k = 0; k < o->n_cuts; k++) {
            if (vren_cut_hit(&o->cuts[k], ow, d, &cuts[nc]) && cuts[nc].t1 >= t0 &&
                cuts[nc].t0 <= t1) {
                cuts[nc].idx = k;
                nc++;
            }
        }
        double step = c->step, istep = 1.0 / step;
        double idi[3] = { di[0] != 0 ? 1.0 / di[0] : 0, di[1] != 0 ? 1.0 / di[1] : 0,
                          di[2] != 0 ? 1.0 / di[2] : 0 };
        double kk = ceil(t0 / step);
        double kend = floor(t1 / step);
        bool was_cut = false;
        int wall = -1;
        double ert = o->ert;
        /* each pass takes kk up by at least 1 (|kk| < 2^52, vren_render),
         * and kend - kk <= c->nmax (vren_clip): the bound only holds it */
        for (double left = c->nmax + 2; kk <= kend && left > 0; left -= 1) {
            double t = kk * step;
            /* inside a cut? */
            int in = -1;
            for (int k = 0; k < nc; k++) {
                if (t >= cuts[k].t0 && t <= cuts[k].t1) {
                    in = k;
                    break;
                }
            }
            if (in >= 0) {
                was_cut = true;
                wall = in;
                double tn = ceil(cuts[in].t1 / step);
                kk = tn > kk + 1 ? tn : kk + 1;
                continue;
            }
            double p[3] = { oi[0] + t * di[0], oi[1] + t * di[1], oi[2] + t * di[2] };
            int i0[3], b[3];
            double fr[3];
            vren_cell(c, p, i0, fr);
            if (was_cut && !mip) {
                was_cut = false;
                double f = vren_tri(c, i0, fr);
                any = true;
                if (f >= c->wall_min) {
                    /* an opaque wall: the grey of the value, lit by the face normal */
                    const VCut *cw = &cuts[wall];
                    int ci = cw->idx;
                    double nw[3];
                    for (int j = 0; j < 3; j++) {
                        /* the gradient of the box coordinate is the face normal;
                         * -normal is what vren_shade expects as a gradient */
                        nw[j] = o->cuts[ci].m[cw->axis][j] * (cw->side ? -1.0 : 1.0);
                    }
                    double g = (f - tf->lo) / (tf->hi - tf->lo);
                    g = g < 0 ? 0 : (g > 1 ? 1 : g);
                    float grey[3] = { (float)(255 * g), (float)(255 * g), (float)(255 * g) };
                    double col[3];
                    vren_shade(c, nw, d, grey, col);
                    for (int j = 0; j < 3; j++) {
                        acc[j] += (1 - A) * col[j];
                    }
                    if (isnan(tdepth)) {
                        tdepth = t;
                    }
                    A = 1;
                    break;
                }
            }
            was_cut = false;
            int bi = vren_brick_of(c, i0, b);
            bool skip;
            if (mip) {
                skip = !o->no_skip && c->lv->mx[bi] <= best;
            } else {
                skip = !o->no_skip && !c->active[bi];
            }
            if (skip) {
                any = true;
                double te = vren_brick_exit(c, b, oi, di, idi);
                /* a sample within rounding of the exit is looked at again
                 * (it is in this brick or the next), never jumped over */
                double tn = ceil(te * istep - 1e-6);
                /* never past a cut's start: the cut decides what follows it */
                for (int k = 0; k < nc; k++) {
                    if (cuts[k].t0 > t && cuts[k].t0 < te) {
                        double tc = ceil(cuts[k].t0 / step);
                        tn = tc < tn ? tc : tn;
                    }
                }
                kk = tn > kk + 1 ? tn : kk + 1;
                continue;
            }
            /* mip reads the plain values: a quarter of the memory */
            double f = c->br->grad && !mip ? vren_tri_cached(c, i0, fr) : vren_tri(c, i0, fr);
            any = true;
            if (mip) {
                if (f > best) {
                    best = f;
                    tbest = t;
                }
                kk += 1;
                continue;
            }
            if (!vren_may(c, f, c->bgmax[bi])) {
                kk += 1;
                continue;
            }
            double gw[3];
            if (c->br->grad) {
                vren_grad_cached(c, i0, fr, gw);
            } else if (i0[0] >= 1 && i0[0] + 2 < c->n[0] && i0[1] >= 1 && i0[1] + 2 < c->n[1] &&
                i0[2] >= 1 && i0[2] + 2 < c->n[2]) {
                vren_grad_in(c, i0, fr, gw);
            } else {
                vren_grad(c, i0, fr, gw);
            }
            double gl = sqrt(gw[0] * gw[0] + gw[1] * gw[1] + gw[2] * gw[2]);
            float rgb[3];
            double a = tf_classify(tf, f, gl, rgb);
            if (a > 0) {
                if (c->ratio != 1.0) {
                    a = a >= 1 ? 1 : 1.0 - exp(log1p(-a) * c->ratio);
                }
                double col[3];
                vren_shade(c, gw, d, rgb, col);
                double w = (1 - A) * a;
                acc[0] += w * col[0];
                acc[1] += w * col[1];
                acc[2] += w * col[2];
                A += w;
                if (A >= 0.5 && isnan(tdepth)) {
                    tdepth = t;
                }
                if (A >= ert) {
                    break;
                }
            }
            kk += 1;
        }
    }
    if (mip) {
        pix[0] = (any && best > -INFINITY) ? (float)best : NAN;
        if (dep) {
            *dep = isnan(tbest) ? NAN : (float)(tbest * dfwd);
        }
        return;
    }
    for (int k = 0; k < 3; k++) {
        double v = acc[k] + (1 - A) * o->bg[k];
        pix[k] = (float)(v > 255 ? 255 : (v < 0 ? 0 : v));
    }
    if (dep) {
        *dep = isnan(tdepth) ? NAN : (float)(tdepth * dfwd);
    }
}

/* --- threads ------------------------------------------------------------------ */

/* One tile of band_rows x band_rows pixels (tiles, not rows: neighbouring
 * rays reuse the cache lines of the voxels and gradients they read). */
static void
vren_band(VCtx *c, int band)
{
    int k = c->o->preview;
    int w = c->img->w, h = c->img->h;
    int ts = c->band_rows;
    int y0 = band / c->ntx * ts, y1 = y0 + ts;
    int x0 = band % c->ntx * ts, x1 = x0 + ts;
    y1 = y1 > h ? h : y1;
    x1 = x1 > w ? w : x1;
    int nc = c->img->nc;
    for (int y = y0; y < y1; y += k) {
        for (int x = x0; x < x1; x += k) {
            float pix[3], dep;
            int bw = x + k > x1 ? x1 - x : k, bh = y + k > y1 ? y1 - y : k;
            double px = x + 0.5 * bw, py = y + 0.5 * bh;
            if (c->fast == VREN_FAST_COMPOSITE) {
                vren_ray_composite(c, px, py, pix, &dep);
            } else if (c->fast == VREN_FAST_MIP) {
                vren_ray_mip(c, px, py, pix, &dep);
            } else {
                vren_ray(c, px, py, pix, &dep);
            }
            for (int yy = y; yy < y + bh; yy++) {
                for (int xx = x; xx < x + bw; xx++) {
                    memcpy(img_px(c->img, xx, yy), pix, (size_t)nc * sizeof *pix);
                    if (c->depth) {
                        *img_px(c->depth, xx, yy) = dep;
                    }
                }
            }
        }
    }
}

static void
vren_worker(void *p, int worker)
{
    VCtx *c = p;
    for (;;) {
        if (atomic_load(&c->stop)) {
            break;
        }
        int b = atomic_fetch_add(&c->next, 1);
        if (b >= c->nbands) {
            break;
        }
        vren_band(c, b);
        if (progress_step(c->pg, 1)) {
            atomic_store(&c->stop, true);
        }
    }
}

/* --- setup -------------------------------------------------------------------- */

void
vren_opts_default(VrenOpts *o)
{
    memset(o, 0, sizeof *o);
    view_default(&o->view);
    shade_default(&o->shade);
    static const float skin[3] = { 225, 180, 150 };
    tf_surface(&o->tf, 0, 1.5, 1.0, skin);
    o->shading = true;
    o->ert = 0.99;
    o->preview = 1;
}

static void
vren_footprint(const Vol *v, double bmin[3], double bmax[3])
{
    for (int a = 0; a < 3; a++) {
        bmin[a] = INFINITY;
        bmax[a] = -INFINITY;
    }
    for (int k = 0; k < 8; k++) {
        double ijk[3], p[3];
        for (int a = 0; a < 3; a++) {
            ijk[a] = ((k >> a) & 1) ? (double)v->dim[a] - 0.5 : -0.5;
        }
        mat4_apply(p, &v->ijk_to_ras, ijk);
        for (int a = 0; a < 3; a++) {
            bmin[a] = p[a] < bmin[a] ? p[a] : bmin[a];
            bmax[a] = p[a] > bmax[a] ? p[a] : bmax[a];
        }
    }
}

int
vren_camera(Camera *c, const Vol *v, const View *view, Err *e)
{
    double bmin[3], bmax[3];
    vren_footprint(v, bmin, bmax);
    return view_camera(c, view, bmin, bmax, e);
}

static void
vren_img_meta(Img *im, const Camera *cam)
{
    double l[3] = { -cam->right[0], -cam->right[1], -cam->right[2] };
    double d[3] = { -cam->up[0], -cam->up[1], -cam->up[2] };
    memset(im->edge, 0, sizeof im->edge);
    im->edge[IMG_EDGE_LEFT][0] = orient_letter(l);
    im->edge[IMG_EDGE_RIGHT][0] = orient_letter(cam->right);
    im->edge[IMG_EDGE_TOP][0] = orient_letter(cam->up);
    im->edge[IMG_EDGE_BOTTOM][0] = orient_letter(d);
    if (!cam->perspective) {
        double s = 1.0 / cam->scale;
        im->spacing[0] = im->spacing[1] = s;
        im->has_pos = true;
        for (int j = 0; j < 3; j++) {
            im->ux[j] = cam->right[j] * s;
            im->uy[j] = -cam->up[j] * s;
            im->org[j] = cam->center[j] + (0.5 - cam->cx) * im->ux[j] +
                         (0.5 - cam->cy) * im->uy[j];
        }
    }
}

/* What the ray loops assume of the geometry, so that no value can make a
 * ray crash or spin: a finite matrix with a finite inverse, a footprint
 * whose size is a finite number (not over- or underflowing: the camera's
 * sphere is the footprint's), and ray parameters (mm from the eye) far
 * below 2^52 steps, so that a sample counter always moves on. */
static int
vren_geometry_check(const VCtx *c, const Vol *v, Err *e)
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 4; j++) {
            if (!isfinite(v->ijk_to_ras.m[i][j]) || !isfinite(c->to_ijk.m[i][j])) {
                return err_set(e, ERR_RANGE, "volume: the voxel-to-patient matrix or its"
                               " inverse is not finite");
            }
        }
    }
    double bmin[3], bmax[3], ext[3], big = 0;
    vren_footprint(v, bmin, bmax);
    for (int a = 0; a < 3; a++) {
        ext[a] = bmax[a] - bmin[a];
        big = ext[a] > big ? ext[a] : big;
    }
    double d2 = 0;
    for (int a = 0; a < 3 && big > 0 && isfinite(big); a++) {
        d2 += (ext[a] / big) * (ext[a] / big);
    }
    double diag = big * sqrt(d2);   /* scaled: no overflow on the way */
    if (!(diag > 0) || !isfinite(diag) || !(fabs(2 * c->cam.radius - diag) <= 1e-6 * diag)) {
        return err_set(e, ERR_RANGE, "volume: its footprint (%g mm across) is too large or too"
                       " small to render", diag);
    }
    double reach = (fabs(c->cam.dist) + 2 * c->cam.radius) / c->step;
    if (!(reach < 0x1p50)) {
        return err_set(e, ERR_RANGE, "volume: the view reaches %g steps of %g mm: too far",
                       reach, c->step);
    }
    return ERR_OK;
}

double
vren_min_spacing(const Vol *v)
{
    double s = INFINITY;
    for (int a = 0; a < 3; a++) {
        double c = mat4_col_norm(&v->ijk_to_ras, a);
        s = c > 0 && c < s ? c : s;
    }
    return isfinite(s) ? s : 1.0;
}

int
vren_render(Img **img, Img **depth, Vol *v, const VrenOpts *o, Progress *pg, Err *e)
{
    if (img) {
        *img = NULL;
    }
    if (depth) {
        *depth = NULL;
    }
    int rc;
    VCtx c;
    memset(&c, 0, sizeof c);
    c.o = o;
    c.tf = &o->tf;
    c.v = v;
    c.pg = pg;
    if ((rc = tf_check(&o->tf, e))) {
        return rc;
    }
    if (o->preview < 1 || o->preview > 64) {
        return err_set(e, ERR_RANGE, "preview level %d: want 1..64", o->preview);
    }
    if (o->n_cuts < 0 || o->n_cuts > VREN_CUTS_MAX || (o->n_cuts > 0 && !o->cuts)) {
        return err_set(e, ERR_RANGE, "%d cut-away blocks: at most %d", o->n_cuts,
                       VREN_CUTS_MAX);
    }
    if ((rc = vren_camera(&c.cam, v, &o->view, e))) {
        return rc;
    }
    if (!mat4_invert(&c.to_ijk, &v->ijk_to_ras)) {
        return err_set(e, ERR_RANGE, "volume: the voxel-to-patient matrix is singular");
    }
    double hmin = vren_min_spacing(v);
    c.step = o->step > 0 ? o->step : hmin;
    double step0 = o->step0 > 0 ? o->step0 : hmin;
    if (!isfinite(c.step) || !(o->step >= 0) || !isfinite(step0)) {
        return err_set(e, ERR_RANGE, "step %g mm: want a finite step > 0", o->step);
    }
    if ((rc = vren_geometry_check(&c, v, e))) {
        return rc;
    }
    double diag = 2.0 * c.cam.radius;
    if (!(diag / c.step <= VREN_SAMPLES_MAX)) {
        return err_set(e, ERR_RANGE, "step %g mm: more than %d samples across the volume",
                       c.step, VREN_SAMPLES_MAX);
    }
    c.nmax = floor(diag / c.step) + 4;
    c.tspan = c.nmax * c.step;
    c.ratio = c.step / step0;
    for (int a = 0; a < 3; a++) {
        c.n[a] = (int)v->dim[a];
        for (int j = 0; j < 3; j++) {
            c.gm[a][j] = c.to_ijk.m[j][a];   /* M^-T */
        }
    }
    c.sy = v->dim[0];
    c.sz = v->dim[0] * v->dim[1];
    c.vals = vol_values(v, e);
    if (!c.vals) {
        return e->code ? e->code : ERR_NOMEM;
    }
    camera_dir_to_world(&c.cam, o->shade.light_dir, c.light);
    double ll = sqrt(c.light[0] * c.light[0] + c.light[1] * c.light[1] +
                     c.light[2] * c.light[2]);
    for (int j = 0; j < 3; j++) {
        c.light[j] = ll > 0 ? c.light[j] / ll : 0;
    }
    c.wall_min = INFINITY;
    for (int i = 0; i < o->tf.n; i++) {
        if (o->tf.t[i].opacity > 0 && o->tf.t[i].value < c.wall_min) {
            c.wall_min = o->tf.t[i].value;
        }
    }
    if (o->tf.mode == TF_TRANSPARENT) {
        /* the opacity rises from the tissue below the first opaque one */
        for (int i = 1; i < o->tf.n; i++) {
            if (o->tf.t[i].opacity > 0) {
                c.wall_min = o->tf.t[i - 1].value;
                break;
            }
        }
    }
    VrenBricks *own = NULL;
    c.br = o->bricks;
    if (!c.br) {
        /* for one frame: no gradient cache (its pass costs more than it saves) */
        if ((rc = vren_bricks_make(&own, v, false, e))) {
            return rc;
        }
        c.br = own;
    }
    c.lv = &c.br->lv[o->tf.mode == TF_MIP ? 1 : 0];
    c.walk_max = c.lv->nb[0] + c.lv->nb[1] + c.lv->nb[2] + 3;
    size_t nbt = (size_t)c.lv->nb[0] * (size_t)c.lv->nb[1] * (size_t)c.lv->nb[2];
    c.active = alloc_array(nbt, 1, "volume bricks", e);
    c.bgmax = alloc_array(nbt, sizeof *c.bgmax, "volume bricks", e);
    int nc = o->tf.mode == TF_MIP ? 1 : 3;
    Img *im = NULL, *dp = NULL;
    if (c.active && c.bgmax) {
        im = img_new(o->view.w, o->view.h, nc, e);
        if (im && depth) {
            dp = img_new(o->view.w, o->view.h, 1, e);
        }
    }
    if (!im || (depth && !dp)) {
        rc = e->code ? e->code : ERR_NOMEM;
        goto fail;
    }
    for (int i = 0; i < o->tf.n && o->tf.mode != TF_MIP; i++) {
        const TfTissue *t = &o->tf.t[i];
        if (t->opacity <= 0) {
            continue;
        }
        if (o->tf.mode == TF_SURFACE) {
            c.qa[c.nq] = t->value;
            c.qb[c.nq++] = t->width;
        } else {
            c.qa[c.nq] = i > 0 ? o->tf.t[i - 1].value : t->value;
            c.qb[c.nq++] = i + 1 < o->tf.n ? o->tf.t[i + 1].value : t->value;
        }
    }
    int blo[3] = { INT32_MAX, INT32_MAX, INT32_MAX }, bhi[3] = { -1, -1, -1 };
    for (size_t i = 0; i < nbt; i++) {
        c.bgmax[i] = c.lv->gx[i];
        c.active[i] = tf_may_show(&o->tf, c.lv->mn[i], c.lv->mx[i], c.bgmax[i]);
        if (c.active[i]) {
            int bb[3] = { (int)(i % (size_t)c.lv->nb[0]),
                          (int)(i / (size_t)c.lv->nb[0] % (size_t)c.lv->nb[1]),
                          (int)(i / ((size_t)c.lv->nb[0] * (size_t)c.lv->nb[1])) };
            for (int a = 0; a < 3; a++) {
                blo[a] = bb[a] < blo[a] ? bb[a] : blo[a];
                bhi[a] = bb[a] > bhi[a] ? bb[a] : bhi[a];
            }
        }
    }
    /* samples outside the hull fall in inactive bricks (opacity 0), so the
     * hull may be a little larger than the active cells, never smaller */
    c.none = o->tf.mode != TF_MIP && bhi[0] < 0;
    for (int a = 0; a < 3; a++) {
        c.hull[0][a] = blo[a] <= 0 ? -0.5 : blo[a] * (double)c.lv->bs - 0.5;
        c.hull[1][a] = bhi[a] >= c.lv->nb[a] - 1 ? c.n[a] - 0.5 :
                       (bhi[a] + 1) * (double)c.lv->bs + 0.5;
        if (o->tf.mode == TF_MIP || o->no_skip || o->n_cuts > 0 || bhi[0] < 0) {
            c.hull[0][a] = -0.5;
            c.hull[1][a] = c.n[a] - 0.5;
        }
    }
    c.none = c.none && !o->no_skip && o->n_cuts == 0;
    if ((rc = vren_fast_setup(&c, e))) {
        goto fail;
    }
    c.img = im;
    c.depth = dp;
    c.band_rows = o->preview * ((16 + o->preview - 1) / o->preview);
    c.ntx = (o->view.w + c.band_rows - 1) / c.band_rows;
    c.nbands = c.ntx * ((o->view.h + c.band_rows - 1) / c.band_rows);
    if (pg) {
        /* not progress_init: that would clear a cancel already asked for */
        atomic_store(&pg->done, 0);
        atomic_store(&pg->total, (unsigned long)c.nbands);
    }
    if (progress_cancelled(pg)) {
        atomic_store(&c.stop, true);
    }
    int nt = par_threads(o->threads, VREN_THREADS_MAX);
    nt = nt > c.nbands ? c.nbands : nt;
    par_run(nt, vren_worker, &c);   /* the workers share the tiles */
    if (atomic_load(&c.stop) || progress_cancelled(pg)) {
        rc = err_set(e, ERR_CANCELLED, "volume rendering cancelled");
        goto fail;
    }
    vren_img_meta(im, &c.cam);
    if (dp) {
        vren_img_meta(dp, &c.cam);
    }
    alloc_free(c.active);
    alloc_free(c.bgmax);
    vren_fast_free(&c);
    vren_bricks_free(own);
    if (img) {
        *img = im;
    } else {
        img_free(im);
    }
    if (depth) {
        *depth = dp;
    } else {
        img_free(dp);
    }
    return ERR_OK;
fail:
    img_free(im);
    img_free(dp);
    alloc_free(c.active);
    alloc_free(c.bgmax);
    vren_fast_free(&c);
    vren_bricks_free(own);
    return rc;
}
