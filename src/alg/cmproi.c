#include "cmproi.h"

#include <math.h>
#include <string.h>

#include "../core/alloc.h"

static size_t
cmproi_count(const Img *im, const uint8_t *mask)
{
    size_t n = 0, np = (size_t)im->w * (size_t)im->h;
    for (size_t i = 0; i < np; i++) {
        n += mask[i] != 0;
    }
    return n;
}

static int
cmproi_side(CmpRoi *c, int s, const Img *im, const uint8_t *mask, Err *e)
{
    if (hist_img(&c->h[s], im, mask, c->bins, c->lo, c->hi, e)) {
        return e->code;
    }
    double *count = alloc_array((size_t)c->bins, sizeof *count, "histogram", e);
    if (!count) {
        return ERR_NOMEM;
    }
    for (int i = 0; i < c->bins; i++) {
        count[i] = (double)c->h[s].count[i];
    }
    double *xy = NULL;
    int n;
    int rc = turn_hist_polygon(&xy, &n, count, c->bins, e);
    if (!rc) {
        rc = turn_from_polygon(&c->tf[s], xy, n, e);
    }
    alloc_free(xy);
    alloc_free(count);
    if (rc) {
        err_wrap(e, "roi %d", s + 1);
    }
    return rc;
}

int
cmproi_run(CmpRoi *out, const Img *a, const uint8_t *ma, const Img *b, const uint8_t *mb,
           int bins, Err *e)
{
    memset(out, 0, sizeof *out);
    const Img *im[2] = { a, b };
    const uint8_t *mk[2] = { ma, mb };
    double lo = INFINITY, hi = -INFINITY;
    for (int s = 0; s < 2; s++) {
        out->pixels[s] = cmproi_count(im[s], mk[s]);
        Hist h;
        if (hist_img(&h, im[s], mk[s], 1, NAN, NAN, e)) {
            return e->code;
        }
        uint64_t n = h.n;
        if (n > 0) {
            lo = h.min < lo ? h.min : lo;
            hi = h.max > hi ? h.max : hi;
        }
        hist_free(&h);
        if (n == 0) {
            return err_set(e, ERR_RANGE, "roi %d holds no pixel with a value (%zu pixels "
                           "inside)", s + 1, out->pixels[s]);
        }
    }
    if (bins <= 0) {
        size_t nmin = out->pixels[0] < out->pixels[1] ? out->pixels[0] : out->pixels[1];
        bins = (int)lround(sqrt((double)nmin));
        bins = bins < 4 ? 4 : (bins > 32 ? 32 : bins);
    }
    /* integer data (CT, 8-bit MRI): bins of a whole number of values with
     * edges at half-integers, so no bin is empty by aliasing (a comb of empty
     * bins would dominate the turning function) */
    bool integral = true;
    for (int s = 0; s < 2 && integral; s++) {
        size_t np = (size_t)im[s]->w * (size_t)im[s]->h;
        for (size_t i = 0; i < np && integral; i++) {
            float f = im[s]->data[i * (size_t)im[s]->nc];
            integral = !mk[s][i] || !isfinite(f) || f == floorf(f);
        }
    }
    if (integral && hi - lo < 1e9) {
        double w = ceil((hi - lo + 1.0) / (double)bins);
        lo -= 0.5;
        hi = lo + w * (double)bins;
    } else if (!(hi > lo)) {
        lo -= 0.5;
        hi += 0.5;
    }
    out->bins = bins;
    out->lo = lo;
    out->hi = hi;
    int rc = cmproi_side(out, 0, a, ma, e);
    if (!rc) {
        rc = cmproi_side(out, 1, b, mb, e);
    }
    if (!rc) {
        rc = turn_distance(&out->match, &out->tf[0], &out->tf[1], e);
    }
    if (rc) {
        cmproi_free(out);
    }
    return rc;
}

void
cmproi_free(CmpRoi *c)
{
    for (int s = 0; s < 2; s++) {
        hist_free(&c->h[s]);
        turn_free(&c->tf[s]);
    }
    memset(c, 0, sizeof *c);
}
