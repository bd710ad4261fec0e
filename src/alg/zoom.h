/* zoom.h - resizing 2-D images by bilinear interpolation.
 *
 * Layer: alg.  Pixel centres are aligned (the corners of the first and last
 * pixels map onto each other), samples outside clamp to the border, and a
 * NaN neighbour makes the result NaN (no data stays no data).  Spacing and
 * the patient position are updated, so a zoomed image still maps back.
 */
#ifndef ANAMICA_ZOOM_H
#define ANAMICA_ZOOM_H

#include "../core/err.h"
#include "../core/img.h"

int zoom_bilinear(Img **out, const Img *in, int w, int h, Err *e);

/* Resamples to square pixels (the finer spacing) when the two spacings
 * differ by more than 0.5%; otherwise a copy.  Unknown spacing: a copy. */
int zoom_square_pixels(Img **out, const Img *in, Err *e);

#endif
