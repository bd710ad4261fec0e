/* section.h - planar (oblique) sections of a volume by trilinear interpolation.
 *
 * Layer: alg.  A plane is a point p and a unit normal n, both in patient
 * RAS+ mm, plus the in-plane unit axes u (image x) and v (image y, down).
 * The axes follow the orthogonal-slice conventions (oslice.h, radiological)
 * so that an axis-aligned plane gives oslice's picture pixel for pixel:
 *   the dominant component of n picks the family (x: sagittal, y: coronal,
 *   z: axial); "up" on screen is A for axial, S for the others; v is minus
 *   that up direction projected into the plane; u = +-(v x n), the sign that
 *   keeps u nearest the family's screen-right direction (L for axial and
 *   coronal, P for sagittal).  The picture depends on the plane, not on the
 *   sign of n.
 *
 * The 1993 sliders (section_plane_angles): A1, A2 are the template's
 * orientation, exactly a View's azimuth and elevation (view.h: az 0, el 0
 * the eye anterior looking at the face; el 90 from above).  B1, B2 orient the
 * cutting plane in that template (screen) frame: the plane's normal is the
 * camera-space direction (sin B1 cos B2, sin B2, cos B1 cos B2) (x screen
 * right, y screen up, z toward the viewer), i.e. B1 is the normal's azimuth
 * about the screen's up axis and B2 its elevation toward screen up.  B1 = B2
 * = 0 puts the plane parallel to the screen: with A1 = A2 = 0 that is a
 * coronal plane, with A2 = 90 an axial one.
 *
 * Sampling: the volume's domain is the box of its voxel centres (index 0 ..
 * n-1 along each axis), the box on which trilinear interpolation is
 * defined.  The plane meets that box in a convex polygon (3..6 corners;
 * fewer when it only grazes an edge or a corner); the image covers the
 * bounding rectangle of the polygon in (u, v), pixel centres on a square
 * grid of `spacing` mm starting exactly at the rectangle's (u_min, v_min)
 * corner, so a plane through voxel centres samples the voxel centres.
 * Samples outside the box are NaN (a tolerance of 1e-6 voxel absorbs
 * rounding at the faces).  With a requested size WxH the grid is centred on
 * the rectangle's centre instead (spacing: as given, or the smallest that
 * fits the rectangle into WxH).
 *
 * Decided cases: a normal of zero length or not finite, a spacing <= 0 or not
 * finite: ERR_RANGE.  A plane that misses the box: ERR_RANGE naming the
 * distance.  A plane lying in a face: the face (a full image).  A plane that
 * only touches an edge: a one-pixel-wide image along the edge; one that
 * touches a corner: a 1x1 image.  More than SECTION_PIXELS_MAX pixels:
 * ERR_RANGE (ask for a coarser spacing).
 * Threads: rows are shared 8 at a time by par_run's threads (0 = all cores).
 */
#ifndef ANAMICA_SECTION_H
#define ANAMICA_SECTION_H

#include <stdbool.h>

#include "../core/err.h"
#include "../core/img.h"
#include "../core/mesh.h"
#include "../core/progress.h"
#include "../core/vol.h"

#define SECTION_PIXELS_MAX (1L << 26)

typedef struct SectPlane {
    double p[3];   /* a point on the plane, mm */
    double n[3];   /* unit normal */
    double u[3];   /* unit: image x */
    double v[3];   /* unit: image y (down) */
} SectPlane;

typedef struct SectOpts {
    double spacing;   /* mm per pixel; 0 = the finest voxel spacing */
    int w, h;         /* 0, 0 = cover the intersection; else exactly WxH, centred */
    int threads;      /* 0 = all cores */
} SectOpts;

/* What the plane cuts: the polygon of its intersection with the box of voxel
 * centres, in order around it, mm; and its (u, v) bounding rectangle. */
typedef struct SectInfo {
    int n_corners;            /* 0..6 (see above); 0 when the plane misses */
    double corner[6][3];
    double umin, umax, vmin, vmax;  /* mm along u, v from the plane point p */
    double dist_mm;           /* 0 when it meets; else the distance to the box */
} SectInfo;

void section_opts_default(SectOpts *o);

/* Plane through p with normal n (any length > 0); axes as above. */
int section_plane_normal(SectPlane *pl, const double p[3], const double n[3], Err *e);

/* Plane through p from the 1993 angles in degrees (see above). */
int section_plane_angles(SectPlane *pl, const double p[3], double a1, double a2, double b1,
                         double b2, Err *e);

/* The polygon of intersection (no sampling); ERR_RANGE when it misses. */
int section_intersect(SectInfo *info, const Vol *v, const SectPlane *pl, Err *e);

/* The section as a float image (nc 1, scaled values, NaN outside) with
 * spacing, has_pos (pixel (x, y) at org + x ux + y uy) and edge letters.
 * info may be NULL. */
int section_extract(Img **out, Vol *v, const SectPlane *pl, const SectOpts *o, SectInfo *info,
                    Progress *pg, Err *e);

/* Trilinear value at patient point p (mm); NaN outside the box of voxel
 * centres.  f = vol_values(v). */
double section_sample(const Vol *v, const float *f, const double p[3]);

/* The same at a fractional voxel index (i, j, k); NaN outside 0..n-1. */
double section_sample_index(const Vol *v, const float *f, const double ijk[3]);

/* A grid mesh of an image: one vertex per pixel (every step-th pixel, the
 * last row and column always kept) at pos[3 * (y * w + x)] when pos is given,
 * else at the image's org + x ux + y uy (has_pos needed); two triangles per
 * grid cell whose four samples are all finite.  *val (alloc_array, one per
 * vertex) gets the samples, for texturing.  out inited by the caller. */
int section_grid_mesh(Mesh *out, float **val, const Img *im, const float *pos, int step,
                      Err *e);

/* Per-vertex colours (3 per vertex, 0..255) from values windowed lo..hi;
 * NaN values get PIX_OUTSIDE_RGB.  *rgb from alloc_array. */
int section_val_rgb(float **rgb, const float *val, size_t n, double lo, double hi, Err *e);

#endif
