/* Probes (pixel value and gradient, line profiles), histograms of images
 * and masks, and quarter-turn rotation. */
#include <math.h>
#include <string.h>

#include "alg/hist.h"
#include "alg/probe.h"
#include "alg/rot.h"
#include "t.h"

/* f = 3x - 2y + 10 on a w x h grid, spacing 0.5 x 2 mm */
static Img *
tp_ramp(int w, int h)
{
    Err e;
    Img *im = img_new(w, h, 1, &e);
    T_CHECK(im != NULL);
    for (int y = 0; im && y < h; y++) {
        for (int x = 0; x < w; x++) {
            *img_px(im, x, y) = (float)(3 * x - 2 * y + 10);
        }
    }
    if (im) {
        im->spacing[0] = 0.5;
        im->spacing[1] = 2.0;
    }
    return im;
}

static void
point_gradient(void)
{
    Err e;
    Img *im = tp_ramp(10, 8);
    if (!im) {
        return;
    }
    ProbePoint p;
    T_EQ(probe_point(&p, im, 4, 3, &e), ERR_OK);
    T_NEAR(p.value, 3 * 4 - 6 + 10, 0);
    T_CHECK(p.mm);
    T_NEAR(p.gx, 3 / 0.5, 1e-12);      /* per mm */
    T_NEAR(p.gy, -2 / 2.0, 1e-12);
    T_NEAR(p.mag, sqrt(37.0), 1e-12);
    T_NEAR(p.angle_deg, atan2(1.0, 6.0) * 180 / M_PI, 1e-9); /* rises up-right on screen */
    T_EQ(probe_point(&p, im, 0, 7, &e), ERR_OK);  /* one-sided at the corner: same slope */
    T_NEAR(p.gx, 6, 1e-12);
    T_NEAR(p.gy, -1, 1e-12);
    im->spacing[0] = 0;
    T_EQ(probe_point(&p, im, 4, 3, &e), ERR_OK);
    T_CHECK(!p.mm);
    T_NEAR(p.gx, 3, 1e-12);            /* per pixel */
    T_EQ(probe_point(&p, im, 10, 3, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "outside the 10x8 image");
    T_EQ(probe_point(&p, im, -1, 0, &e), ERR_RANGE);
    img_free(im);
    Img *one = tp_ramp(1, 1);
    if (one) {
        T_EQ(probe_point(&p, one, 0, 0, &e), ERR_OK);
        T_NEAR(p.value, 10, 0);
        T_NEAR(p.mag, 0, 0);
        img_free(one);
    }
}

static void
profile_line(void)
{
    Err e;
    Img *im = tp_ramp(10, 8);
    if (!im) {
        return;
    }
    ProbeProfile pr;
    /* 3-4-5 triangle in pixels: (1,1) -> (4,5) */
    T_EQ(probe_profile(&pr, im, 1, 1, 4, 5, 0, &e), ERR_OK);
    T_EQ(pr.n, 6);                     /* ceil(5) + 1 */
    T_CHECK(pr.mm);
    T_NEAR(pr.length, sqrt(1.5 * 1.5 + 8.0 * 8.0), 1e-12);
    T_NEAR(pr.t[5], pr.length, 1e-12);
    int ok = 1;
    for (int i = 0; i < pr.n; i++) {
        /* bilinear is exact on a linear ramp */
        ok &= fabs(pr.v[i] - (3 * pr.x[i] - 2 * pr.y[i] + 10)) < 1e-9;
    }
    T_CHECK(ok);
    T_NEAR(pr.x[2], 1 + 3 * 0.4, 1e-12);
    probe_profile_free(&pr);
    /* outside the image: NaN there, numbers inside */
    T_EQ(probe_profile(&pr, im, -2, 0, 2, 0, 5, &e), ERR_OK);
    T_CHECK(isnan(pr.v[0]) && isnan(pr.v[1]));
    T_NEAR(pr.v[2], 10, 1e-12);
    T_NEAR(pr.v[4], 16, 1e-12);
    probe_profile_free(&pr);
    /* a NaN pixel is not pulled in by a zero weight */
    *img_px(im, 6, 2) = NAN;
    T_EQ(probe_profile(&pr, im, 5, 2, 5, 6, 3, &e), ERR_OK);
    T_CHECK(isfinite(pr.v[0]) && isfinite(pr.v[2]));
    probe_profile_free(&pr);
    T_EQ(probe_profile(&pr, im, 0, 0, 3, 0, 1, &e), ERR_RANGE);
    T_EQ(probe_profile(&pr, im, 0, 0, NAN, 0, 0, &e), ERR_RANGE);
    T_EQ(probe_profile(&pr, im, 2, 2, 2, 2, 0, &e), ERR_OK); /* zero length */
    T_EQ(pr.n, 2);
    T_NEAR(pr.length, 0, 0);
    probe_profile_free(&pr);
    img_free(im);
}

static void
histogram(void)
{
    Err e;
    Img *im = tp_ramp(10, 4);   /* values 4 .. 37 */
    if (!im) {
        return;
    }
    Hist h;
    T_EQ(hist_img(&h, im, NULL, 4, NAN, NAN, &e), ERR_OK);
    T_NEAR(h.lo, 4, 0);
    T_NEAR(h.hi, 37, 0);
    T_EQ(h.n, 40);
    T_EQ(h.count[0] + h.count[1] + h.count[2] + h.count[3], 40);
    T_EQ(h.count[3] > 0, 1);           /* the maximum lands in the last bin */
    double m = 0;
    for (int i = 0; i < 40; i++) {
        m += im->data[i];
    }
    T_NEAR(h.mean, m / 40, 1e-12);
    T_NEAR(h.min, 4, 0);
    T_NEAR(h.max, 37, 0);
    T_NEAR(hist_bin_edge(&h, 4), 37, 0);
    T_NEAR(hist_bin_centre(&h, 0), 4 + 33.0 / 8, 1e-12);
    hist_free(&h);
    /* fixed range: below / above; the mask picks row 0 (values 16, 19, ... 37) */
    uint8_t mask[40] = { 0 };
    memset(mask, 1, 10);
    im->data[0] = NAN;
    im->data[1] = INFINITY;
    T_EQ(hist_img(&h, im, mask, 3, 15, 30, &e), ERR_OK);
    T_EQ(h.n, 8);
    T_EQ(h.n_nan, 1);
    T_EQ(h.n_inf, 1);
    T_EQ(h.n_below, 0);                /* 10 and 13 were replaced by NaN, Inf */
    T_EQ(h.n_above, 3);                /* 31, 34, 37 */
    T_EQ(h.count[0], 2);               /* 16, 19 */
    T_EQ(h.count[1], 1);               /* 22 */
    T_EQ(h.count[2], 2);               /* 25, 28 */
    T_EQ(h.n_in, 5);
    hist_free(&h);
    /* the value hi itself counts in the last bin */
    T_EQ(hist_img(&h, im, mask, 3, 16, 28, &e), ERR_OK);
    T_EQ(h.count[2], 2);
    hist_free(&h);
    /* one value; no pixel selected; bad arguments */
    for (int i = 0; i < 40; i++) {
        im->data[i] = 5;
    }
    T_EQ(hist_img(&h, im, NULL, 10, NAN, NAN, &e), ERR_OK);
    T_NEAR(h.lo, 4.5, 0);
    T_EQ(h.count[5], 40);
    hist_free(&h);
    memset(mask, 0, sizeof mask);
    T_EQ(hist_img(&h, im, mask, 10, NAN, NAN, &e), ERR_OK);
    T_EQ(h.n, 0);
    T_CHECK(isnan(h.mean));
    hist_free(&h);
    T_EQ(hist_img(&h, im, NULL, 0, NAN, NAN, &e), ERR_RANGE);
    T_EQ(hist_img(&h, im, NULL, 10, 5, 5, &e), ERR_RANGE);
    T_EQ(hist_img(&h, im, NULL, 10, 6, 5, &e), ERR_RANGE);
    img_free(im);
}

static void
rotation(void)
{
    Err e;
    Img *im = tp_ramp(3, 2), *o = NULL;
    if (!im) {
        return;
    }
    im->has_pos = true;
    im->org[0] = 100;
    im->ux[0] = 0.5;
    im->uy[1] = 2.0;
    strcpy(im->edge[IMG_EDGE_LEFT], "R");
    strcpy(im->edge[IMG_EDGE_RIGHT], "L");
    strcpy(im->edge[IMG_EDGE_TOP], "A");
    strcpy(im->edge[IMG_EDGE_BOTTOM], "P");
    for (int k = -1; k <= 4; k++) {
        T_EQ(rot_quarter(&o, im, k, &e), ERR_OK);
        if (!o) {
            continue;
        }
        int kk = ((k % 4) + 4) % 4;
        T_EQ(o->w, kk % 2 ? 2 : 3);
        T_NEAR(o->spacing[0], kk % 2 ? 2.0 : 0.5, 0);
        /* every pixel keeps its patient position: find it in the input */
        int ok = 1;
        for (int y = 0; y < o->h; y++) {
            for (int x = 0; x < o->w; x++) {
                double px = o->org[0] + x * o->ux[0] + y * o->uy[0];
                double py = o->org[1] + x * o->ux[1] + y * o->uy[1];
                int sx = (int)lround((px - 100) / 0.5), sy = (int)lround(py / 2.0);
                ok &= sx >= 0 && sx < 3 && sy >= 0 && sy < 2
                      && img_get(im, sx, sy, 0) == img_get(o, x, y, 0);
            }
        }
        T_CHECK(ok);
        img_free(o);
    }
    T_EQ(rot_quarter(&o, im, 1, &e), ERR_OK);
    if (o) {
        /* counterclockwise: the top-right corner (2, 0) goes to the top-left */
        T_EQ(img_get(o, 0, 0, 0), img_get(im, 2, 0, 0));
        T_EQ(img_get(o, 0, 2, 0), img_get(im, 0, 0, 0));
        T_STREQ(o->edge[IMG_EDGE_TOP], "L");
        T_STREQ(o->edge[IMG_EDGE_LEFT], "A");
        T_STREQ(o->edge[IMG_EDGE_BOTTOM], "R");
        img_free(o);
    }
    T_EQ(rot_quarter(&o, im, -1, &e), ERR_OK);
    if (o) {
        T_EQ(img_get(o, 0, 0, 0), img_get(im, 0, 1, 0));
        T_STREQ(o->edge[IMG_EDGE_TOP], "R");
        img_free(o);
    }
    img_free(im);
    Img *rgb = img_new(2, 1, 3, &e);
    if (rgb) {
        rgb->data[3] = 7;
        T_EQ(rot_quarter(&o, rgb, 1, &e), ERR_OK);
        T_EQ(o ? o->nc : 0, 3);
        T_EQ(o ? img_get(o, 0, 0, 0) : 0, 7);
        img_free(o);
        img_free(rgb);
    }
}

void t_probe(void);
void
t_probe(void)
{
    T_RUN(point_gradient);
    T_RUN(profile_line);
    T_RUN(histogram);
    T_RUN(rotation);
}
