/* csection.h - curved sections: a spline on a slice swept through the volume.
 *
 * Layer: alg.  Points picked on an orthogonal slice image (pixel coords x, y
 * of that Img, which must have has_pos) become patient points P_i in the
 * slice's plane.  An OPEN interpolating cubic spline runs through them (a
 * dental arch or a spine has two ends; bspline.h is closed, for ROIs):
 * per coordinate, a natural cubic spline (second derivative 0 at both ends)
 * in the chord-length parameter t_i = t_{i-1} + |P_i - P_{i-1}| (mm), so the
 * curve is C2, passes through every point and does not overshoot on
 * unevenly spaced points as a uniform parameter does.  Two points give the
 * straight segment.
 *
 * The curve is swept along the slice normal w, oriented toward R, A or S
 * (its dominant component positive), through depths d in [dmin, dmax] mm
 * from the slice plane: the whole volume box along w by default, else
 * [-depth/2, depth/2].  The flattened image: column x at arc length
 * s = x * spacing along the curve (measured on the spline itself, 64 chords
 * a piece refined by evaluating the spline at the interpolated parameter),
 * row y at depth d = dmax - y * spacing (R/A/S side at the top); trilinear
 * samples, NaN outside the volume.  pos keeps every pixel's patient point,
 * so a picked pixel maps back; the Img itself has has_pos false (the
 * surface is not a plane).
 *
 * Decided cases: fewer than 2 points, or fewer than 2 distinct ones after
 * consecutive repeats are dropped: ERR_RANGE.  Non-finite points: ERR_RANGE.
 * Points outside the slice image are allowed (samples there are NaN: the
 * sweep left the volume).  A curve that folds back on itself (A, B, A) or
 * loops is a valid spline: the flattened image is defined and shows the
 * same tissue twice; csection_folds tells when the curve's direction turns
 * by more than 120 degrees within one piece's worth of arc (a cusp or a
 * fold back).
 * spacing <= 0 (0 = finest voxel spacing), depth < 0: ERR_RANGE.
 */
#ifndef ANAMICA_CSECTION_H
#define ANAMICA_CSECTION_H

#include <stdbool.h>

#include "../core/err.h"
#include "../core/img.h"
#include "../core/mesh.h"
#include "../core/progress.h"
#include "../core/vol.h"

#define CSECTION_MAX_POINTS 4096

typedef struct CSectOpts {
    double spacing;   /* mm per pixel (both directions); 0 = finest voxel spacing */
    double depth;     /* mm swept, centred on the slice; 0 = the whole volume */
} CSectOpts;

typedef struct CSection {
    Img *img;           /* flattened: x = arc length, y = depth */
    float *pos;         /* 3 floats a pixel: patient mm of pixel (x, y) */
    int n_points;       /* distinct points the spline interpolates */
    double *pt;         /* 3 * n_points: those points, mm */
    double *knot;       /* n_points: chord-length parameter of each */
    double *m2;         /* 3 * n_points: second derivatives (natural spline) */
    double length_mm;   /* arc length of the curve */
    double dmin, dmax;  /* depth range, mm */
    double w[3];        /* unit sweep direction */
} CSection;

void csection_opts_default(CSectOpts *o);

/* xy: n points (x0, y0, x1, y1, ...) in pixel coords of `slice`. */
int csection_extract(CSection **out, Vol *v, const Img *slice, const double *xy, int n,
                     const CSectOpts *o, Progress *pg, Err *e);
void csection_free(CSection *cs);

/* The curve at parameter t (0 .. knot[n-1], clamped), patient mm. */
void csection_curve_at(const CSection *cs, double t, double p[3]);

/* True when the curve folds back (see above). */
bool csection_folds(const CSection *cs);

/* The curved surface as a grid mesh (every step-th pixel) with one value a
 * vertex for texturing (section_grid_mesh). */
int csection_mesh(Mesh *out, float **val, const CSection *cs, int step, Err *e);

#endif
