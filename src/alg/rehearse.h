/* rehearse.h - surgery rehearsal: a rectangular channel cut from an entry
 * point on the skin toward a target inside, deepened in steps.
 *
 * Layer: alg.  The channel of step s (1..steps) is an oriented box whose
 * axis runs from entry toward target, of cross-section w x h mm, from well
 * outside the volume (so it opens to the outside) to depth
 * depth_s = |target - entry| * s / steps past the entry.  Its cross-section
 * axes: w along the screen's right of a view looking down the path, h along
 * its up.  The view looking down the path is rehearse_view.
 * Decided: entry == target, or a target outside the volume's footprint, is
 * ERR_RANGE; steps in 1..1000.
 */
#ifndef ANAMICA_REHEARSE_H
#define ANAMICA_REHEARSE_H

#include "../core/err.h"
#include "../core/vol.h"
#include "view.h"
#include "vren.h"

typedef struct RehearsePlan {
    double entry[3], target[3];  /* mm */
    double dir[3];               /* unit, entry -> target */
    double length;               /* mm */
    double rect_w, rect_h;       /* mm */
    int steps;
} RehearsePlan;

int rehearse_plan(RehearsePlan *p, const Vol *v, const double entry[3], const double target[3],
                  double rect_w, double rect_h, int steps, Err *e);

/* Depth of step s (mm past the entry). */
double rehearse_depth(const RehearsePlan *p, int s);

/* The channel of step s as a cut block. */
int rehearse_cut(VrenCut *c, const RehearsePlan *p, int s, Err *e);

/* az and el of a view looking along the path (from the entry side). */
void rehearse_view(View *v, const RehearsePlan *p);

/* The intensity profile along the path: n = floor(length / step_mm) + 1
 * samples (trilinear) at 0, step_mm, ... mm from the entry; *dist and *val
 * are alloc_array blocks the caller frees with alloc_free. */
int rehearse_profile(double **dist, double **val, int *n, Vol *v, const RehearsePlan *p,
                     double step_mm, Err *e);

#endif
