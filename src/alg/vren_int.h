/* vren_int.h - what vren.c (setup, bricks, the general ray loop) and
 * vren_fast.c (the ray loops of the common case, the first-hit maps) share.
 * Not part of the alg interface: include vren.h instead. */
#ifndef ANAMICA_VREN_INT_H
#define ANAMICA_VREN_INT_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stddef.h>

#include "../core/mat.h"
#include "vren.h"

#define VREN_THREADS_MAX 256
/* Specular table: pow(x, shininess) at x = i / VREN_SPEC_N, linear between. */
#define VREN_SPEC_N 1024
/* The perspective first-hit map keeps one ray interval per FH_CELL x FH_CELL
 * pixels. */
#define VREN_FH_CELL 4

/* One brick grid: bricks of bs^3 cells (cell i0 in brick i0 / bs per axis). */
typedef struct VrenLevel {
    int bs, shift;         /* bs = 1 << shift */
    int nb[3];
    float *mn, *mx;        /* nb[0]*nb[1]*nb[2] each: the values the cells' samples and
                            * gradient stencils read */
    float *gx;             /* largest |gradient| (units per mm) the brick's samples can have */
} VrenLevel;

/* lv[0]: 4^3 cells (surface, transparent: a ray walks close to what shows);
 * lv[1]: 8^3 (mip: fewer, larger jumps), each the union of 8 of lv[0]. */
struct VrenBricks {
    VrenLevel lv[2];
    float *cmax;           /* NULL or per cell (at its lowest corner): the largest of its
                            * 8 corner values (mip skips a sample that cannot beat
                            * the ray's maximum with one load, not 8) */
    float *grad;           /* NULL or 4 per voxel: the value and its central differences
                            * in patient units (a sample reads 8 records, not 40 values) */
};

typedef struct VCut {
    double t0, t1;
    int axis, side;        /* the face the ray leaves by (for the wall normal) */
    int idx;               /* which cut */
} VCut;

typedef struct VCtx {
    const VrenOpts *o;
    const Tf *tf;
    Vol *v;
    const float *vals;
    int n[3];
    size_t sy, sz;
    Camera cam;
    Mat4 to_ijk;           /* patient mm -> index */
    double gm[3][3];       /* index gradient -> patient gradient (M^-T) */
    double hull[2][3];     /* index box holding every active brick (not mip) */
    bool none;             /* no brick active: every ray gives the background */
    int nq;                /* tissues that can show: surface (value, width) or */
    double qa[TF_TISSUES_MAX], qb[TF_TISSUES_MAX];  /* transparent (lo, hi) */
    double step, ratio;    /* mm; step / step0 */
    double nmax;           /* most samples a ray takes: the footprint's diagonal / step + 4 */
    double tspan;          /* nmax * step: the longest ray interval (mm) */
    int walk_max;          /* most bricks a ray's walk visits: nb[0] + nb[1] + nb[2] + 3 */
    double light[3];
    double wall_min;       /* lowest value of an opaque tissue */
    const VrenBricks *br;
    const VrenLevel *lv;   /* the grid this frame walks */
    uint8_t *active;       /* per brick (not mip) */
    float *bgmax;          /* per brick: gradient magnitude bound */
    Img *img, *depth;
    int nbands, band_rows, ntx;   /* tiles: count, side (pixels), per row */
    atomic_int next;
    atomic_bool stop;
    Progress *pg;
    /* the fast loops (vren_fast.c) */
    int fast;              /* 0: vren_ray; VREN_FAST_COMPOSITE or VREN_FAST_MIP */
    float *fh;             /* NULL or the first-hit map: per cell (t0, t1), the part
                            * of every ray through the cell that can meet an active
                            * brick */
    int fhw, fhh;          /* its cells per row, rows */
    float *fp;             /* NULL or the front map: per pixel, a lower bound of where
                            * the ray meets the first active brick (orthographic) */
    double pa[3][4];       /* orthographic: screen x, y and depth, affine in the index */
    int inner_hi[3];       /* bricks 1 .. inner_hi on an axis need no clamping there */
    float qop[TF_TISSUES_MAX], qrgb[TF_TISSUES_MAX][3];  /* surface: the tissues of qa */
    float fqa[TF_TISSUES_MAX], fqw[TF_TISSUES_MAX];      /* their values, 1 / widths */
    float igref, igmax;    /* transparent: 1 / grad_ref, 1 / grad_max (0: none) */
    float tv[TF_TISSUES_MAX], top[TF_TISSUES_MAX];       /* transparent: all tissues */
    float spec[VREN_SPEC_N + 2];
    double ro[3], rx[3], ry[3], rd[3];  /* orthographic: index-space ray origin at
                                         * pixel point (0, 0), per +1 in x and y;
                                         * direction */
} VCtx;

enum { VREN_FAST_NONE = 0, VREN_FAST_COMPOSITE, VREN_FAST_MIP };

/* The ray parameter interval of (oi + t di) inside c->hull (index space);
 * false when the ray misses it. */
bool vren_clip(const VCtx *c, const double oi[3], const double di[3], double *t0, double *t1);

/* Per frame: which loop the rays take (c->fast), the tables they use, and
 * the first-hit map.  ERR_NOMEM only (then c->fast is 0 and rays take the
 * general loop). */
int vren_fast_setup(VCtx *c, Err *e);
void vren_fast_free(VCtx *c);

/* One ray of the fast loops: the same outputs as vren_ray. */
void vren_ray_composite(const VCtx *c, double px, double py, float *pix, float *dep);
void vren_ray_mip(const VCtx *c, double px, double py, float *pix, float *dep);

#endif
