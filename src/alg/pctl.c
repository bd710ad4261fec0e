#include "pctl.h"

#include <math.h>

#include "../core/alloc.h"

enum { PCTL_BINS = 4096 };

/* Samples come either from floats or from a volume's native samples. */
typedef struct PctlSrc {
    const float *f;
    const Vol *v;
} PctlSrc;

static inline double
pctl_at(const PctlSrc *s, size_t i)
{
    return s->f ? s->f[i] : vol_value_at(s->v, i);
}

static int
pctl_values(const PctlSrc *src, size_t n, size_t stride, double p_lo, double p_hi, double *lo,
            double *hi, Err *e)
{
    double a = INFINITY, b = -INFINITY;
    size_t cnt = 0;
    for (size_t i = 0; i < n; i += stride) {
        double x = pctl_at(src, i);
        if (isfinite(x)) {
            a = x < a ? x : a;
            b = x > b ? x : b;
            cnt++;
        }
    }
    if (!cnt) {
        *lo = *hi = NAN;
        return ERR_OK;
    }
    if (a == b) {
        *lo = *hi = a;
        return ERR_OK;
    }
    size_t *bins = alloc_zero(PCTL_BINS, sizeof *bins, "histogram", e);
    if (!bins) {
        return ERR_NOMEM;
    }
    /* half the span: b - a overflows for values near +-DBL_MAX (a float64 scan
     * or a large slope; fuzz_pipeline), and inf * 0 made a NaN bin index */
    double w = b / 2 - a / 2;
    for (size_t i = 0; i < n; i += stride) {
        double x = pctl_at(src, i);
        if (isfinite(x)) {
            double f = (x / 2 - a / 2) / w * PCTL_BINS;
            long k = f >= PCTL_BINS ? PCTL_BINS - 1 : (f > 0 ? (long)f : 0);
            bins[k]++;
        }
    }
    double want[2] = { p_lo, p_hi }, res[2];
    for (int q = 0; q < 2; q++) {
        double target = want[q] / 100.0 * (double)cnt;
        double acc = 0;
        int k = 0;
        while (k < PCTL_BINS - 1 && acc + (double)bins[k] < target) {
            acc += (double)bins[k++];
        }
        double frac = bins[k] ? (target - acc) / (double)bins[k] : 0.0;
        frac = frac < 0 ? 0 : (frac > 1 ? 1 : frac);
        double t = (k + frac) / PCTL_BINS * w;
        res[q] = a + t + t;
    }
    alloc_free(bins);
    *lo = res[0];
    *hi = res[1];
    return ERR_OK;
}

int
pctl_vol(Vol *v, double p_lo, double p_hi, double *lo, double *hi, Err *e)
{
    /* A display window needs no more than a few million samples; an odd
     * stride does not beat with the (usually even) row length. */
    size_t n = vol_count(v), stride = 1;
    while (n / stride > (4u << 20)) {
        stride = stride * 2 + 1;
    }
    PctlSrc src = { atomic_load(&v->fview), v };
    return pctl_values(&src, n, stride, p_lo, p_hi, lo, hi, e);
}

int
pctl_img(const Img *im, double p_lo, double p_hi, double *lo, double *hi, Err *e)
{
    size_t n = (size_t)im->w * (size_t)im->h * (size_t)im->nc;
    PctlSrc src = { im->data, NULL };
    return pctl_values(&src, n, 1, p_lo, p_hi, lo, hi, e);
}
