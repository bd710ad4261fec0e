/* bspline.h - closed uniform cubic B-spline that interpolates given points.
 *
 * Layer: alg.  Given points P_0 .. P_{n-1} (a closed loop, in any 2-D
 * coordinates: anamica uses image pixels, x right, y down), the control
 * points C_i solve the cyclic tridiagonal ("1-4-1") system
 *     C_{i-1} + 4 C_i + C_{i+1} = 6 P_i      (indices mod n)
 * so that the curve passes through every P_i.  Piece i runs from P_i (t = 0)
 * to P_{i+1} (t = 1):
 *     S_i(t) = a_i + b_i t + c_i t^2 + d_i t^3
 * with a = (C_{i-1} + 4 C_i + C_{i+1}) / 6, b = (C_{i+1} - C_{i-1}) / 2,
 * c = (C_{i-1} - 2 C_i + C_{i+1}) / 2, d = (-C_{i-1} + 3 C_i - 3 C_{i+1} + C_{i+2}) / 6.
 * The curve is C2 (position, first and second derivative continuous) at
 * every joint.  The coefficients are exposed (bspline_piece, BSpline.coef)
 * so that an area can be integrated exactly with Green's formula:
 *     A = 1/2 sum_i int_0^1 (x y' - y x') dt   (a polynomial of degree 5).
 * With y pointing down, a loop that is clockwise on screen has positive A.
 *
 * Degenerate input (decided, tested):
 *   - consecutive repeated points, and a last point equal to the first (a
 *     "closed" list), are dropped; exact equality within 1e-9 of the extent;
 *   - fewer than 3 distinct points left: ERR_RANGE;
 *   - all points on one line: ERR_RANGE (the curve would enclose no area);
 *   - non-finite coordinates: ERR_RANGE; more than BSPLINE_MAX_POINTS: ERR_RANGE.
 * A curve that crosses itself is a valid spline; bspline_self_intersects
 * tells, since areas and masks need a simple curve.
 * Ownership: bspline_fit allocates; bspline_free(NULL) is a no-op.
 */
#ifndef ANAMICA_BSPLINE_H
#define ANAMICA_BSPLINE_H

#include <stdbool.h>

#include "../core/err.h"

#define BSPLINE_MAX_POINTS 65536

typedef struct BSpline {
    int n;          /* number of pieces = number of distinct points */
    double *pt;     /* 2n: the interpolated points x0,y0,x1,y1,... (repeats dropped) */
    double *ctl;    /* 2n: the control points C_i */
    double *coef;   /* 8n: piece i: x = coef[8i+0..3] (1, t, t^2, t^3), y = coef[8i+4..7] */
} BSpline;

/* The point rules above, shared with polygon ROIs: copies the n points to
 * dst (room for 2n doubles) without repeats, *m = how many remain; errors
 * name the object as `what` ("a polygon"). */
int bspline_points_clean(double *dst, int *m, const double *xy, int n, const char *what,
                         Err *e);

/* Fits the closed spline through the n points xy[2n] (x0, y0, x1, y1, ...). */
int bspline_fit(BSpline **out, const double *xy, int n, Err *e);
void bspline_free(BSpline *s);

/* The polynomial coefficients of piece i (0 <= i < n): x(t) = cx[0] + cx[1] t
 * + cx[2] t^2 + cx[3] t^3, t in [0, 1]; likewise y. */
void bspline_piece(const BSpline *s, int i, double cx[4], double cy[4]);

/* Position, first and second derivative (d/dt) at global parameter u: piece
 * floor(u) mod n at t = u - floor(u), so u = i is point P_i and u wraps
 * around.  Any of p, d1, d2 may be NULL. */
void bspline_eval(const BSpline *s, double u, double p[2], double d1[2], double d2[2]);

/* Evaluates one piece at t (any real t; t in [0, 1] is the piece itself). */
void bspline_eval_piece(const BSpline *s, int i, double t, double p[2], double d1[2],
                        double d2[2]);

/* A closed polyline of n * per_piece points (the first point is not repeated
 * at the end), piece i sampled at t = k / per_piece.  per_piece in 1..4096.
 * *xy is from alloc_array (free with alloc_free). */
int bspline_sample(const BSpline *s, int per_piece, double **xy, int *n_out, Err *e);

/* Samples per piece so that consecutive samples are at most `step` apart
 * (measured on a fine sampling), between 4 and 4096. */
int bspline_samples_for_step(const BSpline *s, double step);

/* True when the polyline of bspline_sample(s, per_piece) crosses itself;
 * then *piece_a, *piece_b (may be NULL) are the two pieces that cross.
 * Pieces that only touch at a shared sample do not count. */
bool bspline_self_intersects(const BSpline *s, int per_piece, int *piece_a, int *piece_b);

/* Polyline helper shared with roi: whether the closed polygon of n points
 * xy[2n] has two non-adjacent edges that intersect (or adjacent edges that
 * overlap); *ea, *eb get the edge indices (edge k runs from point k to k+1). */
bool bspline_poly_self_intersects(const double *xy, int n, int *ea, int *eb);

#endif
