/* iso.c - marching cubes over z-slabs in three passes (see iso.h).
 *
 * Pass 1 (parallel over slabs of cell layers) turns every grid sample into
 * one inside bit (value >= level), 64 samples to a word: 1/32 of a float
 * volume.  Pass 2 counts, per slice, the crossings of its x-, y- and
 * z-edges (popcounts of the rows' bits, shifted and xor-ed) and the
 * triangles and extra vertices of its cells; a cell needs looking at only
 * when its eight bits differ, found 64 cells at a time, so the empty parts
 * of the volume cost a few word operations per row.  A prefix sum over the
 * slices gives every slice's first vertex and triangle, the mesh is
 * allocated once at its exact size (peak memory: the output, the bits and
 * a few rows per thread), and pass 3 writes each vertex once, at an id
 * that any cell can compute from the bits (the crossing's rank in its
 * row), and each triangle at its place.  Slabs therefore share their
 * boundary vertices without a merge, and the mesh does not depend on the
 * number of threads.
 */
#include "iso.h"
#include "pctl.h"

#include <math.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <string.h>
#include <unistd.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "../core/alloc.h"
#include "../core/mat.h"
#include "../core/par.h"
#include "iso_tables.h"

typedef struct IsoCtx {
    const float *d;
    size_t off0, sx, sy, sz;      /* sample (x,y,z) at d[off0 + x sx + y sy + z sz] */
    int n[3];                     /* grid samples */
    int nw;                       /* 64-bit words per row of inside bits */
    long dim[3], box0[3], step;   /* for gradients at the grid points */
    size_t gs[3];                 /* samples per grid step along each axis */
    int glo[3], ghi[3];           /* grid points glo..ghi (inclusive) have both neighbours */
    double level;
    float lf;                     /* the smallest float >= level */
    const IsoTables *tab;
    uint64_t *bits;               /* inside bit of every grid sample, row by row */
    uint64_t *so;                 /* per slice: counts, then first ids, of ISO_G_* */
    int nslab, *slab_z;           /* slab k has layers [slab_z[k], slab_z[k + 1]) */
    atomic_int next;
    atomic_bool stop;
    int pass;
    double M[3][4];               /* grid coordinates -> patient mm */
    double N[3][3];               /* grid gradient -> patient gradient */
    bool flip;
    Mesh *out;
    Progress *pg;
} IsoCtx;

/* Vertex groups of a slice (x-edges, y-edges, z-edges to the next slice,
 * extra vertices of its cells) and its cells' triangles. */
enum { ISO_GX, ISO_GY, ISO_GZ, ISO_GE, ISO_GT, ISO_NG };

/* The eight crossing masks of a cell row and their running popcounts. */
enum { ISO_XA, ISO_XB, ISO_XC, ISO_XD, ISO_Y0, ISO_Y1, ISO_Z0, ISO_Z1, ISO_NMASK };

typedef struct IsoWork {
    IsoCtx *c;
    uint32_t *idc;                /* ISO_NMASK * (nx + 1): vertex id of each crossing */
    uint32_t *rb;                 /* 5 * ny: first ids of the rows' groups (see iso_bases) */
} IsoWork;

/* Population count without the POPCNT instruction (not in baseline x86-64). */
static inline int
iso_popc(uint64_t x)
{
    x = x - (x >> 1 & 0x5555555555555555ULL);
    x = (x & 0x3333333333333333ULL) + (x >> 2 & 0x3333333333333333ULL);
    x = (x + (x >> 4)) & 0x0f0f0f0f0f0f0f0fULL;
    return (int)((x * 0x0101010101010101ULL) >> 56);
}

void
iso_opts_default(IsoOpts *o)
{
    memset(o, 0, sizeof *o);
    o->step = 1;
}

int
iso_level_auto(Vol *v, double *level, Err *e)
{
    double lo, hi;
    if (!vol_values(v, e)) {
        return e ? e->code : ERR_NOMEM;
    }
    int rc = pctl_vol(v, 30, 99, &lo, &hi, e);
    if (rc) {
        return rc;
    }
    *level = lo + 0.25 * (hi - lo);
    return ERR_OK;
}

static inline size_t
iso_off(const IsoCtx *c, int x, int y, int z)
{
    return c->off0 + (size_t)x * c->sx + (size_t)y * c->sy + (size_t)z * c->sz;
}

static inline const uint64_t *
iso_row(const IsoCtx *c, int y, int s)
{
    return c->bits + ((size_t)s * c->n[1] + (size_t)y) * (size_t)c->nw;
}

/* Bits of samples x + 1 in word k (bit x of the result is sample x + 1). */
static inline uint64_t
iso_sh1(const uint64_t *r, int k, int nw)
{
    return r[k] >> 1 | (k + 1 < nw ? r[k + 1] << 63 : 0);
}

/* Cells (and x-edges) x <= nx - 2 in word k. */
static inline uint64_t
iso_cellmask(int nx, int k)
{
    int last = nx - 2 - 64 * k;   /* highest valid bit */
    return last >= 63 ? ~0ULL : (last < 0 ? 0 : (2ULL << last) - 1);
}

static inline uint64_t
iso_xcross(const uint64_t *r, int k, int nw, int nx)
{
    return (r[k] ^ iso_sh1(r, k, nw)) & iso_cellmask(nx, k);
}

/* ---- pass 1a: inside bits ---------------------------------------------- */

static void
iso_bits_slice(IsoCtx *c, int s)
{
    int nx = c->n[0], nw = c->nw;
    float lf = c->lf;
    for (int y = 0; y < c->n[1]; y++) {
        const float *r = c->d + iso_off(c, 0, y, s);
        uint64_t *out = c->bits + ((size_t)s * c->n[1] + (size_t)y) * (size_t)nw;
        for (int k = 0; k < nw; k++) {
            int x0 = 64 * k, n = nx - x0 < 64 ? nx - x0 : 64;
            uint64_t w = 0;
#ifdef __SSE2__
            if (c->sx == 1 && n == 64) {
                __m128 l4 = _mm_set1_ps(lf);
                for (int j = 0; j < 16; j++) {
                    __m128 v4 = _mm_loadu_ps(r + x0 + 4 * j);
                    w |= (uint64_t)_mm_movemask_ps(_mm_cmpge_ps(v4, l4)) << (4 * j);
                }
                out[k] = w;
                continue;
            }
#endif
            for (int j = 0; j < n; j++) {
                w |= (uint64_t)(r[(size_t)(x0 + j) * c->sx] >= lf) << j;
            }
            out[k] = w;
        }
    }
}

/* ---- pass 1b: counts ---------------------------------------------------- */

static inline void
iso_corner_g(const IsoCtx *c, int x, int y, int z, double g[8])
{
    const float *p = c->d + iso_off(c, x, y, z);
    size_t sx = c->sx, sy = c->sy, sz = c->sz;
    g[0] = (double)p[0] - c->level;
    g[1] = (double)p[sx] - c->level;
    g[2] = (double)p[sy] - c->level;
    g[3] = (double)p[sx + sy] - c->level;
    g[4] = (double)p[sz] - c->level;
    g[5] = (double)p[sx + sz] - c->level;
    g[6] = (double)p[sy + sz] - c->level;
    g[7] = (double)p[sx + sy + sz] - c->level;
}

static inline int
iso_cfg_at(int b, uint64_t a0, uint64_t a1, uint64_t b0, uint64_t b1, uint64_t c0, uint64_t c1,
           uint64_t d0, uint64_t d1)
{
    return (int)((a0 >> b & 1) | (a1 >> b & 1) << 1 | (b0 >> b & 1) << 2 | (b1 >> b & 1) << 3 |
                 (c0 >> b & 1) << 4 | (c1 >> b & 1) << 5 | (d0 >> b & 1) << 6 |
                 (d1 >> b & 1) << 7);
}

/* x- and y-edge crossings of slice s. */
static void
iso_count_slice(IsoCtx *c, int s)
{
    int nx = c->n[0], ny = c->n[1], nw = c->nw;
    uint64_t nxc = 0, nyc = 0;
    for (int y = 0; y < ny; y++) {
        const uint64_t *a = iso_row(c, y, s);
        for (int k = 0; k < nw; k++) {
            nxc += (uint64_t)iso_popc(iso_xcross(a, k, nw, nx));
        }
        if (y + 1 < ny) {
            const uint64_t *b = a + nw;
            for (int k = 0; k < nw; k++) {
                nyc += (uint64_t)iso_popc(a[k] ^ b[k]);
            }
        }
    }
    uint64_t *so = c->so + ISO_NG * (size_t)s;
    so[ISO_GX] = nxc;
    so[ISO_GY] = nyc;
    so[ISO_GZ] = so[ISO_GE] = so[ISO_GT] = 0;
}

/* z-edge crossings, triangles and extra vertices of layer s. */
static void
iso_count_layer(IsoCtx *c, int s)
{
    int nx = c->n[0], ny = c->n[1], nw = c->nw;
    const IsoTables *tab = c->tab;
    uint64_t nzc = 0, ne = 0, nt = 0;
    for (int y = 0; y < ny; y++) {
        const uint64_t *a = iso_row(c, y, s), *cc = iso_row(c, y, s + 1);
        for (int k = 0; k < nw; k++) {
            nzc += (uint64_t)iso_popc(a[k] ^ cc[k]);
        }
        if (y + 1 == ny) {
            continue;
        }
        const uint64_t *b = a + nw, *d = cc + nw;
        for (int k = 0; k < nw; k++) {
            uint64_t a0 = a[k], a1 = iso_sh1(a, k, nw), b0 = b[k], b1 = iso_sh1(b, k, nw);
            uint64_t c0 = cc[k], c1 = iso_sh1(cc, k, nw), d0 = d[k], d1 = iso_sh1(d, k, nw);
            uint64_t all = a0 & a1 & b0 & b1 & c0 & c1 & d0 & d1;
            uint64_t any = a0 | a1 | b0 | b1 | c0 | c1 | d0 | d1;
            uint64_t m = (any & ~all) & iso_cellmask(nx, k);
            while (m) {
                int bit = __builtin_ctzll(m);
                m &= m - 1;
                int cfg = iso_cfg_at(bit, a0, a1, b0, b1, c0, c1, d0, d1);
                const IsoCfg *ci = &tab->cfg[cfg];
                int idx = ci->base;
                if (!ci->simple) {
                    double g[8];
                    iso_corner_g(c, 64 * k + bit, y, s, g);
                    idx = iso_key(tab, cfg, g);
                }
                nt += tab->ent[idx].ntri;
                ne += tab->ent[idx].nextra;
            }
        }
    }
    uint64_t *so = c->so + ISO_NG * (size_t)s;
    so[ISO_GZ] = nzc;
    so[ISO_GE] = ne;
    so[ISO_GT] = nt;
}

/* ---- pass 2 ------------------------------------------------------------ */

/* Central-difference gradient (per grid step) at grid point (x, y, z),
 * one-sided at the volume's faces; neighbours outside the box are used. */
static inline void
iso_grad(const IsoCtx *c, int x, int y, int z, double g[3])
{
    long id[3] = { c->box0[0] + c->step * x, c->box0[1] + c->step * y,
                   c->box0[2] + c->step * z };
    size_t o = (size_t)id[0] + (size_t)c->dim[0] * ((size_t)id[1] + (size_t)c->dim[1] *
                                                    (size_t)id[2]);
    const float *p = c->d + o;
    long st = c->step;
    if (id[0] >= st && id[1] >= st && id[2] >= st && id[0] + st < c->dim[0] &&
        id[1] + st < c->dim[1] && id[2] + st < c->dim[2]) {
        for (int a = 0; a < 3; a++) {
            g[a] = 0.5 * ((double)p[c->gs[a]] - (double)p[-(ptrdiff_t)c->gs[a]]);
        }
        return;
    }
    for (int a = 0; a < 3; a++) {
        long lo = id[a] - st < 0 ? 0 : id[a] - st;
        long hi = id[a] + st > c->dim[a] - 1 ? c->dim[a] - 1 : id[a] + st;
        if (hi == lo) {
            g[a] = 0;
            continue;
        }
        size_t unit = c->gs[a] / (size_t)st;
        double fl = p[-(ptrdiff_t)((size_t)(id[a] - lo) * unit)];
        double fh = p[(size_t)(hi - id[a]) * unit];
        g[a] = (fh - fl) * (double)st / (double)(hi - lo);
    }
}

/* Writes vertex id at grid point p (grid coordinates) with grid gradient gr;
 * dir (grid) is the inside-to-outside direction used when gr vanishes. */
static inline void
iso_put(IsoCtx *c, uint32_t id, const double p[3], const double gr[3], const double dir[3])
{
    float *dp = c->out->pos + 3 * (size_t)id, *dn = c->out->nrm + 3 * (size_t)id;
    float n[3], len = 0;
    for (int i = 0; i < 3; i++) {
        dp[i] = (float)(c->M[i][0] * p[0] + c->M[i][1] * p[1] + c->M[i][2] * p[2] + c->M[i][3]);
        n[i] = -(float)(c->N[i][0] * gr[0] + c->N[i][1] * gr[1] + c->N[i][2] * gr[2]);
        len += n[i] * n[i];
    }
    /* a vanishing, tiny or non-finite gradient: the edge's direction instead */
    if (!(len > 1e-30f && len < 1e30f)) {
        len = 0;
        for (int i = 0; i < 3; i++) {
            n[i] = (float)(c->M[i][0] * dir[0] + c->M[i][1] * dir[1] + c->M[i][2] * dir[2]);
            len += n[i] * n[i];
        }
    }
    float inv = len > 0 ? 1.0f / sqrtf(len) : 0.0f;
    for (int i = 0; i < 3; i++) {
        dn[i] = n[i] * inv;
    }
}

/* The crossing on the edge from grid point (x,y,z) one step along axis a. */
static void
iso_edge_vertex(IsoCtx *c, uint32_t id, int x, int y, int z, int a)
{
    int q[3] = { x, y, z };
    if (q[0] >= c->glo[0] && q[1] >= c->glo[1] && q[2] >= c->glo[2] && q[0] < c->ghi[0] &&
        q[1] < c->ghi[1] && q[2] < c->ghi[2]) {
        /* both ends have all six neighbours: central differences directly */
        size_t o = iso_off(c, x, y, z), st = c->gs[a];
        const float *p0 = c->d + o, *p1 = p0 + st;
        double g0 = (double)*p0 - c->level, g1 = (double)*p1 - c->level;
        bool in0 = *p0 >= c->lf;
        double t = in0 ? iso_cross_t(g0, g1) : 1.0 - iso_cross_t(g1, g0);
        double gr[3], p[3] = { x, y, z }, dir[3] = { 0, 0, 0 };
        for (int b = 0; b < 3; b++) {
            size_t sb = c->gs[b];
            double ga = (double)p0[sb] - (double)p0[-(ptrdiff_t)sb];
            double gb = (double)p1[sb] - (double)p1[-(ptrdiff_t)sb];
            gr[b] = 0.5 * (ga + (gb - ga) * t);
        }
        p[a] += t;
        dir[a] = in0 ? 1.0 : -1.0;
        iso_put(c, id, p, gr, dir);
        return;
    }
    int r[3] = { x, y, z };
    r[a]++;
    size_t o = iso_off(c, x, y, z);
    float f0 = c->d[o], f1 = c->d[o + (a == 0 ? c->sx : (a == 1 ? c->sy : c->sz))];
    double g0 = (double)f0 - c->level, g1 = (double)f1 - c->level;
    /* t from the lower end, computed from the inside end as everywhere */
    bool in0 = f0 >= c->lf;
    double t = in0 ? iso_cross_t(g0, g1) : 1.0 - iso_cross_t(g1, g0);
    double p[3] = { x, y, z }, ga[3], gb[3], gr[3], dir[3] = { 0, 0, 0 };
    p[a] += t;
    dir[a] = in0 ? 1.0 : -1.0;
    iso_grad(c, x, y, z, ga);
    iso_grad(c, r[0], r[1], r[2], gb);
    for (int i = 0; i < 3; i++) {
        gr[i] = ga[i] + (gb[i] - ga[i]) * t;
    }
    iso_put(c, id, p, gr, dir);
}

/* First ids of each row's groups: x- and y-edges of slice s (rb, rb + ny)
 * and, when z, z-edges of layer s (rb + 2 ny). */
static void
iso_bases(const IsoCtx *c, int s, uint32_t *rb, bool z)
{
    int nx = c->n[0], ny = c->n[1], nw = c->nw;
    const uint64_t *so = c->so + ISO_NG * (size_t)s;
    uint32_t ix = (uint32_t)so[ISO_GX], iy = (uint32_t)so[ISO_GY], iz = (uint32_t)so[ISO_GZ];
    for (int y = 0; y < ny; y++) {
        const uint64_t *a = iso_row(c, y, s);
        rb[y] = ix;
        rb[ny + y] = iy;
        for (int k = 0; k < nw; k++) {
            ix += (uint32_t)iso_popc(iso_xcross(a, k, nw, nx));
        }
        if (y + 1 < ny) {
            for (int k = 0; k < nw; k++) {
                iy += (uint32_t)iso_popc(a[k] ^ a[nw + k]);
            }
        }
        if (z) {
            const uint64_t *cc = iso_row(c, y, s + 1);
            rb[2 * ny + y] = iz;
            for (int k = 0; k < nw; k++) {
                iz += (uint32_t)iso_popc(a[k] ^ cc[k]);
            }
        }
    }
}

/* Vertices of the x- and y-edges of slice s (rb from iso_bases). */
static void
iso_gen_slice(IsoCtx *c, int s, const uint32_t *rb)
{
    int nx = c->n[0], ny = c->n[1], nw = c->nw;
    for (int y = 0; y < ny; y++) {
        const uint64_t *a = iso_row(c, y, s);
        uint32_t id = rb[y];
        for (int k = 0; k < nw; k++) {
            uint64_t m = iso_xcross(a, k, nw, nx);
            while (m) {
                int bit = __builtin_ctzll(m);
                m &= m - 1;
                iso_edge_vertex(c, id++, 64 * k + bit, y, s, 0);
            }
        }
        if (y + 1 < ny) {
            const uint64_t *b = a + nw;
            id = rb[ny + y];
            for (int k = 0; k < nw; k++) {
                uint64_t m = a[k] ^ b[k];
                while (m) {
                    int bit = __builtin_ctzll(m);
                    m &= m - 1;
                    iso_edge_vertex(c, id++, 64 * k + bit, y, s, 1);
                }
            }
        }
    }
}

static void
iso_gen_z(IsoCtx *c, int s, const uint32_t *rbz)
{
    int ny = c->n[1], nw = c->nw;
    for (int y = 0; y < ny; y++) {
        const uint64_t *a = iso_row(c, y, s), *b = iso_row(c, y, s + 1);
        uint32_t id = rbz[y];
        for (int k = 0; k < nw; k++) {
            uint64_t m = a[k] ^ b[k];
            while (m) {
                int bit = __builtin_ctzll(m);
                m &= m - 1;
                iso_edge_vertex(c, id++, 64 * k + bit, y, s, 2);
            }
        }
    }
}

/* An extra vertex of cell (x,y,z): weights over the cell's edge slots. */
static void
iso_extra_vertex(IsoCtx *c, uint32_t id, int x, int y, int z, const double g[8],
                 const float *wt)
{
    double loc[3] = { 0, 0, 0 }, dir[3] = { 0, 0, 0 };
    for (int e = 0; e < 12; e++) {
        if (wt[e] == 0) {
            continue;
        }
        int ca = iso_edge_corner[e][0], cb = iso_edge_corner[e][1], a = e / 4;
        double t = g[ca] >= 0 ? iso_cross_t(g[ca], g[cb]) : 1.0 - iso_cross_t(g[cb], g[ca]);
        double p[3] = { ca & 1, ca >> 1 & 1, ca >> 2 & 1 };
        p[a] += t;
        for (int i = 0; i < 3; i++) {
            loc[i] += wt[e] * p[i];
        }
        dir[a] += (g[ca] >= 0 ? 1.0 : -1.0) * wt[e];
    }
    double gr[3] = { 0, 0, 0 };
    for (int k = 0; k < 8; k++) {
        double gc[3];
        iso_grad(c, x + (k & 1), y + (k >> 1 & 1), z + (k >> 2 & 1), gc);
        double wk = ((k & 1) ? loc[0] : 1 - loc[0]) * ((k >> 1 & 1) ? loc[1] : 1 - loc[1]) *
                    ((k >> 2 & 1) ? loc[2] : 1 - loc[2]);
        for (int i = 0; i < 3; i++) {
            gr[i] += wk * gc[i];
        }
    }
    double p[3] = { x + loc[0], y + loc[1], z + loc[2] };
    iso_put(c, id, p, gr, dir);
}

/* Cells of layer s; rb0: bases of slice s with its z-edges, rb1: slice s + 1. */
static void
iso_cells_layer(IsoWork *w, int s, const uint32_t *rb0, const uint32_t *rb1)
{
    IsoCtx *c = w->c;
    int nx = c->n[0], ny = c->n[1], nw = c->nw;
    const IsoTables *tab = c->tab;
    uint32_t *tri = c->out->tri;
    size_t ti = (size_t)c->so[ISO_NG * (size_t)s + ISO_GT];
    uint32_t eid = (uint32_t)c->so[ISO_NG * (size_t)s + ISO_GE];
    /* slot -> (mask, bit offset) */
    static const uint8_t smask[12] = { ISO_XA, ISO_XB, ISO_XC, ISO_XD, ISO_Y0, ISO_Y0, ISO_Y1,
                                       ISO_Y1, ISO_Z0, ISO_Z0, ISO_Z1, ISO_Z1 };
    static const uint8_t sdx[12] = { 0, 0, 0, 0, 0, 1, 0, 1, 0, 1, 0, 1 };
    size_t soff[12];
    for (int q = 0; q < 12; q++) {
        soff[q] = (size_t)smask[q] * (size_t)(nx + 1) + sdx[q];
    }
    for (int y = 0; y + 1 < ny; y++) {
        const uint64_t *a = iso_row(c, y, s), *b = a + nw;
        const uint64_t *cc = iso_row(c, y, s + 1), *d = cc + nw;
        uint32_t *idc = w->idc;
        uint32_t base[ISO_NMASK] = { rb0[y], rb0[y + 1], rb1[y], rb1[y + 1],
                                     rb0[ny + y], rb1[ny + y], rb0[2 * ny + y],
                                     rb0[2 * ny + y + 1] };
        bool have_masks = false;
        for (int k = 0; k < nw; k++) {
            uint64_t a0 = a[k], a1 = iso_sh1(a, k, nw), b0 = b[k], b1 = iso_sh1(b, k, nw);
            uint64_t c0 = cc[k], c1 = iso_sh1(cc, k, nw), d0 = d[k], d1 = iso_sh1(d, k, nw);
            uint64_t all = a0 & a1 & b0 & b1 & c0 & c1 & d0 & d1;
            uint64_t any = a0 | a1 | b0 | b1 | c0 | c1 | d0 | d1;
            uint64_t m = (any & ~all) & iso_cellmask(nx, k);
            if (!m) {
                continue;
            }
            if (!have_masks) {
                /* the vertex id of every crossing of the row's eight edge rows */
                const uint64_t *rows[4] = { a, b, cc, d };
                for (int q = 0; q < ISO_NMASK; q++) {
                    uint32_t id = base[q], *ic = idc + q * (nx + 1);
                    for (int j = 0; j < nw; j++) {
                        uint64_t mq;
                        if (q < 4) {
                            mq = iso_xcross(rows[q], j, nw, nx);
                        } else if (q == ISO_Y0) {
                            mq = a[j] ^ b[j];
                        } else if (q == ISO_Y1) {
                            mq = cc[j] ^ d[j];
                        } else if (q == ISO_Z0) {
                            mq = a[j] ^ cc[j];
                        } else {
                            mq = b[j] ^ d[j];
                        }
                        while (mq) {
                            ic[64 * j + __builtin_ctzll(mq)] = id++;
                            mq &= mq - 1;
                        }
                    }
                }
                have_masks = true;
            }
            while (m) {
                int bit = __builtin_ctzll(m);
                m &= m - 1;
                int x = 64 * k + bit;
                int cfg = iso_cfg_at(bit, a0, a1, b0, b1, c0, c1, d0, d1);
                const IsoCfg *ci = &tab->cfg[cfg];
                const IsoEnt *en;
                double g[8];
                uint32_t ids[12 + ISO_EXTRA_MAX];
                if (ci->simple) {
                    en = &tab->ent[ci->base];
                } else {
                    iso_corner_g(c, x, y, s, g);
                    en = &tab->ent[iso_key(tab, cfg, g)];
                }
                if (en->nextra) {
                    if (ci->simple) {
                        iso_corner_g(c, x, y, s, g);
                    }
                    for (int q = 0; q < en->nextra; q++) {
                        ids[12 + q] = eid;
                        iso_extra_vertex(c, eid++, x, y, s, g, tab->ext + 12 * (en->ext + q));
                    }
                }
                const uint8_t *ts = tab->tri + 3 * (size_t)en->tri;
                uint32_t *tp = tri + 3 * ti;
                for (int q = 0; q < 3 * en->ntri; q++) {
                    int sl = ts[q];
                    tp[q] = sl < 12 ? idc[soff[sl] + x] : ids[sl];
                }
                if (c->flip) {
                    for (int q = 0; q < en->ntri; q++) {
                        uint32_t t1 = tp[3 * q + 1];
                        tp[3 * q + 1] = tp[3 * q + 2];
                        tp[3 * q + 2] = t1;
                    }
                }
                ti += en->ntri;
            }
        }
    }
}

/* Runs pass c->pass over slab k: 1 bits, 2 counts, 3 vertices and triangles. */
static bool
iso_slab(IsoWork *w, int k)
{
    IsoCtx *c = w->c;
    int z0 = c->slab_z[k], z1 = c->slab_z[k + 1], nz = c->n[2];
    bool last = z1 == nz - 1;
    for (int s = z0; s < z1; s++) {
        if (c->pass == 1) {
            iso_bits_slice(c, s);
            if (last && s + 1 == nz - 1) {
                iso_bits_slice(c, s + 1);
            }
        } else if (c->pass == 2) {
            iso_count_slice(c, s);
            if (last && s + 1 == nz - 1) {
                iso_count_slice(c, s + 1);
            }
            iso_count_layer(c, s);
        } else {
            int ny = c->n[1];
            uint32_t *rb0 = w->rb, *rb1 = w->rb + 3 * ny;
            iso_bases(c, s, rb0, true);
            iso_bases(c, s + 1, rb1, false);
            iso_gen_slice(c, s, rb0);
            if (last && s + 1 == nz - 1) {
                iso_gen_slice(c, s + 1, rb1);
            }
            iso_gen_z(c, s, rb0 + 2 * ny);
            iso_cells_layer(w, s, rb0, rb1);
        }
        if ((c->pass != 1 && progress_step(c->pg, 1)) || atomic_load(&c->stop)) {
            return false;
        }
    }
    return true;
}

static void
iso_thread(void *arg, int i)
{
    IsoWork *w = (IsoWork *)arg + i;   /* each worker its own buffers */
    IsoCtx *c = w->c;
    for (;;) {
        int k = atomic_fetch_add(&c->next, 1);
        if (k >= c->nslab || atomic_load(&c->stop)) {
            break;
        }
        if (!iso_slab(w, k)) {
            atomic_store(&c->stop, true);
            break;
        }
    }
}

/* Runs the current pass on nt workers (the caller is one of them). */
static void
iso_run(IsoCtx *c, IsoWork *w, int nt)
{
    atomic_store(&c->next, 0);
    par_run(nt, iso_thread, w);
}

static void
iso_work_free(IsoWork *w, int nt)
{
    for (int i = 0; w && i < nt; i++) {
        alloc_free(w[i].idc);
        alloc_free(w[i].rb);
    }
    alloc_free(w);
}

static int
iso_setup(IsoCtx *c, Vol *v, const IsoOpts *o, Err *e)
{
    if (!isfinite(o->level)) {
        return err_set(e, ERR_RANGE, "isosurface level must be a finite number");
    }
    if (o->step < 1) {
        return err_set(e, ERR_RANGE, "isosurface step is %d; it must be >= 1", o->step);
    }
    for (int a = 0; a < 3; a++) {
        if (!(v->spacing[a] > 0) || !isfinite(v->spacing[a])) {
            return err_set(e, ERR_RANGE,
                           "voxel spacing is %g x %g x %g mm; every spacing must be > 0",
                           v->spacing[0], v->spacing[1], v->spacing[2]);
        }
    }
    if (!mat4_is_valid_affine(&v->ijk_to_ras)) {
        return err_set(e, ERR_RANGE, "the volume's index-to-patient matrix is singular");
    }
    bool whole = o->box1[0] == 0 && o->box1[1] == 0 && o->box1[2] == 0;
    for (int a = 0; a < 3; a++) {
        size_t b0 = whole ? 0 : o->box0[a], b1 = whole ? v->dim[a] - 1 : o->box1[a];
        if (b0 > b1 || b1 >= v->dim[a]) {
            return err_set(e, ERR_RANGE, "box %zu:%zu on axis %c is outside 0:%zu", b0, b1,
                           "xyz"[a], v->dim[a] - 1);
        }
        c->dim[a] = (long)v->dim[a];
        c->box0[a] = (long)b0;
        c->n[a] = (int)((b1 - b0) / (size_t)o->step + 1);
    }
    c->step = o->step;
    c->gs[0] = (size_t)o->step;
    c->gs[1] = (size_t)o->step * v->dim[0];
    c->gs[2] = (size_t)o->step * v->dim[0] * v->dim[1];
    for (int a = 0; a < 3; a++) {
        /* box0 + step g - step >= 0 and box0 + step g + step <= dim - 1 */
        long lo = (o->step - c->box0[a] + o->step - 1) / o->step;
        long hi = (c->dim[a] - 1 - o->step - c->box0[a]);
        hi = hi < 0 ? -1 : hi / o->step;
        c->glo[a] = (int)(lo < 0 ? 0 : lo);
        c->ghi[a] = (int)hi;
    }
    c->level = o->level;
    float lf = (float)o->level;
    if ((double)lf < o->level) {
        lf = nextafterf(lf, INFINITY);
    }
    c->lf = lf;
    size_t st = (size_t)o->step;
    c->sx = st;
    c->sy = st * v->dim[0];
    c->sz = st * v->dim[0] * v->dim[1];
    c->off0 = (size_t)c->box0[0] +
              v->dim[0] * ((size_t)c->box0[1] + v->dim[1] * (size_t)c->box0[2]);
    /* grid point g -> index box0 + step g -> patient */
    const Mat4 *m = &v->ijk_to_ras;
    Mat4 g2p;
    mat4_identity(&g2p);
    for (int i = 0; i < 3; i++) {
        double t = m->m[i][3];
        for (int j = 0; j < 3; j++) {
            c->M[i][j] = g2p.m[i][j] = m->m[i][j] * o->step;
            t += m->m[i][j] * (double)c->box0[j];
        }
        c->M[i][3] = g2p.m[i][3] = t;
    }
    Mat4 inv;
    if (!mat4_invert(&inv, &g2p)) {
        return err_set(e, ERR_RANGE, "the volume's index-to-patient matrix is singular");
    }
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            c->N[i][j] = inv.m[j][i];
        }
    }
    double det = g2p.m[0][0] * (g2p.m[1][1] * g2p.m[2][2] - g2p.m[1][2] * g2p.m[2][1]) -
                 g2p.m[0][1] * (g2p.m[1][0] * g2p.m[2][2] - g2p.m[1][2] * g2p.m[2][0]) +
                 g2p.m[0][2] * (g2p.m[1][0] * g2p.m[2][1] - g2p.m[1][1] * g2p.m[2][0]);
    c->flip = det < 0;
    return ERR_OK;
}

int
iso_extract(Mesh *out, Vol *v, const IsoOpts *o, Progress *pg, Err *e)
{
    IsoCtx c;
    memset(&c, 0, sizeof c);
    int rc = iso_setup(&c, v, o, e);
    if (rc) {
        return rc;
    }
    c.tab = iso_tables();
    if (!c.tab->ok) {
        return err_set(e, ERR_UNSUPPORTED, "marching cubes case tables could not be built");
    }
    int nx = c.n[0], ny = c.n[1], nz = c.n[2];
    if (nx < 2 || ny < 2 || nz < 2) {
        return ERR_OK;
    }
    c.d = vol_values(v, e);
    if (!c.d) {
        return ERR_NOMEM;
    }
    c.out = out;
    c.pg = pg;
    int nl = nz - 1;
    int nt = par_threads(o->threads, nl);
    c.nslab = nt == 1 ? 1 : (4 * nt < nl ? 4 * nt : nl);
    if (pg) {
        /* the job owns done and cancel; an early cancel is kept */
        atomic_store(&pg->total, 2UL * (unsigned long)nl);
    }

    size_t nrow = (size_t)ny * nz;
    c.nw = (nx + 63) / 64;
    IsoWork *w = NULL;
    c.bits = alloc_array(nrow * (size_t)c.nw, sizeof *c.bits, "isosurface inside bits", e);
    c.so = c.bits ? alloc_array(ISO_NG * (size_t)nz, sizeof *c.so, "isosurface slices", e)
                  : NULL;
    c.slab_z = c.so ? alloc_array((size_t)c.nslab + 1, sizeof *c.slab_z, "slabs", e) : NULL;
    w = c.slab_z ? alloc_zero((size_t)nt, sizeof *w, "isosurface workers", e) : NULL;
    rc = w ? ERR_OK : ERR_NOMEM;
    for (int i = 0; !rc && i < nt; i++) {
        w[i].c = &c;
        if (!(w[i].idc = alloc_array((size_t)ISO_NMASK * (nx + 1), 4, "isosurface masks", e)) ||
            !(w[i].rb = alloc_array(6 * (size_t)ny, 4, "isosurface masks", e))) {
            rc = ERR_NOMEM;
        }
    }
    if (rc) {
        goto done;
    }
    for (int k = 0; k <= c.nslab; k++) {
        c.slab_z[k] = (int)((long)nl * k / c.nslab);
    }
    for (c.pass = 1; c.pass <= 2; c.pass++) {
        iso_run(&c, w, nt);
    }
    if (atomic_load(&c.stop)) {
        rc = err_set(e, ERR_CANCELLED, "isosurface cancelled");
        goto done;
    }
    /* exclusive prefix sums: vertex ids slice by slice (x, y, z, extra), triangles */
    uint64_t nv = 0, ntr = 0;
    for (int z = 0; z < nz; z++) {
        uint64_t *so = c.so + ISO_NG * (size_t)z;
        for (int g = 0; g < ISO_GT; g++) {
            uint64_t n = so[g];
            so[g] = nv;
            nv += n;
        }
        uint64_t n = so[ISO_GT];
        so[ISO_GT] = ntr;
        ntr += n;
    }
    if (nv > UINT32_MAX) {
        rc = err_set(e, ERR_RANGE, "isosurface has %llu vertices; at most 2^32 - 1 fit",
                     (unsigned long long)nv);
        goto done;
    }
    if (nv == 0) {
        progress_step(pg, (unsigned long)nl);
        goto done;
    }
    if (!(out->pos = alloc_array((size_t)nv, 3 * sizeof(float), "mesh vertices", e)) ||
        !(out->nrm = alloc_array((size_t)nv, 3 * sizeof(float), "mesh normals", e)) ||
        !(out->tri = alloc_array((size_t)ntr, 3 * sizeof(uint32_t), "mesh triangles", e))) {
        mesh_done(out);
        rc = ERR_NOMEM;
        goto done;
    }
    out->cap_vert = out->n_vert = (size_t)nv;
    out->cap_tri = out->n_tri = (size_t)ntr;
    c.pass = 3;
    iso_run(&c, w, nt);
    if (atomic_load(&c.stop)) {
        mesh_done(out);
        rc = err_set(e, ERR_CANCELLED, "isosurface cancelled");
    }
done:
    iso_work_free(w, nt);
    alloc_free(c.bits);
    alloc_free(c.so);
    alloc_free(c.slab_z);
    return rc;
}
