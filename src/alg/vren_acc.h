/* vren_acc.h - the step size from an accuracy target: "error below X".
 *
 * Layer: alg.  The error of a rendering is its RMSE (8-bit RGB, 0..255; mip:
 * the value through the window tf.lo..tf.hi as 0..255, a ray that misses
 * counted as 0) against a reference of the same scene at step h/16 (h the
 * smallest voxel spacing), the measure of doc/accuracy.md and `make charts`.
 * How fast that error falls with the step depends on the scene (the volume,
 * the transfer function, the view), so the curve is measured for the scene
 * asked for, on a sparse set of its rays: one ray per k x k pixels (the
 * preview of VrenOpts, k chosen so that about 128 x 128 rays are cast), the
 * reference and the candidate steps h * 2^(-j/2), j = -4..6, from the
 * coarsest down; the first whose error is below the target is taken.
 * Cost: the reference at h/16 on 1/k^2 of the rays (about one full frame at
 * step h for k = 4) plus a few sparse frames.
 */
#ifndef ANAMICA_VREN_ACC_H
#define ANAMICA_VREN_ACC_H

#include "vren.h"

/* The candidates and their estimated errors, coarsest first. */
#define VREN_ACC_STEPS 11

typedef struct VrenAcc {
    double step;               /* the step chosen, mm */
    double rmse;               /* its estimated RMSE */
    bool met;                  /* false: no candidate met the target; step is the finest */
    int n;                     /* candidates tried */
    double steps[VREN_ACC_STEPS], errs[VREN_ACC_STEPS];
    double ref_step;           /* the reference's step, mm */
    int rays_k;                /* one ray per rays_k x rays_k pixels */
} VrenAcc;

/* RMSE of a against b (images of vren_render of one mode), as above. */
double vren_rmse(const Img *a, const Img *b, const Tf *tf);

/* The largest step whose estimated error is at most target (RMSE, > 0),
 * for the scene of o (its step and preview are ignored).  ERR_RANGE for a
 * target that is not a finite number > 0; the rendering's errors
 * (ERR_CANCELLED when pg is cancelled). */
int vren_step_for_error(VrenAcc *out, Vol *v, const VrenOpts *o, double target, Progress *pg,
                        Err *e);

#endif
