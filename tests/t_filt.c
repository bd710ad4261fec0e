/* Filters: values computed independently (impulse, ramp, quadratic, mean),
 * agreement with scipy.ndimage and OpenCV on a real CT crop, the SIMD and
 * threaded paths against plain C, and the degenerate inputs. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "alg/filt.h"
#include "io/vio.h"
#include "t.h"

static Img *
tf_img(int w, int h)
{
    Err e;
    Img *im = img_new(w, h, 1, &e);
    T_CHECK(im != NULL);
    return im;
}

/* Deterministic pseudo-random image in -1000..1000. */
static Img *
tf_noise(int w, int h, unsigned seed)
{
    Img *im = tf_img(w, h);
    for (int i = 0; im && i < w * h; i++) {
        seed = seed * 1103515245u + 12345u;
        im->data[i] = (float)((seed >> 8) % 2001) - 1000.0f;
    }
    return im;
}

static void
gauss_impulse(void)
{
    Err e;
    Img *im = tf_img(31, 29), *o = NULL;
    if (!im) {
        return;
    }
    *img_px(im, 15, 14) = 1.0f;
    double w[64];
    int r = filt_gauss_kernel(w, 64, 1.5, FILT_GAUSS_TRUNC);
    T_EQ(r, 6);
    double sum = w[0];
    for (int k = 1; k <= r; k++) {
        sum += 2 * w[k];
    }
    T_NEAR(sum, 1.0, 1e-15);
    T_NEAR(w[0], 1.0 / (1 + 2 * (exp(-1 / 4.5) + exp(-4 / 4.5) + exp(-9 / 4.5) + exp(-16 / 4.5)
                             + exp(-25 / 4.5) + exp(-36 / 4.5))), 1e-15);
    T_EQ(filt_gauss(&o, im, 1.5, 1, &e), ERR_OK);
    if (!o) {
        img_free(im);
        return;
    }
    double maxd = 0;
    for (int y = 0; y < 29; y++) {
        for (int x = 0; x < 31; x++) {
            int dx = abs(x - 15), dy = abs(y - 14);
            double want = dx <= r && dy <= r ? w[dx] * w[dy] : 0;
            double d = fabs(img_get(o, x, y, 0) - want);
            maxd = d > maxd ? d : maxd;
        }
    }
    T_NEAR(maxd, 0, 2e-8);
    T_NEAR(img_get(o, 15, 14, 0), w[0] * w[0], 1e-8);
    T_EQ(img_get(o, 15 + 7, 14, 0), 0.0);   /* beyond the radius: exactly nothing */
    img_free(o);
    /* truncation: radius ceil(trunc * sigma) */
    T_EQ(filt_gauss_kernel(w, 64, 1.5, 3.0), 5);
    T_EQ(filt_gauss_kernel(w, 64, 2.2, 4.0), 9);
    T_EQ(filt_gauss_kernel(w, 5, 2.2, 4.0), -1);
    T_EQ(filt_gauss_trunc(&o, im, 1.5, 2.0, 1, &e), ERR_OK);
    if (o) {
        T_EQ(img_get(o, 15 + 4, 14, 0), 0.0);
        T_CHECK(img_get(o, 15 + 3, 14, 0) > 0);
        img_free(o);
    }
    T_EQ(filt_gauss_trunc(&o, im, 1.5, 0, 1, &e), ERR_RANGE);
    img_free(im);
}

static void
sobel_ramp(void)
{
    Err e;
    Img *im = tf_img(20, 16), *o = NULL;
    if (!im) {
        return;
    }
    for (int y = 0; y < 16; y++) {
        for (int x = 0; x < 20; x++) {
            *img_px(im, x, y) = (float)(3 * x + 5 * y);
        }
    }
    T_EQ(filt_sobel(&o, im, FILT_SOBEL_X, 1, &e), ERR_OK);
    if (o) {
        T_EQ(img_get(o, 7, 5, 0), 24);       /* 8a in the interior */
        T_EQ(img_get(o, 18, 14, 0), 24);
        T_EQ(img_get(o, 0, 5, 0), 12);       /* replicate: half at the edge */
        T_EQ(img_get(o, 19, 0, 0), 12);
        img_free(o);
    }
    T_EQ(filt_sobel(&o, im, FILT_SOBEL_Y, 1, &e), ERR_OK);
    if (o) {
        T_EQ(img_get(o, 7, 5, 0), 40);
        T_EQ(img_get(o, 7, 0, 0), 20);
        img_free(o);
    }
    T_EQ(filt_sobel(&o, im, FILT_SOBEL_MAG, 1, &e), ERR_OK);
    if (o) {
        int ok = 1;
        for (int y = 1; y < 15; y++) {
            for (int x = 1; x < 19; x++) {
                ok &= fabs(img_get(o, x, y, 0) - 8 * sqrt(34.0)) < 1e-5;
            }
        }
        T_CHECK(ok);
        img_free(o);
    }
    T_EQ(filt_sobel(&o, im, FILT_SOBEL_COUNT, 1, &e), ERR_RANGE);
    img_free(im);
}

static void
laplace_quadratic(void)
{
    Err e;
    Img *im = tf_img(23, 17), *o = NULL;
    if (!im) {
        return;
    }
    for (int y = 0; y < 17; y++) {
        for (int x = 0; x < 23; x++) {
            *img_px(im, x, y) = (float)(x * x + 2 * y * y + x * y - 7 * x);
        }
    }
    int ok4 = 1, ok8 = 1;
    T_EQ(filt_laplace(&o, im, 4, 1, &e), ERR_OK);
    for (int y = 1; o && y < 16; y++) {
        for (int x = 1; x < 22; x++) {
            ok4 &= img_get(o, x, y, 0) == 6.0f;   /* 2 + 4, exactly */
        }
    }
    T_CHECK(ok4);
    img_free(o);
    T_EQ(filt_laplace(&o, im, 8, 1, &e), ERR_OK);
    for (int y = 1; o && y < 16; y++) {
        for (int x = 1; x < 22; x++) {
            ok8 &= img_get(o, x, y, 0) == 18.0f;  /* 3 x the Laplacian */
        }
    }
    T_CHECK(ok8);
    img_free(o);
    T_EQ(filt_laplace(&o, im, 6, 1, &e), ERR_RANGE);
    T_CHECK(o == NULL);
    img_free(im);
}

static double
tf_sum(const Img *im)
{
    double s = 0;
    for (int i = 0; i < im->w * im->h; i++) {
        s += im->data[i];
    }
    return s;
}

/* With replicate borders the mean is kept exactly (up to rounding) when
 * the margin the kernel reaches is constant; on a general image it is not,
 * but a constant image stays constant. */
static void
smoothing_mean(void)
{
    Err e;
    Img *im = tf_img(64, 48), *n = tf_noise(40, 24, 7), *o = NULL;
    if (!im || !n) {
        img_free(im);
        img_free(n);
        return;
    }
    for (int y = 0; y < 24; y++) {
        for (int x = 0; x < 40; x++) {
            *img_px(im, x + 12, y + 12) = img_get(n, x, y, 0);
        }
    }
    double s0 = tf_sum(im);
    T_EQ(filt_gauss(&o, im, 1.5, 1, &e), ERR_OK);
    if (o) {
        T_NEAR(tf_sum(o), s0, 1e-6 * 64 * 48 * 1000);
        img_free(o);
    }
    T_EQ(filt_lowpass(&o, im, 7, 1, &e), ERR_OK);
    if (o) {
        T_NEAR(tf_sum(o), s0, 1e-6 * 64 * 48 * 1000);
        img_free(o);
    }
    for (int i = 0; i < 64 * 48; i++) {
        im->data[i] = 1234.5f;
    }
    T_EQ(filt_gauss(&o, im, 3.0, 1, &e), ERR_OK);
    if (o) {
        double lo, hi;
        img_range(o, &lo, &hi);
        T_NEAR(lo, 1234.5, 1234.5 * 4e-7);
        T_NEAR(hi, 1234.5, 1234.5 * 4e-7);
        img_free(o);
    }
    T_EQ(filt_highpass(&o, im, 5, 1, &e), ERR_OK);
    if (o) {
        double lo, hi;
        img_range(o, &lo, &hi);
        T_NEAR(lo, 0, 1e-3);
        T_NEAR(hi, 0, 1e-3);
        img_free(o);
    }
    T_EQ(filt_invgauss(&o, im, 2.0, 1.5, 1, &e), ERR_OK);
    if (o) {
        T_NEAR(img_get(o, 30, 20, 0), 1234.5, 1e-3);
        img_free(o);
    }
    img_free(im);
    img_free(n);
}

/* invgauss = in + k (in - gauss), highpass = in - lowpass, pixel by pixel */
static void
sharpen_defs(void)
{
    Err e;
    Img *im = tf_noise(37, 21, 3), *g = NULL, *o = NULL, *l = NULL, *hp = NULL;
    if (!im) {
        return;
    }
    T_EQ(filt_gauss(&g, im, 1.2, 1, &e), ERR_OK);
    T_EQ(filt_invgauss(&o, im, 1.2, 0.7, 1, &e), ERR_OK);
    T_EQ(filt_lowpass(&l, im, 5, 1, &e), ERR_OK);
    T_EQ(filt_highpass(&hp, im, 5, 1, &e), ERR_OK);
    if (g && o && l && hp) {
        double d1 = 0, d2 = 0;
        for (int i = 0; i < 37 * 21; i++) {
            double x = im->data[i];
            d1 = fmax(d1, fabs(o->data[i] - (x + 0.7 * (x - g->data[i]))));
            d2 = fmax(d2, fabs(hp->data[i] - (x - l->data[i])));
        }
        T_NEAR(d1, 0, 1e-3);
        T_NEAR(d2, 0, 1e-4);
        /* box of 5: pixel (10, 10) is the mean of its 5x5 neighbourhood */
        double m = 0;
        for (int y = 8; y <= 12; y++) {
            for (int x = 8; x <= 12; x++) {
                m += img_get(im, x, y, 0);
            }
        }
        T_NEAR(img_get(l, 10, 10, 0), m / 25, 1e-3);
        /* corner: replicate makes (0,0) the weighted mean of the 3x3 corner */
        double c = 0;
        for (int y = -2; y <= 2; y++) {
            for (int x = -2; x <= 2; x++) {
                c += img_get(im, x < 0 ? 0 : x, y < 0 ? 0 : y, 0);
            }
        }
        T_NEAR(img_get(l, 0, 0, 0), c / 25, 1e-3);
    }
    img_free(o);
    T_EQ(filt_invgauss(&o, im, 1.2, INFINITY, 1, &e), ERR_RANGE);
    T_EQ(filt_lowpass(&o, im, 4, 1, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "odd");
    T_EQ(filt_lowpass(&o, im, 0, 1, &e), ERR_RANGE);
    img_free(g);
    img_free(l);
    img_free(hp);
    img_free(im);
}

/* slice k of the fixture as an Img (storage order, no reorientation) */
static Img *
tf_slice(Vol *v, const float *f, int k)
{
    Img *im = tf_img((int)v->dim[0], (int)v->dim[1]);
    if (im) {
        memcpy(im->data, f + (size_t)k * v->dim[0] * v->dim[1],
               v->dim[0] * v->dim[1] * sizeof(float));
    }
    return im;
}

static double
tf_maxdiff(const Img *a, const Img *b)
{
    double d = 0;
    for (int i = 0; i < a->w * a->h; i++) {
        d = fmax(d, fabs((double)a->data[i] - b->data[i]));
    }
    return d;
}

static void
scipy_opencv_agree(void)
{
    Err e;
    Vol *v = NULL;
    T_EQ(vio_read(&v, "tests/data/filt/ct24.mha", NULL, &e), ERR_OK);
    if (!v) {
        return;
    }
    T_EQ(v->dim[0], 24);
    T_EQ(v->dim[2], 9);
    const float *f = vol_values(v, &e);
    Img *in = f ? tf_slice(v, f, 0) : NULL;
    if (!in) {
        vol_unref(v);
        return;
    }
    double lo, hi;
    img_range(in, &lo, &hi);
    T_CHECK(hi - lo > 1000); /* a real edge (bone against soft tissue) */
    /* float tolerance: a few ulps of the largest value (~2000 HU) */
    const double tol = 5e-4;
    struct {
        int slice;
        int op;     /* 0 gauss, 1 sobel x, 2 sobel y, 3 sobel mag, 4 laplace */
    } cases[] = { { 1, 0 }, { 2, 1 }, { 3, 2 }, { 4, 3 }, { 5, 4 }, { 6, 0 }, { 7, 3 }, { 8, 4 } };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        Img *want = tf_slice(v, f, cases[k].slice), *got = NULL;
        int rc = cases[k].op == 0 ? filt_gauss(&got, in, 1.5, 1, &e)
               : cases[k].op == 4 ? filt_laplace(&got, in, 4, 1, &e)
               : filt_sobel(&got, in, cases[k].op == 1 ? FILT_SOBEL_X
                            : cases[k].op == 2 ? FILT_SOBEL_Y : FILT_SOBEL_MAG, 1, &e);
        T_EQ(rc, ERR_OK);
        if (got && want) {
            T_NEAR(tf_maxdiff(got, want), 0, tol);
        }
        img_free(got);
        img_free(want);
    }
    img_free(in);
    vol_unref(v);
}

static bool
tf_same(const Img *a, const Img *b)
{
    return a && b && a->w == b->w && a->h == b->h
        && memcmp(a->data, b->data, (size_t)a->w * (size_t)a->h * sizeof(float)) == 0;
}

typedef int (*TfOp)(Img **o, const Img *in, int th, Err *e);
static int tf_g(Img **o, const Img *in, int th, Err *e) { return filt_gauss(o, in, 1.7, th, e); }
static int tf_b(Img **o, const Img *in, int th, Err *e) { return filt_lowpass(o, in, 5, th, e); }
static int
tf_sm(Img **o, const Img *in, int th, Err *e)
{
    return filt_sobel(o, in, FILT_SOBEL_MAG, th, e);
}
static int
tf_sx(Img **o, const Img *in, int th, Err *e)
{
    return filt_sobel(o, in, FILT_SOBEL_X, th, e);
}
static int tf_l4(Img **o, const Img *in, int th, Err *e) { return filt_laplace(o, in, 4, th, e); }
static int tf_l8(Img **o, const Img *in, int th, Err *e) { return filt_laplace(o, in, 8, th, e); }

/* AVX2 and plain C, one, three and all threads: the same bits. */
static void
paths_identical(void)
{
    Err e;
    TfOp ops[] = { tf_g, tf_b, tf_sm, tf_sx, tf_l4, tf_l8 };
    int sizes[][2] = { { 67, 45 }, { 300, 301 }, { 5, 9 }, { 1, 40 } };
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        Img *im = tf_noise(sizes[s][0], sizes[s][1], 11 + (unsigned)s);
        for (size_t k = 0; im && k < sizeof ops / sizeof ops[0]; k++) {
            Img *a = NULL, *b = NULL, *c = NULL, *d = NULL;
            int old = filt_simd_set(1);
            T_EQ(ops[k](&a, im, 1, &e), ERR_OK);
            filt_simd_set(0);
            T_EQ(filt_simd_active(), 0);
            T_EQ(ops[k](&b, im, 1, &e), ERR_OK);
            filt_simd_set(old);
            T_EQ(ops[k](&c, im, 3, &e), ERR_OK);
            T_EQ(ops[k](&d, im, 0, &e), ERR_OK);
            T_CHECK(tf_same(a, b));
            T_CHECK(tf_same(a, c));
            T_CHECK(tf_same(a, d));
            img_free(a);
            img_free(b);
            img_free(c);
            img_free(d);
        }
        img_free(im);
    }
}

static void
keeps_geometry(void)
{
    Err e;
    Img *im = tf_noise(12, 10, 5), *o = NULL;
    if (!im) {
        return;
    }
    im->spacing[0] = 0.7;
    im->spacing[1] = 1.3;
    im->has_pos = true;
    im->org[2] = -75.5;
    im->ux[0] = 0.7;
    im->uy[1] = -1.3;
    strcpy(im->edge[IMG_EDGE_LEFT], "R");
    strcpy(im->edge[IMG_EDGE_BOTTOM], "P");
    TfOp ops[] = { tf_g, tf_b, tf_sm, tf_l4 };
    for (size_t k = 0; k < sizeof ops / sizeof ops[0]; k++) {
        T_EQ(ops[k](&o, im, 1, &e), ERR_OK);
        if (o) {
            T_NEAR(o->spacing[0], 0.7, 0);
            T_NEAR(o->spacing[1], 1.3, 0);
            T_CHECK(o->has_pos);
            T_NEAR(o->org[2], -75.5, 0);
            T_NEAR(o->uy[1], -1.3, 0);
            T_STREQ(o->edge[IMG_EDGE_LEFT], "R");
            T_STREQ(o->edge[IMG_EDGE_BOTTOM], "P");
            T_EQ(o->nc, 1);
            img_free(o);
        }
    }
    img_free(im);
}

static void
degenerate(void)
{
    Err e;
    Img *o = NULL;
    /* 1x1: smoothing gives the pixel back, edges give 0 */
    Img *one = tf_img(1, 1);
    if (one) {
        one->data[0] = 42.0f;
        T_EQ(filt_gauss(&o, one, 2.0, 1, &e), ERR_OK);
        T_NEAR(o ? o->data[0] : 0, 42.0, 1e-4);
        img_free(o);
        T_EQ(filt_sobel(&o, one, FILT_SOBEL_MAG, 1, &e), ERR_OK);
        T_EQ(o ? o->data[0] : -1, 0);
        img_free(o);
        T_EQ(filt_laplace(&o, one, 8, 1, &e), ERR_OK);
        T_EQ(o ? o->data[0] : -1, 0);
        img_free(o);
        T_EQ(filt_lowpass(&o, one, 9, 1, &e), ERR_OK);
        T_NEAR(o ? o->data[0] : 0, 42.0, 1e-4);
        img_free(o);
        img_free(one);
    }
    /* 1xN and Nx1: a ramp along the long side */
    Img *row = tf_img(9, 1), *col = tf_img(1, 9);
    if (row && col) {
        for (int i = 0; i < 9; i++) {
            row->data[i] = col->data[i] = (float)(2 * i);
        }
        T_EQ(filt_sobel(&o, row, FILT_SOBEL_X, 1, &e), ERR_OK);
        T_EQ(o ? img_get(o, 4, 0, 0) : 0, 16);   /* (1+2+1) x (2 * 2) */
        img_free(o);
        T_EQ(filt_sobel(&o, col, FILT_SOBEL_Y, 1, &e), ERR_OK);
        T_EQ(o ? img_get(o, 0, 4, 0) : 0, 16);
        img_free(o);
        T_EQ(filt_sobel(&o, col, FILT_SOBEL_X, 1, &e), ERR_OK);
        T_EQ(o ? img_get(o, 0, 4, 0) : 1, 0);
        img_free(o);
        T_EQ(filt_laplace(&o, row, 4, 1, &e), ERR_OK);
        T_EQ(o ? img_get(o, 4, 0, 0) : 1, 0);
        T_EQ(o ? img_get(o, 0, 0, 0) : 0, 2);    /* replicate at the end: 2 - 0 */
        img_free(o);
    }
    img_free(row);
    img_free(col);
    /* sigma 0 is a copy; a huge sigma tends to the mean of the corners */
    Img *im = tf_noise(7, 5, 9);
    if (im) {
        T_EQ(filt_gauss(&o, im, 0, 1, &e), ERR_OK);
        T_CHECK(o && memcmp(o->data, im->data, sizeof(float) * 35) == 0);
        img_free(o);
        T_EQ(filt_gauss(&o, im, 1e4, 1, &e), ERR_OK);
        double c = (img_get(im, 0, 0, 0) + img_get(im, 6, 0, 0) + img_get(im, 0, 4, 0)
                    + img_get(im, 6, 4, 0)) / 4;
        T_NEAR(o ? img_get(o, 3, 2, 0) : 0, c, 0.5);
        T_NEAR(o ? img_get(o, 0, 0, 0) : 0, c, 0.5);
        img_free(o);
        T_EQ(filt_gauss(&o, im, FILT_SIGMA_MAX * 2, 1, &e), ERR_RANGE);
        T_CONTAINS(e.msg, "sigma");
        T_EQ(filt_gauss(&o, im, -1, 1, &e), ERR_RANGE);
        T_EQ(filt_gauss(&o, im, NAN, 1, &e), ERR_RANGE);
        T_EQ(filt_lowpass(&o, im, 4001, 1, &e), ERR_OK); /* bigger than the image: fine */
        T_NEAR(o ? img_get(o, 3, 2, 0) : 0, c, 2.0);
        img_free(o);
        img_free(im);
    }
    /* RGB */
    Img *rgb = img_new(4, 4, 3, &e);
    if (rgb) {
        T_EQ(filt_gauss(&o, rgb, 1, 1, &e), ERR_UNSUPPORTED);
        T_CONTAINS(e.msg, "3 channels");
        T_EQ(filt_sobel(&o, rgb, FILT_SOBEL_MAG, 1, &e), ERR_UNSUPPORTED);
        T_EQ(filt_laplace(&o, rgb, 4, 1, &e), ERR_UNSUPPORTED);
        T_CHECK(o == NULL);
        img_free(rgb);
    }
}

/* NaN spreads exactly over the kernel's reach; Inf gives non-finite values
 * there too; everything else stays finite. */
static void
nan_inf(void)
{
    Err e;
    Img *im = tf_noise(25, 23, 4), *o = NULL;
    if (!im) {
        return;
    }
    *img_px(im, 12, 11) = NAN;
    struct {
        TfOp op;
        int reach;
    } cases[] = { { tf_g, 7 }, { tf_b, 2 }, { tf_sm, 1 }, { tf_l4, 1 }, { tf_l8, 1 } };
    for (int pass = 0; pass < 2; pass++) {
        for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
            T_EQ(cases[k].op(&o, im, 1, &e), ERR_OK);
            if (!o) {
                continue;
            }
            int bad = 0;
            for (int y = 0; y < 23; y++) {
                for (int x = 0; x < 25; x++) {
                    int d = abs(x - 12) > abs(y - 11) ? abs(x - 12) : abs(y - 11);
                    bool fin = isfinite(img_get(o, x, y, 0));
                    /* the 4-neighbour stencil misses the diagonal corners, Sobel the
                     * centre itself */
                    bool reached = d <= cases[k].reach
                                   && !(cases[k].op == tf_l4 && abs(x - 12) == 1
                                        && abs(y - 11) == 1)
                                   && !(cases[k].op == tf_sm && d == 0);
                    bad += fin == reached;
                }
            }
            T_EQ(bad, 0);
            img_free(o);
        }
        *img_px(im, 12, 11) = INFINITY;
    }
    img_free(im);
}

void t_filt(void);
void
t_filt(void)
{
    T_RUN(gauss_impulse);
    T_RUN(sobel_ramp);
    T_RUN(laplace_quadratic);
    T_RUN(smoothing_mean);
    T_RUN(sharpen_defs);
    T_RUN(scipy_opencv_agree);
    T_RUN(paths_identical);
    T_RUN(keeps_geometry);
    T_RUN(degenerate);
    T_RUN(nan_inf);
}
