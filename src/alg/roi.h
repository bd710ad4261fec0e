/* roi.h - regions of interest on a 2-D image: masks, keep inside/outside, crop.
 *
 * Layer: alg.  Coordinates are pixels of the image as displayed: x to the
 * right, y down, and the integer coordinates (x, y) are the CENTRE of pixel
 * column x, row y (so pixel 0,0 is centred at 0,0 and covers -0.5..0.5).
 * A pixel belongs to the ROI when its centre does:
 *   rectangle X0,Y0,X1,Y1  X0 <= x <= X1 and Y0 <= y <= Y1 (corners in any
 *                          order, both edges included: 0,0,3,1 is 4x2 pixels);
 *   circle X,Y,R           (x - X)^2 + (y - Y)^2 <= R^2, R > 0;
 *   polygon                the even-odd rule, with the top-left fill
 *                          convention for centres exactly on an edge (in on
 *                          a left or top edge, out on a right or bottom edge),
 *                          so polygons that tile the plane cover each pixel
 *                          once: the square 0,0;4,0;4,4;0,4 holds 4x4 pixels.
 *                          A self-intersecting polygon is accepted and filled
 *                          by the even-odd rule (a pentagram's centre is
 *                          outside); roi_self_intersects reports it;
 *   closed B-spline        the interpolating cubic B-spline through the
 *                          points (bspline.h), sampled to a polygon with at
 *                          most 0.25 px between samples, then as a polygon.
 *                          A B-spline that crosses itself is an error: it is
 *                          the curve whose area anamica measures, which needs
 *                          a simple (non-self-intersecting) closed curve.
 * Polygons and B-splines need 3 distinct points (consecutive repeats and a
 * closing copy of the first point are dropped) not all on one line.
 * Kept pixels keep their values; the others become NaN ("no data": shown in
 * the outside colour, skipped by histograms and statistics).  An ROI with no
 * pixel centre inside the image (e.g. a circle outside it) is an error.
 * Crop: to the bounding box of the ROI's pixels (clipped to the image), in
 * both modes, so --outside --crop shows the ROI's box with its inside NaN.
 */
#ifndef ANAMICA_ROI_H
#define ANAMICA_ROI_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "../core/err.h"
#include "../core/img.h"
#include "bspline.h"

typedef enum { ROI_RECT, ROI_POLY, ROI_CIRCLE, ROI_BSPLINE, ROI_KIND_COUNT } RoiKind;

#define ROI_MAX_POINTS 65536

typedef struct Roi {
    RoiKind kind;
    double v[4];        /* rect: x0, y0, x1, y1 (x0 <= x1, y0 <= y1); circle: x, y, r */
    double *poly;       /* polygon / sampled B-spline outline: 2 * n_poly (owned) */
    int n_poly;
    BSpline *spline;    /* ROI_BSPLINE only (owned) */
} Roi;

const char *roi_kind_name(RoiKind k);

/* Builds an ROI.  rect: v = 4 numbers, n ignored; circle: v = 3 numbers;
 * polygon and B-spline: v = 2n coordinates.  Errors: ERR_RANGE. */
int roi_new(Roi **out, RoiKind kind, const double *v, int n, Err *e);
void roi_free(Roi *r);

/* Parses the text form and builds the ROI: rect "X0,Y0,X1,Y1", circle
 * "X,Y,R", polygon and B-spline "X,Y;X,Y;..." (spaces allowed). */
int roi_parse(Roi **out, RoiKind kind, const char *spec, Err *e);

/* True when a polygon ROI's outline crosses itself (always false for the
 * other kinds: rectangles and circles are simple, B-splines are checked by
 * roi_new). */
bool roi_self_intersects(const Roi *r);

/* w*h mask (1 = inside, row-major, alloc_array'd) and the number of pixels in it. */
int roi_mask(uint8_t **mask, size_t *count, const Roi *r, int w, int h, Err *e);

/* Keeps the pixels inside (outside == false) or outside the ROI, the rest
 * NaN; with crop, to the bounding box of the ROI's pixels (position and
 * spacing follow, so the result still maps back into the volume).
 * *box (may be NULL) gets x0, y0, x1, y1 of that box (inclusive). */
int roi_apply(Img **out, const Img *in, const Roi *r, bool outside, bool crop, int box[4],
              size_t *count, Err *e);

#endif
