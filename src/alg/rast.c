#include "rast.h"

#include <math.h>
#include <stdatomic.h>
#include <string.h>
#include <unistd.h>

#include "../core/alloc.h"
#include "../core/orient.h"
#include "../core/par.h"

/* Sub-pixel precision of the edge functions: 8 bits (1/256 pixel). */
#define RAST_SUB 8
#define RAST_ONE (1 << RAST_SUB)
/* Vertices beyond this many pixels from the origin are clipped first, so
 * that the 64-bit edge products never overflow (2^27 * 2^28 < 2^63). */
#define RAST_GUARD 524288.0
#define RAST_THREADS_MAX 64
#define RAST_NO_ID UINT32_MAX
#define RAST_SPEC_N 2048

enum { RV_OK = 0, RV_CLIP = 1, RV_BAD = 2 };

/* A vertex in screen space: fixed-point x, y, the z-buffer value, a flag. */
typedef struct RVert {
    int32_t x, y;
    float z;
    uint32_t flag;
} RVert;

/* A bin entry: a triangle to rasterise (px = RAST_NO_PX), or a fragment
 * already found by the binning pass (a triangle that can cover only one
 * pixel centre, as most of a finely tessellated surface: px, z). */
#define RAST_NO_PX UINT32_MAX
typedef struct REntry {
    uint32_t id, px;
    float z;
} REntry;

/* A growable list of entries (one band of one binning thread), in triangle order. */
typedef struct RBin {
    REntry *ent;
    size_t n, cap;
} RBin;

typedef struct RMeshInfo {
    const Mesh *mesh;
    size_t voff;          /* first RVert of this mesh */
    uint32_t toff;        /* first global triangle id */
    uint32_t ntri;
    float rgb[3];
    const float *vert_rgb; /* NULL: rgb for the whole mesh */
    bool has_nrm;
} RMeshInfo;

typedef struct RCtx {
    const RastScene *sc;
    Camera cam;
    int w, h, nthreads;
    int nmesh;
    RMeshInfo *mi;
    size_t nvert_all;
    uint32_t ntri_all;
    RVert *rv;
    float *vlight;        /* Gouraud: 2 floats a vertex (n.l, specular), or NULL */
    float *zb;
    uint32_t *ids;
    int band_h, nbands;
    RBin *bins;           /* nthreads * nbands, or NULL (one band, no binning) */
    atomic_int next_band;
    atomic_int failed;    /* an allocation failed in a worker */
    Progress *pg;
    /* shading, in world space */
    double lw[3];         /* unit, toward the light */
    double vw[3];         /* ortho: unit toward the viewer */
    float spec_tab[RAST_SPEC_N + 2];
    Img *rgb, *depth;
} RCtx;

/* --- threads ------------------------------------------------------------ */

typedef void (*RJob)(RCtx *c, int k);

typedef struct RTask {
    RCtx *c;
    RJob fn;
} RTask;

static void
rast_task(void *p, int k)
{
    RTask *t = p;
    t->fn(t->c, k);
}

/* Runs fn(c, 0 .. n-1) at once, each on its own thread (par_run). */
static void
rast_parallel(RCtx *c, int n, RJob fn)
{
    RTask t = { c, fn };
    par_run(n, rast_task, &t);
}

/* --- the fill rule ---------------------------------------------------------- */

static inline int64_t
rast_floor_div(int64_t a, int64_t b)
{
    int64_t q = a / b;
    return (a % b != 0 && (a < 0) != (b < 0)) ? q - 1 : q;
}

static inline bool
rast_top_left(int32_t dx, int32_t dy)
{
    /* screen y grows downward; with the positive orientation used here the
     * interior of an edge running +x lies below it (a top edge), and edges
     * running -y (up the screen) have the interior on their right (left edges) */
    return dy < 0 || (dy == 0 && dx > 0);
}

typedef struct RTri {
    int32_t x[3], y[3];
    float z[3];
} RTri;

/* Rasterises one screen triangle into rows [y_lo, y_hi) of the buffers.
 * mode 0: depth test and write id; mode 1: count coverage (tests);
 * mode 2: store the covered pixel and its z in *frag (for a triangle whose
 * box holds one pixel centre). */
static inline __attribute__((always_inline)) void
rast_tri(const RTri *t, int w, int y_lo, int y_hi, bool cull_back, uint32_t id, float *zb,
         uint32_t *ids, uint32_t *count, REntry *frag, int mode)
{
    int32_t x0 = t->x[0], y0 = t->y[0], x1 = t->x[1], y1 = t->y[1], x2 = t->x[2], y2 = t->y[2];
    float z0 = t->z[0], z1 = t->z[1], z2 = t->z[2];
    int32_t minx = x0 < x1 ? x0 : x1, maxx = x0 < x1 ? x1 : x0;
    int32_t miny = y0 < y1 ? y0 : y1, maxy = y0 < y1 ? y1 : y0;
    minx = x2 < minx ? x2 : minx;
    maxx = x2 > maxx ? x2 : maxx;
    miny = y2 < miny ? y2 : miny;
    maxy = y2 > maxy ? y2 : maxy;
    /* pixel centres (i + 0.5) inside the box */
    int64_t px0 = rast_floor_div((int64_t)minx - RAST_ONE / 2 + RAST_ONE - 1, RAST_ONE);
    int64_t px1 = rast_floor_div((int64_t)maxx - RAST_ONE / 2, RAST_ONE);
    int64_t py0 = rast_floor_div((int64_t)miny - RAST_ONE / 2 + RAST_ONE - 1, RAST_ONE);
    int64_t py1 = rast_floor_div((int64_t)maxy - RAST_ONE / 2, RAST_ONE);
    if (px0 < 0) {
        px0 = 0;
    }
    if (px1 > w - 1) {
        px1 = w - 1;
    }
    if (py0 < y_lo) {
        py0 = y_lo;
    }
    if (py1 > y_hi - 1) {
        py1 = y_hi - 1;
    }
    if (px0 > px1 || py0 > py1) {
        return;
    }
    int64_t area = (int64_t)(x1 - x0) * (y2 - y0) - (int64_t)(y1 - y0) * (x2 - x0);
    if (area == 0) {
        return;
    }
    /* front faces (counter-clockwise seen by the viewer) have area < 0 with y down */
    if (area > 0) {
        if (cull_back) {
            return;
        }
        int32_t tx = x1, ty = y1;
        float tz = z1;
        x1 = x2;
        y1 = y2;
        z1 = z2;
        x2 = tx;
        y2 = ty;
        z2 = tz;
        area = -area;
    }
    /* now area < 0: make the edge functions positive inside by using
     * E_ab(p) = (p - a) x (b - a) */
    int32_t ax[3] = { x0, x1, x2 }, ay[3] = { y0, y1, y2 };
    int64_t e_row[3], e_dx[3], e_dy[3];
    int64_t cxp = px0 * RAST_ONE + RAST_ONE / 2, cyp = py0 * RAST_ONE + RAST_ONE / 2;
    for (int k = 0; k < 3; k++) {
        int a = k, b = k == 2 ? 0 : k + 1;
        int32_t dx = ax[b] - ax[a], dy = ay[b] - ay[a];
        /* E(p) = (px - ax) dy - (py - ay) dx */
        int64_t ev = (cxp - ax[a]) * dy - (cyp - ay[a]) * dx;
        /* positive inside; an edge that is not top-left excludes its points */
        bool tl = rast_top_left(-dx, -dy);
        e_row[k] = ev - (tl ? 0 : 1);
        e_dx[k] = (int64_t)dy * RAST_ONE;
        e_dy[k] = -(int64_t)dx * RAST_ONE;
    }
    float dzdx = 0, dzdy = 0, zrow = 0;
    if (mode != 1) {
        /* the z plane from the fixed-point vertices */
        float fa = (float)area;
        float ex1 = (float)(x1 - x0), ey1 = (float)(y1 - y0);
        float ex2 = (float)(x2 - x0), ey2 = (float)(y2 - y0);
        float dz1 = z1 - z0, dz2 = z2 - z0;
        dzdx = (dz1 * ey2 - dz2 * ey1) / fa;
        dzdy = (dz2 * ex1 - dz1 * ex2) / fa;
        zrow = z0 + dzdx * (float)(cxp - x0) + dzdy * (float)(cyp - y0);
        dzdx *= RAST_ONE;
        dzdy *= RAST_ONE;
    }
    for (int64_t py = py0; py <= py1; py++) {
        int64_t e0 = e_row[0], e1 = e_row[1], e2 = e_row[2];
        float z = zrow;
        size_t row = (size_t)py * (size_t)w;
        for (int64_t px = px0; px <= px1; px++) {
            if ((e0 | e1 | e2) >= 0) {
                size_t i = row + (size_t)px;
                if (mode == 0) {
                    if (z < zb[i]) {
                        zb[i] = z;
                        ids[i] = id;
                    }
                } else if (mode == 2) {
                    frag->id = id;
                    frag->px = (uint32_t)i;
                    frag->z = z;
                } else {
                    count[i]++;
                }
            }
            e0 += e_dx[0];
            e1 += e_dx[1];
            e2 += e_dx[2];
            z += dzdx;
        }
        e_row[0] += e_dy[0];
        e_row[1] += e_dy[1];
        e_row[2] += e_dy[2];
        zrow += dzdy;
    }
}

void
rast_cover_count(uint32_t *count, int w, int h, const float *xy, const uint32_t *tri,
                 size_t n_tri)
{
    for (size_t t = 0; t < n_tri; t++) {
        RTri rt;
        for (int k = 0; k < 3; k++) {
            const float *p = xy + 2 * (size_t)tri[3 * t + k];
            rt.x[k] = (int32_t)lrintf(p[0] * RAST_ONE);
            rt.y[k] = (int32_t)lrintf(p[1] * RAST_ONE);
            rt.z[k] = 0;
        }
        rast_tri(&rt, w, 0, h, false, 0, NULL, NULL, count, NULL, 1);
    }
}

/* --- vertices ------------------------------------------------------------- */

static void
rast_job_vertices(RCtx *c, int k)
{
    const Camera *cam = &c->cam;
    bool persp = cam->perspective;
    const Shade *sh = &c->sc->shade;
    for (int m = 0; m < c->nmesh; m++) {
        const Mesh *me = c->mi[m].mesh;
        size_t n = me->n_vert;
        size_t i0 = n * (size_t)k / (size_t)c->nthreads;
        size_t i1 = n * (size_t)(k + 1) / (size_t)c->nthreads;
        RVert *out = c->rv + c->mi[m].voff;
        float *vl = c->vlight ? c->vlight + 2 * c->mi[m].voff : NULL;
        for (size_t i = i0; i < i1; i++) {
            const float *p = me->pos + 3 * i;
            double q[3] = { p[0] - cam->eye[0], p[1] - cam->eye[1], p[2] - cam->eye[2] };
            double x = q[0] * cam->right[0] + q[1] * cam->right[1] + q[2] * cam->right[2];
            double y = q[0] * cam->up[0] + q[1] * cam->up[1] + q[2] * cam->up[2];
            double z = q[0] * cam->fwd[0] + q[1] * cam->fwd[1] + q[2] * cam->fwd[2];
            RVert *o = out + i;
            if (!isfinite(x) || !isfinite(y) || !isfinite(z)) {
                o->flag = RV_BAD;
                o->x = o->y = 0;
                o->z = 0;
                continue;
            }
            double s = cam->scale, zv = z;
            if (persp) {
                if (z < cam->znear) {
                    o->flag = RV_CLIP;
                    o->x = o->y = 0;
                    o->z = 0;
                    goto light;
                }
                s /= z;
                zv = -1.0 / z;
            }
            double sx = cam->cx + s * x, sy = cam->cy - s * y;
            if (fabs(sx) >= RAST_GUARD || fabs(sy) >= RAST_GUARD) {
                o->flag = RV_CLIP;
                o->x = o->y = 0;
            } else {
                o->flag = RV_OK;
                o->x = (int32_t)lrint(sx * RAST_ONE);
                o->y = (int32_t)lrint(sy * RAST_ONE);
            }
            o->z = (float)zv;
        light:
            if (vl) {
                /* Gouraud: n.l and the specular term for the normal as stored;
                 * the resolve flips per triangle (two-sided) */
                const float *nn = me->nrm ? me->nrm + 3 * i : NULL;
                double nv[3] = { nn ? nn[0] : 0, nn ? nn[1] : 0, nn ? nn[2] : 0 };
                double len = sqrt(nv[0] * nv[0] + nv[1] * nv[1] + nv[2] * nv[2]);
                if (!(len > 0) || !isfinite(len)) {
                    vl[2 * i] = NAN;
                    vl[2 * i + 1] = 0;
                    continue;
                }
                double v[3];
                if (persp) {
                    double dl = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
                    dl = dl > 0 ? dl : 1;
                    v[0] = -q[0] / dl;
                    v[1] = -q[1] / dl;
                    v[2] = -q[2] / dl;
                } else {
                    memcpy(v, c->vw, sizeof v);
                }
                double ndl = 0, ndv = 0, ldv = 0;
                for (int j = 0; j < 3; j++) {
                    nv[j] /= len;
                    ndl += nv[j] * c->lw[j];
                    ndv += nv[j] * v[j];
                    ldv += c->lw[j] * v[j];
                }
                double rv = 2 * ndl * ndv - ldv;   /* the same for n and -n */
                vl[2 * i] = (float)ndl;
                vl[2 * i + 1] = rv > 0 ? (float)(sh->specular * pow(rv, sh->shininess)) : 0.0f;
            }
        }
    }
}

/* --- triangles: clipping, binning, rasterising ------------------------------ */

typedef struct RPoly {
    int n;
    double p[12][3];   /* camera space (x, y, z) or screen (x, y, zbuf) */
} RPoly;

/* Keeps the part of the polygon where a * p[axis] >= b (linear interpolation). */
static void
rast_clip_plane(RPoly *pl, int axis, double a, double b)
{
    RPoly o;
    o.n = 0;
    for (int i = 0; i < pl->n; i++) {
        const double *p = pl->p[i], *q = pl->p[(i + 1) % pl->n];
        double dp = a * p[axis] - b, dq = a * q[axis] - b;
        if (dp >= 0) {
            memcpy(o.p[o.n++], p, sizeof o.p[0]);
        }
        if ((dp >= 0) != (dq >= 0)) {
            double t = dp / (dp - dq);
            for (int j = 0; j < 3; j++) {
                o.p[o.n][j] = p[j] + t * (q[j] - p[j]);
            }
            o.n++;
        }
    }
    *pl = o;
}

/* The screen polygon of a triangle that needs clipping (near plane, guard
 * band); n = 0 when nothing remains. */
static void
rast_clip_tri(const RCtx *c, const Mesh *me, const uint32_t *vi, RPoly *pl)
{
    const Camera *cam = &c->cam;
    pl->n = 3;
    for (int k = 0; k < 3; k++) {
        const float *p = me->pos + 3 * (size_t)vi[k];
        double q[3] = { p[0] - cam->eye[0], p[1] - cam->eye[1], p[2] - cam->eye[2] };
        pl->p[k][0] = q[0] * cam->right[0] + q[1] * cam->right[1] + q[2] * cam->right[2];
        pl->p[k][1] = q[0] * cam->up[0] + q[1] * cam->up[1] + q[2] * cam->up[2];
        pl->p[k][2] = q[0] * cam->fwd[0] + q[1] * cam->fwd[1] + q[2] * cam->fwd[2];
    }
    if (cam->perspective) {
        rast_clip_plane(pl, 2, 1, cam->znear);
    }
    for (int k = 0; k < pl->n; k++) {
        double *p = pl->p[k];
        double s = cam->perspective ? cam->scale / p[2] : cam->scale;
        double z = cam->perspective ? -1.0 / p[2] : p[2];
        double sx = cam->cx + s * p[0], sy = cam->cy - s * p[1];
        p[0] = sx;
        p[1] = sy;
        p[2] = z;
    }
    double g = RAST_GUARD - 2;
    rast_clip_plane(pl, 0, 1, -g);
    rast_clip_plane(pl, 0, -1, -g);
    rast_clip_plane(pl, 1, 1, -g);
    rast_clip_plane(pl, 1, -1, -g);
}

/* Fetches triangle t of mesh m; returns RV_OK (rt filled), RV_CLIP or RV_BAD. */
static inline int
rast_fetch(const RCtx *c, const RMeshInfo *mi, size_t t, uint32_t vi[3], RTri *rt)
{
    const uint32_t *tr = mi->mesh->tri + 3 * t;
    size_t nv = mi->mesh->n_vert;
    vi[0] = tr[0];
    vi[1] = tr[1];
    vi[2] = tr[2];
    if (vi[0] >= nv || vi[1] >= nv || vi[2] >= nv) {
        return RV_BAD;
    }
    const RVert *v = c->rv + mi->voff;
    const RVert *a = v + vi[0], *b = v + vi[1], *d = v + vi[2];
    uint32_t f = a->flag | b->flag | d->flag;
    if (f) {
        return f & RV_BAD ? RV_BAD : RV_CLIP;
    }
    rt->x[0] = a->x;
    rt->y[0] = a->y;
    rt->z[0] = a->z;
    rt->x[1] = b->x;
    rt->y[1] = b->y;
    rt->z[1] = b->z;
    rt->x[2] = d->x;
    rt->y[2] = d->y;
    rt->z[2] = d->z;
    return RV_OK;
}

/* Rasterises triangle t (mesh-local index) of mesh m into rows [y_lo, y_hi). */
static void
rast_one(RCtx *c, const RMeshInfo *mi, size_t t, int y_lo, int y_hi)
{
    uint32_t vi[3];
    RTri rt;
    uint32_t id = mi->toff + (uint32_t)t;
    bool cull = c->sc->cull_back;
    int r = rast_fetch(c, mi, t, vi, &rt);
    if (r == RV_OK) {
        rast_tri(&rt, c->w, y_lo, y_hi, cull, id, c->zb, c->ids, NULL, NULL, 0);
        return;
    }
    if (r == RV_BAD) {
        return;
    }
    RPoly pl;
    rast_clip_tri(c, mi->mesh, vi, &pl);
    for (int k = 1; k + 1 < pl.n; k++) {
        const int idx[3] = { 0, k, k + 1 };
        for (int j = 0; j < 3; j++) {
            rt.x[j] = (int32_t)lrint(pl.p[idx[j]][0] * RAST_ONE);
            rt.y[j] = (int32_t)lrint(pl.p[idx[j]][1] * RAST_ONE);
            rt.z[j] = (float)pl.p[idx[j]][2];
        }
        rast_tri(&rt, c->w, y_lo, y_hi, cull, id, c->zb, c->ids, NULL, NULL, 0);
    }
}

static bool
rast_bin_push(RBin *b, uint32_t id, uint32_t px, float z)
{
    if (b->n == b->cap) {
        size_t ncap = b->cap ? 2 * b->cap : 256;
        REntry *n = alloc_array(ncap, sizeof *n, "triangle bins", NULL);
        if (!n) {
            return false;
        }
        if (b->n) {
            memcpy(n, b->ent, b->n * sizeof *n);
        }
        alloc_free(b->ent);
        b->ent = n;
        b->cap = ncap;
    }
    b->ent[b->n++] = (REntry){ id, px, z };
    return true;
}

/* Thread k bins its share of the triangles (in order) by band. */
static void
rast_job_bin(RCtx *c, int k)
{
    uint64_t n = c->ntri_all;
    uint32_t t0 = (uint32_t)(n * (uint64_t)k / (uint64_t)c->nthreads);
    uint32_t t1 = (uint32_t)(n * (uint64_t)(k + 1) / (uint64_t)c->nthreads);
    RBin *bins = c->bins + (size_t)k * (size_t)c->nbands;
    int m = 0;
    int64_t hmax = (int64_t)c->h * RAST_ONE, wmax = (int64_t)c->w * RAST_ONE;
    bool cull = c->sc->cull_back;
    for (uint32_t g = t0; g < t1; g++) {
        while (g >= c->mi[m].toff + c->mi[m].ntri) {
            m++;
        }
        const RMeshInfo *mi = &c->mi[m];
        size_t t = g - mi->toff;
        uint32_t vi[3];
        RTri rt;
        int r = rast_fetch(c, mi, t, vi, &rt);
        int b0 = 0, b1 = c->nbands - 1;
        if (r == RV_BAD) {
            continue;
        }
        if (r == RV_OK) {
            int32_t miny = rt.y[0], maxy = rt.y[0], minx = rt.x[0], maxx = rt.x[0];
            for (int j = 1; j < 3; j++) {
                miny = rt.y[j] < miny ? rt.y[j] : miny;
                maxy = rt.y[j] > maxy ? rt.y[j] : maxy;
                minx = rt.x[j] < minx ? rt.x[j] : minx;
                maxx = rt.x[j] > maxx ? rt.x[j] : maxx;
            }
            int64_t py0 = rast_floor_div((int64_t)miny - RAST_ONE / 2 + RAST_ONE - 1, RAST_ONE);
            int64_t py1 = rast_floor_div((int64_t)maxy - RAST_ONE / 2, RAST_ONE);
            int64_t px0 = rast_floor_div((int64_t)minx - RAST_ONE / 2 + RAST_ONE - 1, RAST_ONE);
            int64_t px1 = rast_floor_div((int64_t)maxx - RAST_ONE / 2, RAST_ONE);
            /* no pixel centre inside the box, or fully off the screen */
            if (py0 > py1 || px0 > px1 || maxy < 0 || maxx < 0 || miny >= hmax ||
                minx >= wmax || py1 < 0 || px1 < 0 || py0 >= c->h || px0 >= c->w) {
                continue;
            }
            int64_t area = (int64_t)(rt.x[1] - rt.x[0]) * (rt.y[2] - rt.y[0]) -
                           (int64_t)(rt.y[1] - rt.y[0]) * (rt.x[2] - rt.x[0]);
            if (area == 0 || (cull && area > 0)) {
                continue;
            }
            if (px0 == px1 && py0 == py1) {
                /* one candidate pixel: rasterise it here, keep a fragment */
                REntry f = { 0, RAST_NO_PX, 0 };
                rast_tri(&rt, c->w, 0, c->h, cull, g, NULL, NULL, NULL, &f, 2);
                if (f.px != RAST_NO_PX &&
                    !rast_bin_push(&bins[py0 / c->band_h], g, f.px, f.z)) {
                    atomic_store(&c->failed, 1);
                    return;
                }
                continue;
            }
            b0 = py0 < 0 ? 0 : (int)(py0 / c->band_h);
            b1 = py1 >= c->h ? c->nbands - 1 : (int)(py1 / c->band_h);
        }
        for (int b = b0; b <= b1; b++) {
            if (!rast_bin_push(&bins[b], g, RAST_NO_PX, 0)) {
                atomic_store(&c->failed, 1);
                return;
            }
        }
    }
}

static void
rast_band_clear(RCtx *c, int y0, int y1)
{
    size_t i0 = (size_t)y0 * (size_t)c->w, i1 = (size_t)y1 * (size_t)c->w;
    for (size_t i = i0; i < i1; i++) {
        c->zb[i] = INFINITY;
        c->ids[i] = RAST_NO_ID;
    }
}

static void
rast_job_raster(RCtx *c, int k)
{
    for (;;) {
        int b = atomic_fetch_add(&c->next_band, 1);
        if (b >= c->nbands || atomic_load(&c->failed) || progress_cancelled(c->pg)) {
            return;
        }
        int y0 = b * c->band_h, y1 = y0 + c->band_h > c->h ? c->h : y0 + c->band_h;
        rast_band_clear(c, y0, y1);
        if (!c->bins) {
            for (int m = 0; m < c->nmesh; m++) {
                for (size_t t = 0; t < c->mi[m].ntri; t++) {
                    rast_one(c, &c->mi[m], t, y0, y1);
                }
            }
        } else {
            for (int j = 0; j < c->nthreads; j++) {
                const RBin *bn = &c->bins[(size_t)j * (size_t)c->nbands + (size_t)b];
                int m = 0;
                for (size_t i = 0; i < bn->n; i++) {
                    const REntry *en = &bn->ent[i];
                    uint32_t g = en->id;
                    if (en->px != RAST_NO_PX) {
                        if (en->z < c->zb[en->px]) {
                            c->zb[en->px] = en->z;
                            c->ids[en->px] = g;
                        }
                        continue;
                    }
                    while (g >= c->mi[m].toff + c->mi[m].ntri) {
                        m++;
                    }
                    rast_one(c, &c->mi[m], g - c->mi[m].toff, y0, y1);
                }
            }
        }
        progress_step(c->pg, 1);
    }
}

/* --- shading ---------------------------------------------------------------- */

static inline float
rast_spec(const RCtx *c, double rv)
{
    if (!(rv > 0)) {
        return 0;
    }
    double f = (rv > 1 ? 1 : rv) * RAST_SPEC_N;
    int i = (int)f;
    double t = f - i;
    return (float)(c->spec_tab[i] + t * (c->spec_tab[i + 1] - c->spec_tab[i]));
}

static inline double
rast_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Colour and depth of one covered pixel. */
static void
rast_shade_px(const RCtx *c, const RMeshInfo *mi, uint32_t t, double px, double py,
              float out[3])
{
    const Mesh *me = mi->mesh;
    const uint32_t *tr = me->tri + 3 * (size_t)t;
    double p[3][3];
    for (int k = 0; k < 3; k++) {
        const float *q = me->pos + 3 * (size_t)tr[k];
        p[k][0] = q[0];
        p[k][1] = q[1];
        p[k][2] = q[2];
    }
    double org[3], dir[3];
    camera_ray(&c->cam, px, py, org, dir);
    double e1[3], e2[3], tv[3];
    for (int j = 0; j < 3; j++) {
        e1[j] = p[1][j] - p[0][j];
        e2[j] = p[2][j] - p[0][j];
        tv[j] = org[j] - p[0][j];
    }
    double pv[3] = { dir[1] * e2[2] - dir[2] * e2[1], dir[2] * e2[0] - dir[0] * e2[2],
                     dir[0] * e2[1] - dir[1] * e2[0] };
    double det = rast_dot(e1, pv);
    double bu = 1.0 / 3, bv = 1.0 / 3;
    if (fabs(det) > 1e-300) {
        double qv[3] = { tv[1] * e1[2] - tv[2] * e1[1], tv[2] * e1[0] - tv[0] * e1[2],
                         tv[0] * e1[1] - tv[1] * e1[0] };
        bu = rast_dot(tv, pv) / det;
        bv = rast_dot(dir, qv) / det;
        /* the pixel centre is inside by the fill rule; rounding may put it a
         * hair outside: clamp onto the triangle */
        bu = bu < 0 ? 0 : (bu > 1 ? 1 : bu);
        bv = bv < 0 ? 0 : (bv > 1 ? 1 : bv);
        if (bu + bv > 1) {
            double s = bu + bv;
            bu /= s;
            bv /= s;
        }
    }
    double b[3] = { 1 - bu - bv, bu, bv };
    double nf[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                     e1[0] * e2[1] - e1[1] * e2[0] };
    double sgn = rast_dot(nf, dir) < 0 ? 1 : -1;   /* +1: the front faces the viewer */
    double v[3];
    if (c->cam.perspective) {
        double dl = sqrt(rast_dot(dir, dir));
        v[0] = -dir[0] / dl;
        v[1] = -dir[1] / dl;
        v[2] = -dir[2] / dl;
    } else {
        memcpy(v, c->vw, sizeof v);
    }
    const Shade *sh = &c->sc->shade;
    double diff = 0, spec = 0;
    bool done = false;
    if (mi->has_nrm && c->vlight) {
        const float *vl = c->vlight + 2 * mi->voff;
        double dsum = 0, ssum = 0;
        bool ok = true;
        for (int k = 0; k < 3 && ok; k++) {
            const float *n = me->nrm + 3 * (size_t)tr[k];
            float ndl = vl[2 * tr[k]];
            if (isnan(ndl)) {
                ok = false;
                break;
            }
            double agree = n[0] * nf[0] + n[1] * nf[1] + n[2] * nf[2];
            double s = (agree < 0 ? -1 : 1) * sgn;
            double nl = s * ndl;
            dsum += b[k] * (nl > 0 ? nl : 0);
            ssum += b[k] * (nl > 0 ? vl[2 * tr[k] + 1] : 0);
        }
        if (ok) {
            diff = sh->ambient + sh->diffuse * dsum;
            spec = ssum;
            done = true;
        }
    } else if (mi->has_nrm) {
        double n[3] = { 0, 0, 0 };
        bool ok = true;
        for (int k = 0; k < 3; k++) {
            const float *nk = me->nrm + 3 * (size_t)tr[k];
            double agree = nk[0] * nf[0] + nk[1] * nf[1] + nk[2] * nf[2];
            if (!(nk[0] != 0 || nk[1] != 0 || nk[2] != 0) || !isfinite(agree)) {
                ok = false;
                break;
            }
            double s = (agree < 0 ? -b[k] : b[k]) * sgn;
            double inv = 1.0 / sqrt((double)nk[0] * nk[0] + (double)nk[1] * nk[1] +
                                    (double)nk[2] * nk[2]);
            n[0] += s * nk[0] * inv;
            n[1] += s * nk[1] * inv;
            n[2] += s * nk[2] * inv;
        }
        double len = sqrt(rast_dot(n, n));
        if (ok && len > 1e-12) {
            n[0] /= len;
            n[1] /= len;
            n[2] /= len;
            double ndl = rast_dot(n, c->lw);
            diff = sh->ambient + sh->diffuse * (ndl > 0 ? ndl : 0);
            if (ndl > 0) {
                double rv = 2 * ndl * rast_dot(n, v) - rast_dot(c->lw, v);
                spec = rast_spec(c, rv);
            }
            done = true;
        }
    }
    if (!done) {
        double len = sqrt(rast_dot(nf, nf));
        double n[3] = { sgn * nf[0] / len, sgn * nf[1] / len, sgn * nf[2] / len };
        if (!(len > 0) || !isfinite(len)) {
            n[0] = -c->cam.fwd[0];
            n[1] = -c->cam.fwd[1];
            n[2] = -c->cam.fwd[2];
        }
        double ndl = rast_dot(n, c->lw);
        diff = sh->ambient + sh->diffuse * (ndl > 0 ? ndl : 0);
        if (ndl > 0) {
            spec = rast_spec(c, 2 * ndl * rast_dot(n, v) - rast_dot(c->lw, v));
        }
    }
    double base[3] = { mi->rgb[0], mi->rgb[1], mi->rgb[2] };
    if (mi->vert_rgb) {
        for (int j = 0; j < 3; j++) {
            base[j] = 0;
            for (int k = 0; k < 3; k++) {
                base[j] += b[k] * mi->vert_rgb[3 * (size_t)tr[k] + (size_t)j];
            }
        }
    }
    for (int j = 0; j < 3; j++) {
        double val = base[j] * diff + 255.0 * spec;
        out[j] = (float)(val > 255 ? 255 : (val < 0 ? 0 : val));
    }
}

/* Pixels are shaded in small groups so that the (random) triangle and
 * vertex reads of the whole group are prefetched before any is used: the
 * resolve is bound by memory latency, not arithmetic. */
#define RAST_GROUP 32

static void
rast_job_resolve(RCtx *c, int k)
{
    float bg[3] = { c->sc->bg[0], c->sc->bg[1], c->sc->bg[2] };
    for (;;) {
        int b = atomic_fetch_add(&c->next_band, 1);
        if (b >= c->nbands || progress_cancelled(c->pg)) {
            return;
        }
        int y0 = b * c->band_h, y1 = y0 + c->band_h > c->h ? c->h : y0 + c->band_h;
        int m = 0;
        for (int y = y0; y < y1; y++) {
            for (int x0 = 0; x0 < c->w; x0 += RAST_GROUP) {
                int x1 = x0 + RAST_GROUP > c->w ? c->w : x0 + RAST_GROUP;
                int gx[RAST_GROUP], gm[RAST_GROUP], ng = 0;
                for (int x = x0; x < x1; x++) {
                    size_t i = (size_t)y * (size_t)c->w + (size_t)x;
                    uint32_t id = c->ids[i];
                    if (id == RAST_NO_ID) {
                        if (c->rgb) {
                            memcpy(c->rgb->data + 3 * i, bg, sizeof bg);
                        }
                        if (c->depth) {
                            c->depth->data[i] = NAN;
                        }
                        continue;
                    }
                    if (c->depth) {
                        float z = c->zb[i];
                        c->depth->data[i] = c->cam.perspective ? -1.0f / z : z;
                    }
                    if (id < c->mi[m].toff || id >= c->mi[m].toff + c->mi[m].ntri) {
                        int lo = 0, hi = c->nmesh - 1;
                        while (lo < hi) {
                            int mid = (lo + hi + 1) / 2;
                            if (c->mi[mid].toff <= id) {
                                lo = mid;
                            } else {
                                hi = mid - 1;
                            }
                        }
                        m = lo;
                    }
                    gx[ng] = x;
                    gm[ng++] = m;
                    __builtin_prefetch(c->mi[m].mesh->tri + 3 * (size_t)(id - c->mi[m].toff));
                }
                if (!c->rgb || !ng) {
                    continue;
                }
                for (int j = 0; j < ng; j++) {
                    const RMeshInfo *mi = &c->mi[gm[j]];
                    uint32_t t = c->ids[(size_t)y * (size_t)c->w + (size_t)gx[j]] - mi->toff;
                    const uint32_t *tr = mi->mesh->tri + 3 * (size_t)t;
                    for (int v = 0; v < 3; v++) {
                        __builtin_prefetch(mi->mesh->pos + 3 * (size_t)tr[v]);
                        if (mi->has_nrm) {
                            __builtin_prefetch(mi->mesh->nrm + 3 * (size_t)tr[v]);
                        }
                    }
                }
                for (int j = 0; j < ng; j++) {
                    size_t i = (size_t)y * (size_t)c->w + (size_t)gx[j];
                    const RMeshInfo *mi = &c->mi[gm[j]];
                    rast_shade_px(c, mi, c->ids[i] - mi->toff, gx[j] + 0.5, y + 0.5,
                                  c->rgb->data + 3 * i);
                }
            }
        }
        progress_step(c->pg, 1);
    }
}

/* --- the scene --------------------------------------------------------------- */

void
rast_scene_default(RastScene *s)
{
    memset(s, 0, sizeof *s);
    view_default(&s->view);
    shade_default(&s->shade);
}

void
rast_scene_bbox(const RastScene *s, double bmin[3], double bmax[3])
{
    if (s->box_set) {
        memcpy(bmin, s->box_min, 3 * sizeof(double));
        memcpy(bmax, s->box_max, 3 * sizeof(double));
        return;
    }
    float lo[3] = { INFINITY, INFINITY, INFINITY }, hi[3] = { -INFINITY, -INFINITY, -INFINITY };
    for (int m = 0; m < s->n_meshes && s->meshes; m++) {
        const Mesh *me = s->meshes[m].mesh;
        if (!me || !me->pos || !me->tri || !me->n_tri) {
            continue;
        }
        for (size_t v = 0; v < me->n_vert; v++) {
            const float *p = me->pos + 3 * v;
            /* NaN fails both compares; infinities are dropped below */
            if (!(fabsf(p[0]) <= 3e38f && fabsf(p[1]) <= 3e38f && fabsf(p[2]) <= 3e38f)) {
                continue;
            }
            for (int j = 0; j < 3; j++) {
                lo[j] = p[j] < lo[j] ? p[j] : lo[j];
                hi[j] = p[j] > hi[j] ? p[j] : hi[j];
            }
        }
    }
    for (int j = 0; j < 3; j++) {
        bmin[j] = lo[j];
        bmax[j] = hi[j];
    }
}

int
rast_camera(Camera *c, const RastScene *s, Err *e)
{
    double bmin[3], bmax[3];
    rast_scene_bbox(s, bmin, bmax);
    return view_camera(c, &s->view, bmin, bmax, e);
}

static void
rast_ctx_free(RCtx *c)
{
    if (c->bins) {
        for (size_t i = 0; i < (size_t)c->nthreads * (size_t)c->nbands; i++) {
            alloc_free(c->bins[i].ent);
        }
        alloc_free(c->bins);
    }
    alloc_free(c->mi);
    alloc_free(c->rv);
    alloc_free(c->vlight);
    alloc_free(c->zb);
    alloc_free(c->ids);
}

static void
rast_img_meta(Img *im, const Camera *cam)
{
    double l[3] = { -cam->right[0], -cam->right[1], -cam->right[2] };
    double d[3] = { -cam->up[0], -cam->up[1], -cam->up[2] };
    im->edge[IMG_EDGE_LEFT][0] = orient_letter(l);
    im->edge[IMG_EDGE_RIGHT][0] = orient_letter(cam->right);
    im->edge[IMG_EDGE_TOP][0] = orient_letter(cam->up);
    im->edge[IMG_EDGE_BOTTOM][0] = orient_letter(d);
    for (int k = 0; k < IMG_EDGE_COUNT; k++) {
        im->edge[k][1] = 0;
    }
    if (!cam->perspective) {
        double s = 1.0 / cam->scale;
        im->spacing[0] = im->spacing[1] = s;
        im->has_pos = true;
        for (int j = 0; j < 3; j++) {
            im->ux[j] = cam->right[j] * s;
            im->uy[j] = -cam->up[j] * s;
            /* pixel (0, 0)'s centre on the plane through the look-at point */
            im->org[j] = cam->center[j] + (0.5 - cam->cx) * im->ux[j] +
                         (0.5 - cam->cy) * im->uy[j];
        }
    }
}

int
rast_render_depth(Img **rgb, Img **depth, const RastScene *sc, Progress *pg, Err *e)
{
    if (rgb) {
        *rgb = NULL;
    }
    if (depth) {
        *depth = NULL;
    }
    if (sc->n_meshes < 0 || (sc->n_meshes > 0 && !sc->meshes)) {
        return err_set(e, ERR_RANGE, "render: %d meshes given without a mesh list",
                       sc->n_meshes);
    }
    RCtx *c = alloc_zero(1, sizeof *c, "render context", e);
    if (!c) {
        return ERR_NOMEM;
    }
    int rc = ERR_OK;
    c->sc = sc;
    c->pg = pg;
    if ((rc = rast_camera(&c->cam, sc, e))) {
        goto done;
    }
    c->w = sc->view.w;
    c->h = sc->view.h;
    c->nthreads = par_threads(sc->threads, RAST_THREADS_MAX);
    /* the meshes that have triangles */
    c->mi = alloc_zero((size_t)(sc->n_meshes > 0 ? sc->n_meshes : 1), sizeof *c->mi,
                       "render mesh table", e);
    if (!c->mi) {
        rc = ERR_NOMEM;
        goto done;
    }
    uint64_t ntri = 0;
    for (int m = 0; m < sc->n_meshes; m++) {
        const Mesh *me = sc->meshes[m].mesh;
        if (!me || !me->n_tri || !me->n_vert || !me->pos || !me->tri) {
            continue;
        }
        RMeshInfo *mi = &c->mi[c->nmesh++];
        mi->mesh = me;
        mi->voff = c->nvert_all;
        mi->toff = (uint32_t)ntri;
        mi->ntri = (uint32_t)me->n_tri;
        mi->has_nrm = me->nrm != NULL;
        for (int j = 0; j < 3; j++) {
            mi->rgb[j] = sc->meshes[m].rgb[j];
        }
        mi->vert_rgb = sc->use_vert_rgb ? sc->meshes[m].vert_rgb : NULL;
        c->nvert_all += me->n_vert;
        ntri += me->n_tri;
        if (ntri >= RAST_NO_ID || me->n_tri >= RAST_NO_ID) {
            rc = err_set(e, ERR_RANGE, "render: the scene has more than %u triangles",
                         RAST_NO_ID - 1);
            goto done;
        }
    }
    c->ntri_all = (uint32_t)ntri;
    size_t npx = (size_t)c->w * (size_t)c->h;
    c->rv = alloc_array(c->nvert_all, sizeof *c->rv, "render vertices", e);
    c->zb = alloc_array(npx, sizeof *c->zb, "render depth buffer", e);
    c->ids = c->zb ? alloc_array(npx, sizeof *c->ids, "render id buffer", e) : NULL;
    if (!c->rv || !c->zb || !c->ids) {
        rc = ERR_NOMEM;
        goto done;
    }
    if (sc->shade.gouraud) {
        c->vlight = alloc_array(2 * c->nvert_all, sizeof *c->vlight, "render vertex light", e);
        if (!c->vlight) {
            rc = ERR_NOMEM;
            goto done;
        }
    }
    if (rgb) {
        if (!(c->rgb = img_new(c->w, c->h, 3, e))) {
            rc = ERR_NOMEM;
            goto done;
        }
        rast_img_meta(c->rgb, &c->cam);
    }
    if (depth) {
        if (!(c->depth = img_new(c->w, c->h, 1, e))) {
            rc = ERR_NOMEM;
            goto done;
        }
        rast_img_meta(c->depth, &c->cam);
    }
    /* lighting in world space: the light is fixed to the camera */
    const Shade *sh = &sc->shade;
    double ll = sqrt(rast_dot(sh->light_dir, sh->light_dir));
    double lc[3] = { 0, 0, 1 };
    if (ll > 0 && isfinite(ll)) {
        lc[0] = sh->light_dir[0] / ll;
        lc[1] = sh->light_dir[1] / ll;
        lc[2] = sh->light_dir[2] / ll;
    }
    camera_dir_to_world(&c->cam, lc, c->lw);
    for (int j = 0; j < 3; j++) {
        c->vw[j] = -c->cam.fwd[j];
    }
    for (int i = 0; i <= RAST_SPEC_N + 1; i++) {
        double x = (double)(i > RAST_SPEC_N ? RAST_SPEC_N : i) / RAST_SPEC_N;
        c->spec_tab[i] = (float)(sh->specular * pow(x, sh->shininess));
    }
    /* bands: a few per thread so that the busy middle rows spread out; one
     * thread needs no bands (binning costs it more than the cache gains:
     * measured) */
    if (c->nthreads > c->h) {
        c->nthreads = c->h;
    }
    if (c->nthreads < 1) {
        c->nthreads = 1;
    }
    if (c->nthreads == 1) {
        c->band_h = c->h;   /* one band: no binning pass */
    } else {
        int nb = c->nthreads * 6;
        c->band_h = (c->h + nb - 1) / nb;
        if (c->band_h < 8) {
            c->band_h = 8;
        }
    }
    c->nbands = (c->h + c->band_h - 1) / c->band_h;
    if (pg) {
        atomic_store(&pg->done, 0);
        atomic_store(&pg->total, (unsigned long)(2 * c->nbands));
    }
    rast_parallel(c, c->nthreads, rast_job_vertices);
    if (c->nbands > 1) {
        c->bins = alloc_zero((size_t)c->nthreads * (size_t)c->nbands, sizeof *c->bins,
                             "triangle bins", e);
        if (!c->bins) {
            rc = ERR_NOMEM;
            goto done;
        }
        rast_parallel(c, c->nthreads, rast_job_bin);
        if (atomic_load(&c->failed)) {
            rc = err_set(e, ERR_NOMEM, "render: out of memory for the triangle bins");
            goto done;
        }
    }
    atomic_store(&c->next_band, 0);
    rast_parallel(c, c->nthreads, rast_job_raster);
    if (progress_cancelled(pg)) {
        rc = err_set(e, ERR_CANCELLED, "render cancelled");
        goto done;
    }
    atomic_store(&c->next_band, 0);
    rast_parallel(c, c->nthreads, rast_job_resolve);
    if (progress_cancelled(pg)) {
        rc = err_set(e, ERR_CANCELLED, "render cancelled");
        goto done;
    }
done:
    if (rc) {
        img_free(c->rgb);
        img_free(c->depth);
    } else {
        if (rgb) {
            *rgb = c->rgb;
        }
        if (depth) {
            *depth = c->depth;
        }
    }
    rast_ctx_free(c);
    alloc_free(c);
    return rc;
}

int
rast_render(Img **out, const RastScene *scene, Progress *pg, Err *e)
{
    return rast_render_depth(out, NULL, scene, pg, e);
}
