/* turn.h - turning functions of polygons and the metric of Arkin et al. 1991,
 * used to compare the shapes of two ROI histograms.
 *
 * Layer: alg.
 * Turning function: the polygon (made counter-clockwise, y up) with its
 * perimeter scaled to 1; Theta(s) is the direction of the edge at arc length
 * s from vertex 0, starting with edge 0's direction and adding the signed
 * turn (-pi, pi] at each vertex, so Theta(s + 1) = Theta(s) + 2 pi.  It codes
 * angles and ignores lengths and position: invariant to translation and
 * scale; a rotation adds a constant.
 * Metric: D(A, B) = min over t in [0, 1) and theta of
 *     ( int_0^1 (Theta_A(s + t) - Theta_B(s) + theta)^2 ds )^(1/2)
 * (radians, RMS).  For a fixed shift t the best theta is closed form,
 *     theta*(t) = int Theta_B - int Theta_A - 2 pi t,
 * leaving h(t) = F(t) - (int Theta_A - int Theta_B + 2 pi t)^2, with
 * F(t) = int (Theta_A(s + t) - Theta_B(s))^2 ds piecewise linear in t, so h is
 * concave between the "critical events" t_ij = s_Ai - s_Bj (mod 1) where a
 * vertex of A meets a vertex of B, and the minimum is at an event.
 * turn_distance sorts the m n events and walks them, updating F by its slope,
 * which changes by 2 dA_i dB_j at event (i, j) (dA_i, dB_j the turns at the
 * two vertices): O(mn log mn) time, O(mn) memory.  turn_distance_brute
 * evaluates F directly at every event: O(mn (m + n)), the reference for the
 * tests and the benchmark.
 * Normalised metric: M = min(1, D / (pi / 2)): D is an RMS direction
 * difference; M = 1 at 90 degrees RMS (directions perpendicular on average),
 * M = 0.5 at 45 degrees.  The scale was chosen on ch2 (doc/volumetrics.md):
 * two white-matter patches give M about 0.1-0.25, white matter against
 * background, grey matter or ventricle 0.55-1.  Below TURN_SIMILAR (0.5) the
 * shapes are called similar, as in the 1993 system.
 * Histogram polygon (turn_hist_polygon): bins b = 0 .. B-1 with counts c_b,
 * heights y_b = c_b / max c (peak normalisation), x_b = (b + 0.5) / B (bin
 * centres, width 1 in all); the polygon runs (0, -P), (1, -P), (1, y_{B-1}),
 * the bin tops from right to left, (0, y_0), with the baseline dropped by
 * the plinth P = TURN_PLINTH so that empty bins keep the polygon simple and
 * free of zero-width spikes.  Repeated and collinear vertices are dropped.
 */
#ifndef ANAMICA_TURN_H
#define ANAMICA_TURN_H

#include <stdint.h>

#include "../core/err.h"

#define TURN_MAX_VERTS 65536
#define TURN_MAX_EVENTS 16777216   /* 4096 x 4096 vertices: 256 MiB of events */
#define TURN_SIMILAR 0.5
#define TURN_PLINTH 0.1

typedef struct TurnFn {
    int n;            /* vertices = steps */
    double *s;        /* n: arc length of vertex k (s[0] = 0, increasing, < 1) */
    double *theta;    /* n: direction of edge k (from vertex k), cumulative */
    double *turn;     /* n: the jump at vertex k (turn[0]: from edge n-1 to edge 0) */
    double integral;  /* int_0^1 Theta(s) ds */
} TurnFn;

/* From a polygon xy[2n] (any orientation; repeated points dropped).  Errors:
 * fewer than 3 vertices, zero perimeter or area, non-finite coordinates, a
 * total turn other than 2 pi (a curve that winds more than once). */
int turn_from_polygon(TurnFn *out, const double *xy, int n, Err *e);
void turn_free(TurnFn *t);

/* The histogram polygon above; *xy from alloc_array (2 * *n doubles).
 * Errors: bins < 1, a negative or non-finite count, all counts zero. */
int turn_hist_polygon(double **xy, int *n, const double *count, int bins, Err *e);

typedef struct TurnMatch {
    double dist;      /* D, radians */
    double metric;    /* M in [0, 1] */
    double shift;     /* the best t */
    double rotation;  /* the best theta (radians) */
} TurnMatch;

/* The fast method.  ERR_RANGE when m n exceeds TURN_MAX_EVENTS. */
int turn_distance(TurnMatch *out, const TurnFn *a, const TurnFn *b, Err *e);
/* The brute-force reference (same answer, slower). */
int turn_distance_brute(TurnMatch *out, const TurnFn *a, const TurnFn *b, Err *e);

/* F(t) = int_0^1 (Theta_A(s + t) - Theta_B(s))^2 ds evaluated directly. */
double turn_sq_at(const TurnFn *a, const TurnFn *b, double t);

double turn_normalise(double dist);

#endif
