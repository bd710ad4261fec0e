/* probe.h - reading values off a 2-D image: a pixel and its gradient, and
 * the intensity profile along a line segment.
 *
 * Layer: alg.  Pixel (x, y) has its centre at coordinates (x, y); x runs
 * right, y down.  Distances and gradients are in mm when both pixel
 * spacings are known (> 0), else in pixels (`mm` says which).  Grey images.
 */
#ifndef ANAMICA_PROBE_H
#define ANAMICA_PROBE_H

#include <stdbool.h>

#include "../core/err.h"
#include "../core/img.h"

typedef struct ProbePoint {
    double value;
    double gx, gy;      /* d value / dx, d value / dy (central differences,
                           one-sided at the edges, 0 across a 1-pixel side) */
    double mag;         /* sqrt(gx^2 + gy^2) */
    double angle_deg;   /* direction of steepest rise, counterclockwise from
                           +x as displayed (y up): atan2(-gy, gx), -180..180 */
    bool mm;            /* gradient per mm (else per pixel) */
    bool has_pos;
    double ras[3];      /* patient position of the pixel when has_pos */
} ProbePoint;

/* ERR_RANGE when (x, y) is outside the image. */
int probe_point(ProbePoint *out, const Img *im, int x, int y, Err *e);

/* Bilinear value at (x, y) (pixel-centre coordinates); NaN outside
 * [0, w-1] x [0, h-1] or when a neighbour used is NaN. */
double probe_bilinear(const Img *im, double x, double y);

typedef struct ProbeProfile {
    int n;
    double *t;          /* distance from the start (mm or pixels) */
    double *x, *y;      /* sample positions (pixels) */
    double *v;          /* values; NaN outside the image */
    double length;      /* of the segment, same unit as t */
    bool mm;
} ProbeProfile;

/* n samples evenly from (x0, y0) to (x1, y1), both ends included; n == 0
 * picks one sample per pixel of length (+1), at least 2.  A segment of zero
 * length gives n samples at one point.  n must be 0 or 2 .. PROBE_SAMPLES_MAX
 * (1 is allowed for a zero-length segment only). */
#define PROBE_SAMPLES_MAX 1000000
int probe_profile(ProbeProfile *out, const Img *im, double x0, double y0, double x1,
                  double y1, int n, Err *e);
void probe_profile_free(ProbeProfile *p);

#endif
