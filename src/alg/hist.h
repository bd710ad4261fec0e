/* hist.h - the histogram of an image, or of the pixels where a mask is set.
 *
 * Layer: alg.  bins equal bins over [lo, hi]; a value equal to hi counts in
 * the last bin.  NaN pixels, and +-Inf, are counted apart and never binned;
 * finite values outside [lo, hi] are counted as below / above.  Statistics
 * (mean, standard deviation, min, max) are over the selected finite pixels,
 * whether inside [lo, hi] or not.  Grey images.
 */
#ifndef ANAMICA_HIST_H
#define ANAMICA_HIST_H

#include <stddef.h>
#include <stdint.h>

#include "../core/err.h"
#include "../core/img.h"

#define HIST_BINS_MAX 1000000

typedef struct Hist {
    int bins;
    double lo, hi;          /* the binned range */
    uint64_t *count;        /* owned: bins counts */
    uint64_t n;             /* selected finite pixels */
    uint64_t n_in, n_below, n_above, n_nan, n_inf;
    double mean, sd, min, max;  /* NaN when n == 0 */
} Hist;

/* mask: NULL (every pixel) or w*h bytes, non-zero = selected.  lo and hi
 * both NaN: the min .. max of the selected finite pixels (a single value v
 * gives [v - 0.5, v + 0.5]; no pixel at all gives [0, 1] and zero counts).
 * Otherwise both finite with lo < hi, else ERR_RANGE.  bins 1..HIST_BINS_MAX. */
int hist_img(Hist *out, const Img *im, const uint8_t *mask, int bins, double lo, double hi,
             Err *e);
void hist_free(Hist *h);

/* Centre of bin i, and its lower edge (edge(bins) = hi). */
double hist_bin_centre(const Hist *h, int i);
double hist_bin_edge(const Hist *h, int i);

#endif
