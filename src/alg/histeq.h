/* histeq.h - histogram equalisation of a 2-D float image.
 *
 * Layer: alg.  The pixels inside [lo, hi] are mapped through the cumulative
 * histogram of those pixels (HISTEQ_BINS bins, linear inside a bin) back onto
 * [lo, hi], so the result keeps the image's units and display window and its
 * cumulative histogram over [lo, hi] is as flat as the data allow (ties stay
 * ties).  Pixels outside [lo, hi], NaN and +-Inf are copied unchanged and not
 * counted.  The value lo maps to lo and hi maps to hi: a two-value image
 * {lo, hi} comes back unchanged.  Defined results at the limits: a constant
 * image, lo == hi, or a range holding no pixel give an unchanged copy;
 * lo > hi or a non-finite bound is ERR_RANGE; RGB is ERR_UNSUPPORTED.
 * Spacing, position and edge letters are kept.
 */
#ifndef ANAMICA_HISTEQ_H
#define ANAMICA_HISTEQ_H

#include "../core/err.h"
#include "../core/img.h"

#define HISTEQ_BINS 4096

/* Equalises the whole image (its finite min .. max). */
int histeq_img(Img **out, const Img *in, Err *e);
/* Equalises the pixels in [lo, hi] only. */
int histeq_range(Img **out, const Img *in, double lo, double hi, Err *e);

#endif
