/* pctl.h - percentiles of volume and image values (for default windows).
 *
 * Layer: alg.  A 4096-bin histogram between min and max, refined by linear
 * interpolation inside the bin: exact to 1/4096 of the range, one pass.
 * NaN samples are skipped.  Volumes are read in their native type (no
 * float copy) and, above 4 Mi voxels, on an odd stride: a display window
 * does not need every voxel.
 */
#ifndef ANAMICA_PCTL_H
#define ANAMICA_PCTL_H

#include "../core/err.h"
#include "../core/img.h"
#include "../core/vol.h"

/* p in [0, 100].  Both NaN when there are no finite samples. */
int pctl_vol(Vol *v, double p_lo, double p_hi, double *lo, double *hi, Err *e);
int pctl_img(const Img *im, double p_lo, double p_hi, double *lo, double *hi, Err *e);

#endif
