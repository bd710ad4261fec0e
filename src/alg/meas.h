/* meas.h - volumetrics: spline areas, stacked-contour volumes, lofted
 * surfaces, voxel-count volumes, distances and angles.
 *
 * Layer: alg.  Formulas (doc/volumetrics.md has the derivations and the
 * accuracy tables):
 *   area      the closed interpolating cubic B-spline through the points
 *             (bspline.h), Green's formula A = 1/2 sum_i int_0^1 (x y' - y x') dt
 *             integrated exactly per piece: with x = sum_j a_j t^j and
 *             y = sum_k b_k t^k, int_0^1 (x y' - y x') dt = sum_{j+k>0}
 *             a_j b_k (k - j) / (j + k).  Pixel units, then mm^2 = px^2 * sx * sy
 *             (the fit is linear, so scaling the points scales the area exactly).
 *             A curve that crosses itself is refused (ERR_RANGE, naming the pieces).
 *   volume    contours on consecutive slices, each the cross-section of a slab of
 *             thickness T centred on its plane, planes d = T + G apart (G = gap):
 *                 V = d * sum_{i=0}^{n-2} (A_i + A_{i+1}) / 2  +  T/2 * (A_0 + A_{n-1})
 *             i.e. the trapezoidal rule between the outer planes plus half a slab
 *             beyond each of them, so a prism (cylinder) is exact and one contour
 *             gives A * T.
 *   loft      each contour resampled to the same number of points at equal arc
 *             length, the start of each ring the cyclic shift closest (least squares)
 *             to the previous ring, quads split in two triangles, the end rings
 *             repeated T/2 beyond the outer planes and capped by a fan around their
 *             centroid: a closed, oriented, genus-0 mesh (outward triangles).
 *   voxels    count of voxels with lo <= value <= hi times |det| of the voxel axes.
 *   distance  |p - q| in patient mm; angle at A between B and C in degrees.
 */
#ifndef ANAMICA_MEAS_H
#define ANAMICA_MEAS_H

#include <stdbool.h>
#include <stddef.h>

#include "../core/err.h"
#include "../core/mesh.h"
#include "../core/vol.h"
#include "bspline.h"

#define MEAS_MAX_CONTOURS 4096
#define MEAS_LOFT_MAX_RING 4096

/* The signed exact area of a fitted spline (pixel units; positive for a loop
 * that is clockwise on screen with y down). */
double meas_spline_area_signed(const BSpline *s);

/* Area of the closed B-spline through the n points xy[2n] (pixels): *px2 in
 * square pixels, *mm2 = *px2 * sx * sy (sx, sy the pixel spacing; pass 1, 1
 * when unknown).  Either output may be NULL.  Errors: ERR_RANGE for fewer
 * than 3 distinct points, collinear points, or a self-intersecting curve. */
int meas_area(double *px2, double *mm2, const double *xy, int n, double sx, double sy, Err *e);

/* One contour of a stack: the points in the slice's pixel coordinates. */
typedef struct MeasContour {
    int slice;            /* index along the stack axis */
    const double *xy;     /* 2n: x0, y0, x1, y1, ... */
    int n;
} MeasContour;

typedef struct MeasStack {
    const MeasContour *c; /* n_c contours, any order; sorted by slice inside */
    int n_c;
    double sx, sy;        /* in-plane pixel spacing (mm) */
    double thickness;     /* T (mm, > 0) */
    double gap;           /* G (mm, >= 0) */
} MeasStack;

typedef struct MeasVolume {
    double volume_mm3;
    int n_slices, first_slice, last_slice;
    double *area_mm2;     /* owned (alloc_array): n_slices areas, first .. last */
} MeasVolume;

/* Trapezoidal volume.  Contours must be on consecutive slices with one
 * contour per slice: a missing or repeated slice is ERR_RANGE naming it. */
int meas_stack_volume(MeasVolume *out, const MeasStack *st, Err *e);
void meas_volume_free(MeasVolume *v);

/* Maps a slice point (x, y) on slice z (fractional) to a mesh vertex. */
typedef void (*MeasMapFn)(void *ctx, double x, double y, double z, float out[3]);

/* Lofts the stack (checked as meas_stack_volume) into *out (an inited, empty
 * mesh).  ring = points per contour (3..MEAS_LOFT_MAX_RING; 0 = automatic:
 * enough for 0.5 px spacing, at least 32).  map: NULL = (x sx, y sy, z d)
 * in mm; else its output (e.g. patient RAS); triangles are flipped when the
 * map mirrors, so they always face outward. */
int meas_loft(Mesh *out, const MeasStack *st, int ring, MeasMapFn map, void *ctx, Err *e);

/* Voxels with lo <= value <= hi (NaN never counts): *count and *mm3. */
int meas_voxel_volume(size_t *count, double *mm3, const Vol *v, double lo, double hi, Err *e);

/* Patient positions of voxel indices (fractional allowed). */
double meas_distance(const double a[3], const double b[3]);
/* The angle at `at` between the rays to a and b, degrees in [0, 180];
 * ERR_RANGE when a or b coincides with `at`. */
int meas_angle(double *deg, const double at[3], const double a[3], const double b[3], Err *e);

#endif
