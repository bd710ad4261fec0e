/* cmproi.h - comparing two ROIs by the shapes of their histograms.
 *
 * Layer: alg.  The whole pipeline behind `anamica compare` and the viewer's
 * Measure > Compare: both ROIs binned over one shared value range (integer
 * data in bins of a whole number of values, edges at half-integers, so no
 * bin is empty by aliasing), each histogram turned into its polygon and
 * turning function (turn.h), and the Arkin et al. metric between them.
 * Default bins: sqrt of the smaller pixel count, within 4..32.
 */
#ifndef ANAMICA_CMPROI_H
#define ANAMICA_CMPROI_H

#include <stdint.h>

#include "../core/err.h"
#include "../core/img.h"
#include "hist.h"
#include "turn.h"

typedef struct CmpRoi {
    TurnMatch match;       /* metric in [0, 1]; below TURN_SIMILAR = similar */
    int bins;
    double lo, hi;         /* the shared binned range */
    Hist h[2];             /* owned: the two histograms */
    TurnFn tf[2];          /* owned: their turning functions */
    size_t pixels[2];      /* pixels inside each mask */
} CmpRoi;

/* masks: w*h bytes of their image, non-zero = inside.  bins 0 = default.
 * ERR_RANGE when a ROI holds no finite pixel.  On error *out is empty. */
int cmproi_run(CmpRoi *out, const Img *a, const uint8_t *mask_a, const Img *b,
               const uint8_t *mask_b, int bins, Err *e);
void cmproi_free(CmpRoi *c);

#endif
