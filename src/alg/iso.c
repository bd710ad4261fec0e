/* iso.c - marching cubes over z-slabs in two passes (see iso.h).
 *
 * Pass 1 (parallel over slabs of cell layers) computes the inside flags of
 * each slice, per row the first and last x-edge crossing ("trim", as Flying
 * Edges does) and counts, per row, the crossings of its x-edges, of the
 * y-edges to the next row, of the z-edges to the next slice, and the
 * triangles and extra vertices of its cells.  A prefix sum turns the counts
 * into the vertex and triangle numbers of every row, the mesh is allocated
 * once at its exact size, and pass 2 (parallel again) writes each vertex
 * once and each triangle at its place.  Slice z0 of a slab belongs to that
 * slab; the slab below numbers the same crossings in the same order without
 * writing them, so slabs share their boundary vertices without merging.
 * Cells outside the trimmed span of their four rows are all inside or all
 * outside and are skipped without looking at the data.
 */
#include "iso.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <string.h>
#include <unistd.h>

#include "../core/alloc.h"
#include "../core/mat.h"
#include "iso_tables.h"

typedef struct IsoRow {
    int32_t xl, xr;   /* first and last crossing x-edge (xl > xr: none) */
    uint8_t ls, rs;   /* inside flag of the first and last sample */
} IsoRow;

typedef struct IsoCtx {
    const float *d;
    size_t off0, sx, sy, sz;      /* sample (x,y,z) at d[off0 + x sx + y sy + z sz] */
    int n[3];                     /* grid samples */
    long dim[3], box0[3], step;   /* for gradients at the grid points */
    double level;
    float lf;                     /* the smallest float >= level */
    const IsoTables *tab;
    IsoRow *rows;                 /* n[1] * n[2] */
    uint64_t *vo;                 /* 4 per row (x, y, z, extra): counts, then offsets */
    uint64_t *to;                 /* per row: triangle counts, then offsets */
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

typedef struct IsoWork {
    IsoCtx *c;
    uint8_t *fl[2];               /* pass 1: inside flags of two slices */
    IsoRow *rw[2];                /* pass 1: row info of the same slices */
    uint32_t *xc[2], *yc[2], *zc; /* pass 2: vertex ids of the crossing edges */
    uint8_t *col;                 /* pass 2: column codes of one cell row */
} IsoWork;

void
iso_opts_default(IsoOpts *o)
{
    memset(o, 0, sizeof *o);
    o->step = 1;
}

static inline size_t
iso_off(const IsoCtx *c, int x, int y, int z)
{
    return c->off0 + (size_t)x * c->sx + (size_t)y * c->sy + (size_t)z * c->sz;
}

/* ---- pass 1 ------------------------------------------------------------ */

static void
iso_flags_slice(const IsoCtx *c, int z, uint8_t *f, IsoRow *rw)
{
    int nx = c->n[0];
    float lf = c->lf;
    for (int y = 0; y < c->n[1]; y++) {
        const float *r = c->d + iso_off(c, 0, y, z);
        uint8_t *fr = f + (size_t)y * nx;
        if (c->sx == 1) {
            for (int x = 0; x < nx; x++) {
                fr[x] = r[x] >= lf;
            }
        } else {
            for (int x = 0; x < nx; x++) {
                fr[x] = r[(size_t)x * c->sx] >= lf;
            }
        }
        int xl = 0, xr = nx - 2;
        while (xl < nx - 1 && fr[xl] == fr[xl + 1]) {
            xl++;
        }
        if (xl < nx - 1) {
            while (fr[xr] == fr[xr + 1]) {
                xr--;
            }
        } else {
            xl = nx;
            xr = -1;
        }
        rw[y].xl = xl;
        rw[y].xr = xr;
        rw[y].ls = fr[0];
        rw[y].rs = fr[nx - 1];
    }
}

/* Sample span [*lo, *hi] outside which rows a..d (NULL: fewer) agree and
 * are constant; false when they agree everywhere. */
static inline bool
iso_span(int nx, const IsoRow *a, const IsoRow *b, const IsoRow *cc, const IsoRow *d, int *lo,
         int *hi)
{
    const IsoRow *r[4] = { a, b, cc, d };
    int l = nx, h = -1;
    bool ldiff = false, rdiff = false;
    for (int k = 0; k < 4 && r[k]; k++) {
        if (r[k]->xl <= r[k]->xr) {
            l = r[k]->xl < l ? r[k]->xl : l;
            h = r[k]->xr + 1 > h ? r[k]->xr + 1 : h;
        }
        ldiff |= r[k]->ls != a->ls;
        rdiff |= r[k]->rs != a->rs;
    }
    if (ldiff) {
        l = 0;
    }
    if (rdiff) {
        h = nx - 1;
    }
    *lo = l;
    *hi = h;
    return l <= h;
}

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
iso_cell_ent(const IsoCtx *c, int cfg, int x, int y, int z)
{
    const IsoCfg *ci = &c->tab->cfg[cfg];
    if (ci->simple) {
        return ci->base;
    }
    double g[8];
    iso_corner_g(c, x, y, z, g);
    return iso_key(c->tab, cfg, g);
}

/* Pass 1 of layer s (flags f0 = slice s, f1 = slice s + 1). */
static void
iso_count_layer(IsoWork *w, int s, const uint8_t *f0, const uint8_t *f1, const IsoRow *r0,
                const IsoRow *r1)
{
    IsoCtx *c = w->c;
    int nx = c->n[0], ny = c->n[1];
    for (int y = 0; y < ny; y++) {
        uint64_t *vo = c->vo + 4 * ((size_t)s * ny + y);
        int lo, hi;
        uint64_t nyc = 0, nzc = 0, nt = 0, ne = 0;
        const uint8_t *a = f0 + (size_t)y * nx, *cc = f1 + (size_t)y * nx;
        if (iso_span(nx, &r0[y], &r1[y], NULL, NULL, &lo, &hi)) {
            for (int x = lo; x <= hi; x++) {
                nzc += a[x] != cc[x];
            }
        }
        if (y + 1 < ny) {
            const uint8_t *b = a + nx, *d = cc + nx;
            if (iso_span(nx, &r0[y], &r0[y + 1], NULL, NULL, &lo, &hi)) {
                for (int x = lo; x <= hi; x++) {
                    nyc += a[x] != b[x];
                }
            }
            if (iso_span(nx, &r0[y], &r0[y + 1], &r1[y], &r1[y + 1], &lo, &hi)) {
                int prev = a[lo] | b[lo] << 2 | cc[lo] << 4 | d[lo] << 6;
                for (int x = lo; x < hi; x++) {
                    int nxt = a[x + 1] | b[x + 1] << 2 | cc[x + 1] << 4 | d[x + 1] << 6;
                    int cfg = prev | nxt << 1;
                    prev = nxt;
                    if (cfg == 0 || cfg == 255) {
                        continue;
                    }
                    const IsoEnt *en = &c->tab->ent[iso_cell_ent(c, cfg, x, y, s)];
                    nt += en->ntri;
                    ne += en->nextra;
                }
            }
        }
        vo[1] = nyc;
        vo[2] = nzc;
        vo[3] = ne;
        c->to[(size_t)s * ny + y] = nt;
    }
}

/* The last slice has no layer above: only its y-edges are counted here. */
static void
iso_count_top(IsoWork *w, int s, const uint8_t *f0, const IsoRow *r0)
{
    IsoCtx *c = w->c;
    int nx = c->n[0], ny = c->n[1];
    for (int y = 0; y < ny; y++) {
        uint64_t *vo = c->vo + 4 * ((size_t)s * ny + y);
        uint64_t nyc = 0;
        int lo, hi;
        if (y + 1 < ny && iso_span(nx, &r0[y], &r0[y + 1], NULL, NULL, &lo, &hi)) {
            const uint8_t *a = f0 + (size_t)y * nx, *b = a + nx;
            for (int x = lo; x <= hi; x++) {
                nyc += a[x] != b[x];
            }
        }
        vo[1] = nyc;
        vo[2] = 0;
        vo[3] = 0;
        c->to[(size_t)s * ny + y] = 0;
    }
}

static void
iso_store_rows(IsoCtx *c, int s, const uint8_t *f, const IsoRow *rw)
{
    int nx = c->n[0], ny = c->n[1];
    for (int y = 0; y < ny; y++) {
        c->rows[(size_t)s * ny + y] = rw[y];
        uint64_t nxc = 0;
        const uint8_t *a = f + (size_t)y * nx;
        for (int x = rw[y].xl; x <= rw[y].xr; x++) {
            nxc += a[x] != a[x + 1];
        }
        c->vo[4 * ((size_t)s * ny + y)] = nxc;
    }
}

static bool
iso_pass1(IsoWork *w, int k)
{
    IsoCtx *c = w->c;
    int z0 = c->slab_z[k], z1 = c->slab_z[k + 1], nz = c->n[2];
    iso_flags_slice(c, z0, w->fl[0], w->rw[0]);
    iso_store_rows(c, z0, w->fl[0], w->rw[0]);
    for (int s = z0; s < z1; s++) {
        iso_flags_slice(c, s + 1, w->fl[1], w->rw[1]);
        if (s + 1 < z1 || s + 1 == nz - 1) {
            iso_store_rows(c, s + 1, w->fl[1], w->rw[1]);
        }
        if (s + 1 == nz - 1) {
            iso_count_top(w, s + 1, w->fl[1], w->rw[1]);
        }
        iso_count_layer(w, s, w->fl[0], w->fl[1], w->rw[0], w->rw[1]);
        uint8_t *tf = w->fl[0];
        w->fl[0] = w->fl[1];
        w->fl[1] = tf;
        IsoRow *tr = w->rw[0];
        w->rw[0] = w->rw[1];
        w->rw[1] = tr;
        if (progress_step(c->pg, 1) || atomic_load(&c->stop)) {
            return false;
        }
    }
    return true;
}

/* ---- pass 2 ------------------------------------------------------------ */

/* Central-difference gradient (per grid step) at grid point (x, y, z),
 * one-sided at the volume's faces; neighbours outside the box are used. */
static void
iso_grad(const IsoCtx *c, int x, int y, int z, double g[3])
{
    long gi[3] = { x, y, z };
    long id[3];
    for (int a = 0; a < 3; a++) {
        id[a] = c->box0[a] + c->step * gi[a];
    }
    const float *base = c->d;
    size_t str[3] = { 1, (size_t)c->dim[0], (size_t)c->dim[0] * (size_t)c->dim[1] };
    size_t o = (size_t)id[0] + str[1] * (size_t)id[1] + str[2] * (size_t)id[2];
    for (int a = 0; a < 3; a++) {
        long lo = id[a] - c->step, hi = id[a] + c->step;
        lo = lo < 0 ? 0 : lo;
        hi = hi > c->dim[a] - 1 ? c->dim[a] - 1 : hi;
        if (hi == lo) {
            g[a] = 0;
            continue;
        }
        double fl = base[o - (size_t)(id[a] - lo) * str[a]];
        double fh = base[o + (size_t)(hi - id[a]) * str[a]];
        g[a] = (fh - fl) * (double)c->step / (double)(hi - lo);
    }
}

/* Writes vertex id at grid point p (grid coordinates) with grid gradient gr;
 * dir (grid) is the inside-to-outside direction used when gr vanishes. */
static void
iso_put(IsoCtx *c, uint32_t id, const double p[3], const double gr[3], const double dir[3])
{
    float *dp = c->out->pos + 3 * (size_t)id, *dn = c->out->nrm + 3 * (size_t)id;
    double n[3], len = 0;
    for (int i = 0; i < 3; i++) {
        dp[i] = (float)(c->M[i][0] * p[0] + c->M[i][1] * p[1] + c->M[i][2] * p[2] + c->M[i][3]);
        n[i] = -(c->N[i][0] * gr[0] + c->N[i][1] * gr[1] + c->N[i][2] * gr[2]);
        len += n[i] * n[i];
    }
    if (!(len > 1e-300) || !isfinite(len)) {
        len = 0;
        for (int i = 0; i < 3; i++) {
            n[i] = c->M[i][0] * dir[0] + c->M[i][1] * dir[1] + c->M[i][2] * dir[2];
            len += n[i] * n[i];
        }
    }
    len = len > 0 ? 1.0 / sqrt(len) : 0;
    for (int i = 0; i < 3; i++) {
        dn[i] = (float)(n[i] * len);
    }
}

/* The crossing on the edge from grid point (x,y,z) one step along axis a. */
static void
iso_edge_vertex(IsoCtx *c, uint32_t id, int x, int y, int z, int a)
{
    int q[3] = { x, y, z };
    int r[3] = { x, y, z };
    r[a]++;
    float f0 = c->d[iso_off(c, q[0], q[1], q[2])], f1 = c->d[iso_off(c, r[0], r[1], r[2])];
    double g0 = (double)f0 - c->level, g1 = (double)f1 - c->level;
    /* t from the lower end, computed from the inside end as everywhere */
    double t = f0 >= c->lf ? iso_cross_t(g0, g1) : 1.0 - iso_cross_t(g1, g0);
    double p[3] = { x, y, z }, ga[3], gb[3], gr[3], dir[3] = { 0, 0, 0 };
    p[a] += t;
    dir[a] = f0 >= c->lf ? 1.0 : -1.0;
    iso_grad(c, q[0], q[1], q[2], ga);
    iso_grad(c, r[0], r[1], r[2], gb);
    for (int i = 0; i < 3; i++) {
        gr[i] = ga[i] * (1 - t) + gb[i] * t;
    }
    iso_put(c, id, p, gr, dir);
}

/* x- and y-edge vertex ids of slice s (written when own). */
static void
iso_gen_slice(IsoWork *w, int s, uint32_t *xc, uint32_t *yc, bool own)
{
    IsoCtx *c = w->c;
    int nx = c->n[0], ny = c->n[1];
    float lf = c->lf;
    const IsoRow *rw = c->rows + (size_t)s * ny;
    for (int y = 0; y < ny; y++) {
        const uint64_t *vo = c->vo + 4 * ((size_t)s * ny + y);
        const float *a = c->d + iso_off(c, 0, y, s);
        size_t sx = c->sx;
        uint32_t id = (uint32_t)vo[0];
        for (int x = rw[y].xl; x <= rw[y].xr; x++) {
            if ((a[x * sx] >= lf) != (a[(x + 1) * sx] >= lf)) {
                xc[(size_t)y * nx + x] = id;
                if (own) {
                    iso_edge_vertex(c, id, x, y, s, 0);
                }
                id++;
            }
        }
        int lo, hi;
        if (y + 1 < ny && iso_span(nx, &rw[y], &rw[y + 1], NULL, NULL, &lo, &hi)) {
            const float *b = a + c->sy;
            id = (uint32_t)vo[1];
            for (int x = lo; x <= hi; x++) {
                if ((a[x * sx] >= lf) != (b[x * sx] >= lf)) {
                    yc[(size_t)y * nx + x] = id;
                    if (own) {
                        iso_edge_vertex(c, id, x, y, s, 1);
                    }
                    id++;
                }
            }
        }
    }
}

static void
iso_gen_z(IsoWork *w, int s)
{
    IsoCtx *c = w->c;
    int nx = c->n[0], ny = c->n[1];
    float lf = c->lf;
    const IsoRow *r0 = c->rows + (size_t)s * ny, *r1 = r0 + ny;
    for (int y = 0; y < ny; y++) {
        int lo, hi;
        if (!iso_span(nx, &r0[y], &r1[y], NULL, NULL, &lo, &hi)) {
            continue;
        }
        const float *a = c->d + iso_off(c, 0, y, s), *b = a + c->sz;
        size_t sx = c->sx;
        uint32_t id = (uint32_t)c->vo[4 * ((size_t)s * ny + y) + 2];
        for (int x = lo; x <= hi; x++) {
            if ((a[x * sx] >= lf) != (b[x * sx] >= lf)) {
                w->zc[(size_t)y * nx + x] = id;
                iso_edge_vertex(c, id, x, y, s, 2);
                id++;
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
    double gc[8][3], gr[3] = { 0, 0, 0 };
    for (int k = 0; k < 8; k++) {
        iso_grad(c, x + (k & 1), y + (k >> 1 & 1), z + (k >> 2 & 1), gc[k]);
        double wk = ((k & 1) ? loc[0] : 1 - loc[0]) * ((k >> 1 & 1) ? loc[1] : 1 - loc[1]) *
                    ((k >> 2 & 1) ? loc[2] : 1 - loc[2]);
        for (int i = 0; i < 3; i++) {
            gr[i] += wk * gc[k][i];
        }
    }
    double p[3] = { x + loc[0], y + loc[1], z + loc[2] };
    iso_put(c, id, p, gr, dir);
}

static void
iso_cells_layer(IsoWork *w, int s, uint32_t *const xc[2], uint32_t *const yc[2])
{
    IsoCtx *c = w->c;
    int nx = c->n[0], ny = c->n[1];
    float lf = c->lf;
    const IsoRow *r0 = c->rows + (size_t)s * ny, *r1 = r0 + ny;
    const IsoTables *tab = c->tab;
    uint32_t *tri = c->out->tri;
    size_t sx = c->sx;
    for (int y = 0; y + 1 < ny; y++) {
        int lo, hi;
        if (!iso_span(nx, &r0[y], &r0[y + 1], &r1[y], &r1[y + 1], &lo, &hi)) {
            continue;
        }
        const float *a = c->d + iso_off(c, 0, y, s), *b = a + c->sy;
        const float *cc = a + c->sz, *d = b + c->sz;
        uint8_t *col = w->col;
        for (int x = lo; x <= hi; x++) {
            size_t o = (size_t)x * sx;
            col[x] = (uint8_t)((a[o] >= lf) | (b[o] >= lf) << 2 | (cc[o] >= lf) << 4 |
                               (d[o] >= lf) << 6);
        }
        size_t yo = (size_t)y * nx, y1 = yo + nx;
        const uint32_t *P[12] = {
            xc[0] + yo, xc[0] + y1, xc[1] + yo, xc[1] + y1,
            yc[0] + yo, yc[0] + yo + 1, yc[1] + yo, yc[1] + yo + 1,
            w->zc + yo, w->zc + yo + 1, w->zc + y1, w->zc + y1 + 1,
        };
        size_t ti = c->to[(size_t)s * ny + y];
        uint32_t eid = (uint32_t)c->vo[4 * ((size_t)s * ny + y) + 3];
        for (int x = lo; x < hi; x++) {
            int cfg = col[x] | col[x + 1] << 1;
            if (cfg == 0 || cfg == 255) {
                continue;
            }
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
                for (int k = 0; k < en->nextra; k++) {
                    ids[12 + k] = eid;
                    iso_extra_vertex(c, eid++, x, y, s, g, tab->ext + 12 * (en->ext + k));
                }
            }
            const uint8_t *ts = tab->tri + 3 * (size_t)en->tri;
            for (int k = 0; k < en->ntri; k++, ts += 3) {
                uint32_t v0, v1, v2;
                v0 = ts[0] < 12 ? P[ts[0]][x] : ids[ts[0]];
                v1 = ts[1] < 12 ? P[ts[1]][x] : ids[ts[1]];
                v2 = ts[2] < 12 ? P[ts[2]][x] : ids[ts[2]];
                uint32_t *tp = tri + 3 * ti++;
                tp[0] = v0;
                tp[1] = c->flip ? v2 : v1;
                tp[2] = c->flip ? v1 : v2;
            }
        }
    }
}

static bool
iso_pass2(IsoWork *w, int k)
{
    IsoCtx *c = w->c;
    int z0 = c->slab_z[k], z1 = c->slab_z[k + 1], nz = c->n[2];
    uint32_t *xc[2] = { w->xc[0], w->xc[1] }, *yc[2] = { w->yc[0], w->yc[1] };
    iso_gen_slice(w, z0, xc[0], yc[0], true);
    for (int s = z0; s < z1; s++) {
        bool own = s + 1 < z1 || s + 1 == nz - 1;
        iso_gen_slice(w, s + 1, xc[1], yc[1], own);
        iso_gen_z(w, s);
        iso_cells_layer(w, s, xc, yc);
        uint32_t *t = xc[0];
        xc[0] = xc[1];
        xc[1] = t;
        t = yc[0];
        yc[0] = yc[1];
        yc[1] = t;
        if (progress_step(c->pg, 1) || atomic_load(&c->stop)) {
            return false;
        }
    }
    return true;
}

static void *
iso_thread(void *arg)
{
    IsoWork *w = arg;
    IsoCtx *c = w->c;
    for (;;) {
        int k = atomic_fetch_add(&c->next, 1);
        if (k >= c->nslab || atomic_load(&c->stop)) {
            break;
        }
        bool ok = c->pass == 1 ? iso_pass1(w, k) : iso_pass2(w, k);
        if (!ok) {
            atomic_store(&c->stop, true);
            break;
        }
    }
    return NULL;
}

/* Runs the current pass on nt workers (the caller is one of them). */
static void
iso_run(IsoCtx *c, IsoWork *w, int nt)
{
    atomic_store(&c->next, 0);
    pthread_t th[256];
    int started = 0;
    for (int i = 1; i < nt; i++) {
        if (pthread_create(&th[started], NULL, iso_thread, &w[i]) == 0) {
            started++;
        }
    }
    iso_thread(&w[0]);
    for (int i = 0; i < started; i++) {
        pthread_join(th[i], NULL);
    }
}

static void
iso_work_free(IsoWork *w, int nt)
{
    for (int i = 0; w && i < nt; i++) {
        alloc_free(w[i].fl[0]);
        alloc_free(w[i].fl[1]);
        alloc_free(w[i].rw[0]);
        alloc_free(w[i].rw[1]);
        alloc_free(w[i].xc[0]);
        alloc_free(w[i].xc[1]);
        alloc_free(w[i].yc[0]);
        alloc_free(w[i].yc[1]);
        alloc_free(w[i].zc);
        alloc_free(w[i].col);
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
    c->off0 = (size_t)c->box0[0] + v->dim[0] * ((size_t)c->box0[1] + v->dim[1] * (size_t)c->box0[2]);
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
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    int nt = o->threads > 0 ? o->threads : (int)(ncpu > 0 ? ncpu : 1);
    nt = nt > 256 ? 256 : nt;
    nt = nt > nl ? nl : nt;
    c.nslab = nt == 1 ? 1 : (4 * nt < nl ? 4 * nt : nl);
    if (pg) {
        /* the job owns done and cancel; an early cancel is kept */
        atomic_store(&pg->total, 2UL * (unsigned long)nl);
    }

    size_t nrow = (size_t)ny * nz, slice = (size_t)nx * ny;
    IsoWork *w = NULL;
    c.rows = alloc_array(nrow, sizeof *c.rows, "isosurface rows", e);
    c.vo = c.rows ? alloc_zero(4 * nrow, sizeof *c.vo, "isosurface rows", e) : NULL;
    c.to = c.vo ? alloc_zero(nrow, sizeof *c.to, "isosurface rows", e) : NULL;
    c.slab_z = c.to ? alloc_array((size_t)c.nslab + 1, sizeof *c.slab_z, "slabs", e) : NULL;
    w = c.slab_z ? alloc_zero((size_t)nt, sizeof *w, "isosurface workers", e) : NULL;
    rc = w ? ERR_OK : ERR_NOMEM;
    for (int i = 0; !rc && i < nt; i++) {
        w[i].c = &c;
        if (!(w[i].fl[0] = alloc_array(slice, 1, "isosurface flags", e)) ||
            !(w[i].fl[1] = alloc_array(slice, 1, "isosurface flags", e)) ||
            !(w[i].rw[0] = alloc_array((size_t)ny, sizeof(IsoRow), "isosurface rows", e)) ||
            !(w[i].rw[1] = alloc_array((size_t)ny, sizeof(IsoRow), "isosurface rows", e))) {
            rc = ERR_NOMEM;
        }
    }
    if (rc) {
        goto done;
    }
    for (int k = 0; k <= c.nslab; k++) {
        c.slab_z[k] = (int)((long)nl * k / c.nslab);
    }
    c.pass = 1;
    iso_run(&c, w, nt);
    if (atomic_load(&c.stop)) {
        rc = err_set(e, ERR_CANCELLED, "isosurface cancelled");
        goto done;
    }
    /* exclusive prefix sums: vertex ids row by row (x, y, z, extra), triangles */
    uint64_t nv = 0, ntr = 0;
    for (size_t r = 0; r < nrow; r++) {
        for (int g = 0; g < 4; g++) {
            uint64_t n = c.vo[4 * r + g];
            c.vo[4 * r + g] = nv;
            nv += n;
        }
        uint64_t n = c.to[r];
        c.to[r] = ntr;
        ntr += n;
    }
    if (nv > UINT32_MAX) {
        rc = err_set(e, ERR_RANGE, "isosurface has %llu vertices; at most 2^32 - 1 fit",
                     (unsigned long long)nv);
        goto done;
    }
    for (int i = 0; i < nt; i++) {
        alloc_free(w[i].fl[0]);
        alloc_free(w[i].fl[1]);
        w[i].fl[0] = w[i].fl[1] = NULL;
    }
    if (nv == 0) {
        progress_step(pg, (unsigned long)nl);
        goto done;
    }
    for (int i = 0; !rc && i < nt; i++) {
        if (!(w[i].xc[0] = alloc_array(slice, 4, "isosurface edge cache", e)) ||
            !(w[i].xc[1] = alloc_array(slice, 4, "isosurface edge cache", e)) ||
            !(w[i].yc[0] = alloc_array(slice, 4, "isosurface edge cache", e)) ||
            !(w[i].yc[1] = alloc_array(slice, 4, "isosurface edge cache", e)) ||
            !(w[i].zc = alloc_array(slice, 4, "isosurface edge cache", e)) ||
            !(w[i].col = alloc_array((size_t)nx, 1, "isosurface edge cache", e))) {
            rc = ERR_NOMEM;
        }
    }
    if (!rc && (!(out->pos = alloc_array((size_t)nv, 3 * sizeof(float), "mesh vertices", e)) ||
                !(out->nrm = alloc_array((size_t)nv, 3 * sizeof(float), "mesh normals", e)) ||
                !(out->tri = alloc_array((size_t)ntr, 3 * sizeof(uint32_t), "mesh triangles",
                                         e)))) {
        rc = ERR_NOMEM;
    }
    if (rc) {
        mesh_done(out);
        goto done;
    }
    out->cap_vert = out->n_vert = (size_t)nv;
    out->cap_tri = out->n_tri = (size_t)ntr;
    c.pass = 2;
    iso_run(&c, w, nt);
    if (atomic_load(&c.stop)) {
        mesh_done(out);
        rc = err_set(e, ERR_CANCELLED, "isosurface cancelled");
    }
done:
    iso_work_free(w, nt);
    alloc_free(c.rows);
    alloc_free(c.vo);
    alloc_free(c.to);
    alloc_free(c.slab_z);
    return rc;
}
