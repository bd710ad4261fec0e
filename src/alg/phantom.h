/* phantom.h - synthetic volumes with exact answers, for tests and benchmarks.
 *
 * Layer: alg.  All phantoms are float32 cubes of n^3 voxels of `spacing` mm,
 * centred on the patient origin with RAS axes (ijk_to_ras = spacing * (i -
 * (n-1)/2) ...), so their geometry is known exactly:
 *   sphere       f = R - |p|            R = 0.35 n s; level 0: area 4 pi R^2,
 *                                       volume 4/3 pi R^3
 *   torus        f = r - dist(p, ring)  ring radius R = 0.28 n s around z,
 *                                       tube r = 0.1 n s; area 4 pi^2 R r,
 *                                       volume 2 pi^2 R r^2
 *   shepp-logan  the 3-D Shepp-Logan head (Kak & Slaney ellipsoids, Toft's
 *                higher-contrast intensities), nose (+y) anterior, top +z
 *   ramp         f = x + 2 y + 3 z (mm): tests of orientation and sampling
 * f is a signed distance (positive inside) for sphere and torus, so
 * surfaces at level L are the same shape shrunk by L mm.
 */
#ifndef ANAMICA_PHANTOM_H
#define ANAMICA_PHANTOM_H

#include "../core/err.h"
#include "../core/vol.h"

typedef enum {
    PHANTOM_SPHERE,
    PHANTOM_TORUS,
    PHANTOM_SHEPP_LOGAN,
    PHANTOM_RAMP,
    PHANTOM_COUNT
} PhantomKind;

typedef struct PhantomInfo {
    double level;       /* the isovalue the exact answers refer to */
    double area_mm2;    /* exact surface area at `level` (0 when not defined) */
    double volume_mm3;  /* exact enclosed volume at `level` */
    double radius_mm[2];/* sphere: R; torus: R, r */
} PhantomInfo;

const char *phantom_name(PhantomKind k);
PhantomKind phantom_from_name(const char *name);  /* PHANTOM_COUNT if unknown */

/* n in 2..1024, spacing > 0.  info may be NULL. */
int phantom_make(Vol **out, PhantomKind k, int n, double spacing, PhantomInfo *info, Err *e);

/* The exact field value at patient point p (mm) for a phantom of size n. */
double phantom_eval(PhantomKind k, int n, double spacing, const double p[3]);

#endif
