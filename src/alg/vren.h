/* vren.h - volume rendering by ray casting (Levoy 1988): surface,
 * transparent and maximum intensity projection, with cut-away blocks.
 *
 * Layer: alg.  One ray per output pixel (camera_ray of the shared View, so a
 * volume rendering lines up with a surface rendering of the same View and
 * box), samples every `step` mm along the ray by trilinear interpolation of
 * the float values (vol_values), classification from the value and the
 * gradient magnitude (tf.h; the gradient is the trilinear interpolation of
 * central differences at the voxels, clamped at the borders), Phong shading
 * (shade.h; the normal is -gradient, turned toward the viewer), front-to-back
 * compositing of opacity-weighted colours with the opacity corrected for the
 * step: alpha' = 1 - (1 - alpha)^(step / step0), and early ray termination.
 * mip keeps the largest value along the ray and its depth.
 *
 * The volume fills its voxel footprint: index box [-0.5, n - 0.5] per axis
 * (edge values held constant over the last half voxel); the camera's scene
 * box is that footprint in patient mm.
 *
 * Speed: bricks (4^3 cells for surface and transparent, 8^3 for mip) keep
 * the min and max of the values their samples and gradients can read; a
 * brick whose range the transfer function shows nowhere (tf_may_show) is
 * jumped over, and in mip a brick that cannot beat the ray's maximum.
 * Skipping is exact (the picture is the same with no_skip); doc/vren.md.
 * 16 x 16 pixel tiles are shared among threads through an atomic counter.
 *
 * Cut-away blocks: every sample inside a cut is removed.  The first sample
 * inside the volume after a ray leaves a cut is a wall: when its value is at
 * least the lowest value of an opaque tissue it is opaque, its grey the
 * value through the window tf.lo..tf.hi, shaded with the normal of the wall
 * it crossed, so the cut shows the inside (the 1993 Fig. 6).  mip: cuts only
 * remove samples.
 */
#ifndef ANAMICA_VREN_H
#define ANAMICA_VREN_H

#include <stdbool.h>
#include <stdint.h>

#include "../core/err.h"
#include "../core/img.h"
#include "../core/progress.h"
#include "../core/vol.h"
#include "shade.h"
#include "tf.h"
#include "view.h"

#define VREN_CUTS_MAX 64
#define VREN_GRAD_MAX_BYTES ((size_t)512 << 20)
/* Most samples per ray (a smaller step is refused). */
#define VREN_SAMPLES_MAX 1000000

/* A box to cut away, as the affine map from patient mm to box coordinates:
 * the box is [0, 1]^3 there (so any parallelepiped). */
typedef struct VrenCut {
    double m[3][4];
} VrenCut;

/* The voxels lo..hi (inclusive index ranges, i.e. [lo - 0.5, hi + 0.5]). */
void vren_cut_voxels(VrenCut *c, const Vol *v, const double lo[3], const double hi[3]);
/* An oriented box: centre (mm), three orthogonal axes (need not be unit;
 * normalised here) and half-sizes (mm) along them.  ERR_RANGE for a zero
 * axis or a half-size <= 0. */
int vren_cut_box(VrenCut *c, const double centre[3], const double axes[3][3],
                 const double half[3], Err *e);

/* Min/max bricks of a volume, independent of the transfer function: make
 * once per volume and pass in VrenOpts.bricks to save the pass per frame. */
typedef struct VrenBricks VrenBricks;
/* Also caches the voxel gradients (3 floats a voxel, when that is at most
 * VREN_GRAD_MAX_BYTES and the memory is there): the rendering then
 * interpolates them instead of 32 voxels per shaded sample.  Made in
 * parallel (all cores). */
int vren_bricks_new(VrenBricks **out, Vol *v, Err *e);
/* grads false: no gradient cache (the per-sample path; tests). */
int vren_bricks_make(VrenBricks **out, Vol *v, bool grads, Err *e);
void vren_bricks_free(VrenBricks *b);

typedef struct VrenOpts {
    View view;
    Shade shade;
    Tf tf;
    bool shading;          /* false: unshaded (colour * 1) */
    double step;           /* mm between samples; 0 = the smallest voxel spacing */
    double step0;          /* step the tissue opacities refer to; 0 = the smallest spacing */
    double ert;            /* early termination at this opacity (0.99); >= 1: never */
    int preview;           /* 1: a ray per pixel; k: one per k x k block (1..64) */
    int threads;           /* 0 = all cores */
    bool no_skip;          /* no empty-space skipping (tests, timing) */
    const VrenCut *cuts;
    int n_cuts;
    uint8_t bg[3];         /* background colour (surface, transparent) */
    const VrenBricks *bricks;  /* NULL: made for this frame */
} VrenOpts;

/* view_default (512x512), shade_default, shading on, skin at the middle of
 * nothing (tf mode surface, value 0), step 0, step0 0, ert 0.99, preview 1,
 * all cores, black, no cuts. */
void vren_opts_default(VrenOpts *o);

/* The camera vren_render uses (the volume's footprint as the scene box). */
int vren_camera(Camera *c, const Vol *v, const View *view, Err *e);

/* Renders v.  surface, transparent: *img RGB (nc 3, 0..255), *depth the
 * depth (mm, view.h) where the opacity first reaches 0.5 (NaN: never).
 * mip: *img the largest value along each ray (nc 1, scan units), *depth the
 * depth of that maximum (its first occurrence); NaN where the ray misses the
 * volume or all its samples are cut away.  Either output may be NULL.
 * Exactly view.w x view.h pixels, edge letters, has_pos for orthographic
 * views.  ERR_RANGE for a bad view, tf, step (not finite, <= 0, or more than
 * VREN_SAMPLES_MAX samples across the volume), preview or too many cuts;
 * ERR_CANCELLED when pg is cancelled. */
int vren_render(Img **img, Img **depth, Vol *v, const VrenOpts *o, Progress *pg, Err *e);

/* The smallest voxel spacing (mm; 1 for a degenerate matrix): the default
 * step, and what steps "in voxels" multiply. */
double vren_min_spacing(const Vol *v);

/* Trilinear value at a fractional voxel index (clamped to the volume), for
 * profiles and tests. */
double vren_value_at(Vol *v, const float *vals, const double ijk[3]);

#endif
