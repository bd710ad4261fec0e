/* Histogram equalisation: a flat cumulative histogram, and the limits
 * (constant, two values, empty range, lo > hi, NaN / Inf, RGB). */
#include <math.h>
#include <string.h>

#include "alg/histeq.h"
#include "t.h"

static Img *
te_img(int w, int h)
{
    Err e;
    Img *im = img_new(w, h, 1, &e);
    T_CHECK(im != NULL);
    return im;
}

/* A skewed distribution (exponential) comes out uniform: the empirical CDF
 * of the result is within a bin (plus sampling) of the straight line.  (A
 * density with a pole, like u^3, is flattened only to within the mass of its
 * first bin: 6% for u^3 with 4096 bins.) */
static void
flat_cdf(void)
{
    Err e;
    int w = 256, h = 200, n = w * h;
    Img *im = te_img(w, h), *o = NULL;
    if (!im) {
        return;
    }
    unsigned s = 1;
    for (int i = 0; i < n; i++) {
        s = s * 1664525u + 1013904223u;
        double u = (s >> 8) / 16777216.0;
        im->data[i] = (float)(-500 + 100 * -log(u + 1e-9));
    }
    double lo, hi;
    img_range(im, &lo, &hi);
    T_EQ(histeq_img(&o, im, &e), ERR_OK);
    if (!o) {
        img_free(im);
        return;
    }
    int cnt[100] = { 0 };
    double olo, ohi;
    img_range(o, &olo, &ohi);
    T_NEAR(olo, lo, 1e-3);       /* the ends stay where they were */
    T_NEAR(ohi, hi, 1e-3);
    for (int i = 0; i < n; i++) {
        int b = (int)((o->data[i] - lo) / (hi - lo) * 100);
        cnt[b < 100 ? b : 99]++;
    }
    double c = 0, worst = 0;
    for (int b = 0; b < 100; b++) {
        c += cnt[b];
        worst = fmax(worst, fabs(c / n - (b + 1) / 100.0));
    }
    T_NEAR(worst, 0, 0.002);
    /* the input was far from flat */
    int below_mid = 0;
    for (int i = 0; i < n; i++) {
        below_mid += im->data[i] < (lo + hi) / 2;
    }
    T_CHECK(below_mid > 0.7 * n);
    /* monotone: order of values is kept */
    int bad = 0;
    for (int i = 1; i < n; i++) {
        bad += (im->data[i] < im->data[i - 1]) != (o->data[i] < o->data[i - 1])
               && o->data[i] != o->data[i - 1];
    }
    T_EQ(bad, 0);
    img_free(o);
    img_free(im);
}

static void
range_only(void)
{
    Err e;
    Img *im = te_img(100, 10), *o = NULL;
    if (!im) {
        return;
    }
    for (int i = 0; i < 1000; i++) {
        im->data[i] = (float)(i % 100) * (i % 100) / 10.0f; /* 0 .. 980.1 */
    }
    T_EQ(histeq_range(&o, im, 100, 500, &e), ERR_OK);
    if (o) {
        int kept = 1, inside = 1;
        for (int i = 0; i < 1000; i++) {
            float v = im->data[i];
            if (v < 100 || v > 500) {
                kept &= o->data[i] == v;
            } else {
                inside &= o->data[i] >= 100 && o->data[i] <= 500;
            }
        }
        T_CHECK(kept);
        T_CHECK(inside);
        /* k = 32 is the smallest value inside (102.4): it lands at the bottom */
        T_CHECK(img_get(o, 32, 0, 0) < img_get(o, 33, 0, 0));
        T_NEAR(img_get(o, 32, 0, 0), 100, 400.0 / 39); /* 39 values inside */
        img_free(o);
    }
    img_free(im);
}

static void
limits(void)
{
    Err e;
    Img *im = te_img(8, 4), *o = NULL;
    if (!im) {
        return;
    }
    /* constant */
    for (int i = 0; i < 32; i++) {
        im->data[i] = 7.5f;
    }
    T_EQ(histeq_img(&o, im, &e), ERR_OK);
    T_CHECK(o && memcmp(o->data, im->data, 32 * sizeof(float)) == 0);
    img_free(o);
    /* two values: unchanged (lo -> lo, hi -> hi) */
    for (int i = 0; i < 32; i++) {
        im->data[i] = i % 3 ? -20.0f : 300.0f;
    }
    T_EQ(histeq_img(&o, im, &e), ERR_OK);
    T_CHECK(o && memcmp(o->data, im->data, 32 * sizeof(float)) == 0);
    img_free(o);
    /* a range holding no pixel; lo == hi */
    T_EQ(histeq_range(&o, im, 0, 100, &e), ERR_OK);
    T_CHECK(o && memcmp(o->data, im->data, 32 * sizeof(float)) == 0);
    img_free(o);
    T_EQ(histeq_range(&o, im, 5, 5, &e), ERR_OK);
    T_CHECK(o && memcmp(o->data, im->data, 32 * sizeof(float)) == 0);
    img_free(o);
    T_EQ(histeq_range(&o, im, 10, 0, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "lo > hi");
    T_CHECK(o == NULL);
    T_EQ(histeq_range(&o, im, -INFINITY, 0, &e), ERR_RANGE);
    /* NaN and Inf are kept and not counted */
    for (int i = 0; i < 32; i++) {
        im->data[i] = (float)i;
    }
    im->data[3] = NAN;
    im->data[4] = INFINITY;
    im->data[5] = -INFINITY;
    T_EQ(histeq_img(&o, im, &e), ERR_OK);
    if (o) {
        T_CHECK(isnan(o->data[3]));
        T_CHECK(isinf(o->data[4]) && o->data[4] > 0);
        T_CHECK(isinf(o->data[5]) && o->data[5] < 0);
        T_EQ(o->data[0], 0);
        T_EQ(o->data[31], 31);
        /* 29 finite pixels, uniform: each maps near its own rank */
        T_NEAR(o->data[16], 31.0 * 13 / 29, 0.1); /* + the part of its bin below it */
        img_free(o);
    }
    /* no finite pixel at all */
    for (int i = 0; i < 32; i++) {
        im->data[i] = NAN;
    }
    T_EQ(histeq_img(&o, im, &e), ERR_OK);
    T_CHECK(o && isnan(o->data[0]));
    img_free(o);
    img_free(im);
    Img *rgb = img_new(2, 2, 3, &e);
    if (rgb) {
        T_EQ(histeq_img(&o, rgb, &e), ERR_UNSUPPORTED);
        img_free(rgb);
    }
    /* 1x1 */
    Img *one = te_img(1, 1);
    if (one) {
        one->data[0] = 3;
        T_EQ(histeq_img(&o, one, &e), ERR_OK);
        T_EQ(o ? o->data[0] : 0, 3);
        img_free(o);
        img_free(one);
    }
}

void t_histeq(void);
void
t_histeq(void)
{
    T_RUN(flat_cdf);
    T_RUN(range_only);
    T_RUN(limits);
}
