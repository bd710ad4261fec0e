#include "hist.h"

#include <math.h>
#include <string.h>

#include "../core/alloc.h"

void
hist_free(Hist *h)
{
    if (h) {
        alloc_free(h->count);
        memset(h, 0, sizeof *h);
    }
}

double
hist_bin_edge(const Hist *h, int i)
{
    return i >= h->bins ? h->hi : h->lo + (h->hi - h->lo) * i / h->bins;
}

double
hist_bin_centre(const Hist *h, int i)
{
    return h->lo + (h->hi - h->lo) * (i + 0.5) / h->bins;
}

int
hist_img(Hist *out, const Img *im, const uint8_t *mask, int bins, double lo, double hi, Err *e)
{
    memset(out, 0, sizeof *out);
    if (im->nc != 1) {
        return err_set(e, ERR_UNSUPPORTED, "histogram: the image has %d channels; histograms "
                       "take grey images", im->nc);
    }
    if (bins < 1 || bins > HIST_BINS_MAX) {
        return err_set(e, ERR_RANGE, "histogram: %d bins; 1 .. %d allowed", bins, HIST_BINS_MAX);
    }
    bool autor = isnan(lo) && isnan(hi);
    if (!autor && !(isfinite(lo) && isfinite(hi) && lo < hi)) {
        return err_set(e, ERR_RANGE, "histogram: range %g:%g must be finite with lo < hi", lo,
                       hi);
    }
    size_t np = (size_t)im->w * (size_t)im->h;
    /* statistics first (they also give the automatic range) */
    double mn = INFINITY, mx = -INFINITY, sum = 0;
    uint64_t n = 0;
    for (size_t i = 0; i < np; i++) {
        double v = im->data[i];
        if (mask && !mask[i]) {
            continue;
        }
        if (isnan(v)) {
            out->n_nan++;
        } else if (isinf(v)) {
            out->n_inf++;
        } else {
            n++;
            sum += v;
            mn = v < mn ? v : mn;
            mx = v > mx ? v : mx;
        }
    }
    double mean = n ? sum / n : NAN, ss = 0;
    for (size_t i = 0; n && i < np; i++) {
        double v = im->data[i];
        if ((!mask || mask[i]) && isfinite(v)) {
            ss += (v - mean) * (v - mean);
        }
    }
    if (autor) {
        if (n == 0) {
            lo = 0, hi = 1;
        } else if (mn == mx) {
            lo = mn - 0.5, hi = mn + 0.5;
            if (!(hi > lo)) { /* |mn| past 2^53: 0.5 is lost (a fuzzed compare) */
                lo = mn - fabs(mn) * 1e-6, hi = mn + fabs(mn) * 1e-6;
            }
        } else {
            lo = mn, hi = mx;
        }
    }
    out->count = alloc_zero((size_t)bins, sizeof *out->count, "histogram", e);
    if (!out->count) {
        return ERR_NOMEM;
    }
    out->bins = bins;
    out->lo = lo;
    out->hi = hi;
    out->n = n;
    out->mean = mean;
    out->sd = n ? sqrt(ss / n) : NAN;
    out->min = n ? mn : NAN;
    out->max = n ? mx : NAN;
    double scale = bins / (hi - lo);
    for (size_t i = 0; i < np; i++) {
        double v = im->data[i];
        if ((mask && !mask[i]) || !isfinite(v)) {
            continue;
        }
        if (v < lo) {
            out->n_below++;
        } else if (v > hi) {
            out->n_above++;
        } else {
            /* a NaN or huge product (a range near the float limits) is bin 0 or
             * the last, never an undefined conversion */
            double f = (v - lo) * scale;
            long b = f >= 0 && f < bins ? (long)f : (f >= bins ? bins - 1 : 0);
            out->count[b]++;
            out->n_in++;
        }
    }
    return ERR_OK;
}
