/* pix.h - 8-bit display raster, what output backends (PNG, sixel, text) take.
 *
 * Layer: core.  A Pix is the end of the pipeline: an Img mapped through a
 * window [lo, hi] to 0..255 grey or RGB.  Pixels outside the data (NaN) get
 * a distinct colour so they are never mistaken for black tissue.
 * Ownership: single owner; pix_free(NULL) is a no-op.
 */
#ifndef ANAMICA_PIX_H
#define ANAMICA_PIX_H

#include <stdint.h>

#include "err.h"
#include "img.h"

typedef struct Pix {
    int w, h, nc;      /* nc: 1 grey, 3 RGB */
    uint8_t *data;     /* owned: w*h*nc bytes, row 0 at the top */
} Pix;

Pix *pix_new(int w, int h, int nc, Err *e);
void pix_free(Pix *p);

/* One value as an 8-bit level: (v - lo) * scale, clamped to 0..255,
 * rounded to nearest (NaN and below 0 give 0). */
uint8_t pix_map(double v, double lo, double scale);

/* Maps im linearly so lo -> 0 and hi -> 255 (clamped).  lo >= hi maps with
 * a step at lo.  NaN pixels become the `outside` colour: a grey image turns
 * into RGB when it has any NaN, so the colour can be shown. */
Pix *pix_from_img(const Img *im, double lo, double hi, Err *e);

/* The colour of "no data" pixels (dark blue). */
extern const uint8_t PIX_OUTSIDE_RGB[3];

#endif
