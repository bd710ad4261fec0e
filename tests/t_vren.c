/* t_vren.c - ray-cast volume rendering: mip, compositing, cuts, skipping, errors. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../src/alg/phantom.h"
#include "../src/alg/tf.h"
#include "../src/alg/vren.h"
#include "../src/alg/vren_acc.h"
#include "t.h"

static const float T_WHITE[3] = { 200, 200, 200 };

static Vol *
vren_sphere(int n)
{
    Err e;
    err_clear(&e);
    Vol *v = NULL;
    phantom_make(&v, PHANTOM_SPHERE, n, 1.0, NULL, &e);
    return v;
}

static Vol *
vren_const(int n, float val)
{
    Err e;
    err_clear(&e);
    size_t d[3] = { (size_t)n, (size_t)n, (size_t)n };
    Vol *v = vol_new(VOL_F32, d, "const", &e);
    if (v) {
        float *f = v->data;
        for (size_t i = 0; i < vol_count(v); i++) {
            f[i] = val;
        }
    }
    return v;
}

static void
vren_mip_opts(VrenOpts *o, int w)
{
    vren_opts_default(o);
    o->tf.mode = TF_MIP;
    o->tf.lo = -20;
    o->tf.hi = 20;
    o->view.w = o->view.h = w;
    o->threads = 2;
}

static void
mip_sphere_analytic(void)
{
    Vol *v = vren_sphere(41);
    T_CHECK(v != NULL);
    VrenOpts o;
    vren_mip_opts(&o, 65);
    o.step = 0.25;
    Img *im = NULL, *dp = NULL;
    Err e;
    err_clear(&e);
    T_EQ(vren_render(&im, &dp, v, &o, NULL, &e), ERR_OK);
    T_EQ(im->w, 65);
    T_EQ(im->h, 65);
    T_EQ(im->nc, 1);
    double R = 0.35 * 41;
    /* the central ray runs along a grid line through the centre voxel: the
     * interpolant is piecewise linear with slope 1, so within step / 2 */
    T_NEAR(*img_px(im, 32, 32), R, 0.125 + 1e-6);
    /* its depth: the centre is at the camera's look-at depth */
    Camera cam;
    T_EQ(vren_camera(&cam, v, &o.view, &e), ERR_OK);
    T_NEAR(*img_px(dp, 32, 32), cam.dist, 0.25);
    /* every pixel: the max along its ray is R - (distance of the ray from the
     * centre), within the trilinear error of the cone (< 1 voxel) */
    double worst = 0;
    int nchk = 0;
    for (int y = 0; y < 65; y += 4) {
        for (int x = 0; x < 65; x += 4) {
            double o3[3], d3[3];
            camera_ray(&cam, x + 0.5, y + 0.5, o3, d3);
            double t = -(o3[0] * d3[0] + o3[1] * d3[1] + o3[2] * d3[2]);
            double q[3] = { o3[0] + t * d3[0], o3[1] + t * d3[1], o3[2] + t * d3[2] };
            double r = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
            float got = *img_px(im, x, y);
            if (r < 19.5 && !isnan(got)) {
                double err = fabs(got - (R - r));
                worst = err > worst ? err : worst;
                nchk++;
            }
        }
    }
    T_CHECK(nchk > 40);
    T_CHECK(worst < 0.9);
    /* zoom 0.5: corner rays miss the volume: NaN in mip */
    img_free(im);
    img_free(dp);
    o.view.zoom = 0.5;
    T_EQ(vren_render(&im, NULL, v, &o, NULL, &e), ERR_OK);
    T_CHECK(isnan(*img_px(im, 0, 0)));
    T_CHECK(isnan(*img_px(im, 64, 64)));
    T_CHECK(!isnan(*img_px(im, 32, 32)));
    img_free(im);
    vol_unref(v);
}

static void
slab_closed_form(void)
{
    /* a constant volume whose value is the isovalue: zero gradient, so every
     * sample has opacity a; a ray along an axis crosses n mm of it */
    int n = 20;
    Vol *v = vren_const(n, 100);
    VrenOpts o;
    vren_opts_default(&o);
    tf_surface(&o.tf, 100, 1.0, 0.05, T_WHITE);
    o.shading = false;
    o.ert = 2;
    o.view.w = o.view.h = 33;
    o.threads = 1;
    double steps[3] = { 1.0, 0.5, 0.3 };
    double a_at[3];
    for (int s = 0; s < 3; s++) {
        o.step = steps[s];
        Img *im = NULL, *dp = NULL;
        Err e;
        err_clear(&e);
        T_EQ(vren_render(&im, &dp, v, &o, NULL, &e), ERR_OK);
        double A = *img_px(im, 16, 16) / 200.0;
        /* A = 1 - (1 - a)^(N step / step0): N must come out a whole number
         * of samples, the number across the n mm (n / step +- 1) */
        double neff = log(1 - A) / (log(1 - 0.05) * steps[s]);
        double nint = floor(neff + 0.5);
        T_NEAR(neff, nint, 2e-3);
        T_CHECK(nint >= n / steps[s] - 1 && nint <= n / steps[s] + 1);
        a_at[s] = A;
        /* no NaN anywhere (zero gradient), outputs are exact size */
        for (int i = 0; i < 33 * 33 * 3; i++) {
            T_CHECK(isfinite(im->data[i]));
            if (!isfinite(im->data[i])) {
                break;
            }
        }
        img_free(im);
        img_free(dp);
    }
    /* step independence: 1 - 0.95^20 = 0.6415; one sample more or less is
     * a change of at most step / step0 * a */
    for (int s = 0; s < 3; s++) {
        T_NEAR(a_at[s], 1 - pow(0.95, n), 0.05 * steps[s] * 0.4 + 1e-3);
    }
    vol_unref(v);
}

static void
shaded_const_no_nan(void)
{
    Vol *v = vren_const(12, 7);
    VrenOpts o;
    vren_opts_default(&o);
    tf_surface(&o.tf, 7, 1.0, 1.0, T_WHITE);
    o.view.w = 20;
    o.view.h = 10;
    o.view.az = 33;
    o.view.el = 21;
    Img *im = NULL, *dp = NULL;
    Err e;
    err_clear(&e);
    T_EQ(vren_render(&im, &dp, v, &o, NULL, &e), ERR_OK);
    T_EQ(im->w, 20);
    T_EQ(im->h, 10);
    int bad = 0;
    for (int i = 0; i < 20 * 10 * 3; i++) {
        bad += !isfinite(im->data[i]);
    }
    T_EQ(bad, 0);
    /* opacity 1 everywhere: the first face; facing the viewer (no normal):
     * 200 * (ambient + diffuse n.l) + specular */
    T_CHECK(*img_px(im, 10, 5) > 100);
    T_CHECK(isfinite(*img_px(dp, 10, 5)));
    img_free(im);
    img_free(dp);
    /* an empty transfer function renders black */
    o.tf.t[0].opacity = 0;
    T_EQ(vren_render(&im, NULL, v, &o, NULL, &e), ERR_OK);
    float mx = 0;
    for (int i = 0; i < 20 * 10 * 3; i++) {
        mx = im->data[i] > mx ? im->data[i] : mx;
    }
    T_EQ(mx, 0);
    img_free(im);
    vol_unref(v);
}

static void
miss_graze_background(void)
{
    Vol *v = vren_sphere(24);
    VrenOpts o;
    vren_opts_default(&o);
    tf_surface(&o.tf, 0, 1.5, 1.0, T_WHITE);
    o.bg[0] = 10;
    o.bg[1] = 20;
    o.bg[2] = 30;
    o.view.w = o.view.h = 40;
    o.view.zoom = 0.5;
    Img *im = NULL;
    Err e;
    err_clear(&e);
    /* straight down each axis too */
    double az[3] = { 0, 90, 0 }, el[3] = { 0, 0, 90 };
    for (int k = 0; k < 3; k++) {
        o.view.az = az[k];
        o.view.el = el[k];
        T_EQ(vren_render(&im, NULL, v, &o, NULL, &e), ERR_OK);
        T_NEAR(img_px(im, 0, 0)[0], 10, 0);
        T_NEAR(img_px(im, 0, 0)[2], 30, 0);
        T_NEAR(img_px(im, 39, 20)[1], 20, 0);
        T_CHECK(img_px(im, 20, 20)[0] > 30);
        img_free(im);
    }
    vol_unref(v);
}

static bool
img_same(const Img *a, const Img *b)
{
    size_t n = (size_t)a->w * (size_t)a->h * (size_t)a->nc;
    if (a->w != b->w || a->h != b->h || a->nc != b->nc) {
        return false;
    }
    for (size_t i = 0; i < n; i++) {
        if (!(a->data[i] == b->data[i] || (isnan(a->data[i]) && isnan(b->data[i])))) {
            return false;
        }
    }
    return true;
}

static void
skip_and_threads_exact(void)
{
    Err e;
    err_clear(&e);
    Vol *v = NULL;
    T_EQ(phantom_make(&v, PHANTOM_SHEPP_LOGAN, 48, 1.0, NULL, &e), ERR_OK);
    VrenOpts o;
    vren_opts_default(&o);
    o.view.w = o.view.h = 48;
    o.view.az = 30;
    o.view.el = 20;
    o.tf.mode = TF_TRANSPARENT;
    o.tf.n = 0;
    for (int m = 0; m < 3; m++) {
        if (m == 0) {
            tf_surface(&o.tf, 0.5, 1.5, 1.0, T_WHITE);
        } else if (m == 1) {
            memset(&o.tf, 0, sizeof o.tf);
            o.tf.mode = TF_TRANSPARENT;
            o.tf.n = 3;
            o.tf.t[0].value = 0.1;
            o.tf.t[1].value = 0.3;
            o.tf.t[1].opacity = 0.3;
            o.tf.t[2].value = 1.1;
            o.tf.t[2].opacity = 0.6;
            for (int i = 0; i < 3; i++) {
                memcpy(o.tf.t[i].rgb, T_WHITE, sizeof T_WHITE);
            }
            o.tf.grad_ref = 0.1;
            o.tf.lo = 0;
            o.tf.hi = 1;
        } else {
            o.tf.mode = TF_MIP;
        }
        Img *a = NULL, *b = NULL, *c = NULL;
        o.no_skip = false;
        o.threads = 1;
        T_EQ(vren_render(&a, NULL, v, &o, NULL, &e), ERR_OK);
        o.no_skip = true;
        T_EQ(vren_render(&b, NULL, v, &o, NULL, &e), ERR_OK);
        o.no_skip = false;
        o.threads = 5;
        T_EQ(vren_render(&c, NULL, v, &o, NULL, &e), ERR_OK);
        T_CHECK(img_same(a, b));
        T_CHECK(img_same(a, c));
        img_free(a);
        img_free(b);
        img_free(c);
    }
    vol_unref(v);
}

static void
cut_blocks(void)
{
    int n = 31;
    Vol *v = vren_sphere(n);
    VrenOpts o;
    vren_opts_default(&o);
    tf_surface(&o.tf, 0, 1.5, 1.0, T_WHITE);
    o.tf.lo = 0;
    o.tf.hi = 20;
    o.shading = false;
    o.view.w = o.view.h = 63;
    Img *full = NULL, *im = NULL;
    Err e;
    err_clear(&e);
    T_EQ(vren_render(&full, NULL, v, &o, NULL, &e), ERR_OK);
    /* az 0: rays run along -y, screen x = -patient x.  Cut away voxels
     * x 0..14 (the patient's right half: the screen's left half) fully in y, z */
    VrenCut cut;
    double lo[3] = { 0, 0, 0 }, hi[3] = { 14, n - 1, n - 1 };
    vren_cut_voxels(&cut, v, lo, hi);
    o.cuts = &cut;
    o.n_cuts = 1;
    T_EQ(vren_render(&im, NULL, v, &o, NULL, &e), ERR_OK);
    Camera cam;
    T_EQ(vren_camera(&cam, v, &o.view, &e), ERR_OK);
    int cut_px = 0, same_px = 0;
    for (int x = 0; x < 63; x++) {
        double p[3] = { 0 }, q[3];
        /* patient x of the column */
        double ow[3], d[3];
        camera_ray(&cam, x + 0.5, 31.5, ow, d);
        (void)p;
        (void)q;
        double vx = ow[0] + 15.0;   /* voxel index x */
        float got = img_px(im, x, 31)[0];
        if (vx < 14.4) {
            /* only through the cut: background */
            T_EQ(got, 0);
            cut_px++;
        } else if (vx > 15.5) {
            T_EQ(got, img_px(full, x, 31)[0]);
            same_px++;
        }
    }
    T_CHECK(cut_px > 10 && same_px > 10);
    img_free(im);
    /* a cut of the front half (anterior, y 16..30): rays through the centre
     * meet the wall at y = 15.5, where the value is R - |p| > 0: opaque grey */
    double lo2[3] = { 0, 16, 0 }, hi2[3] = { n - 1, n - 1, n - 1 };
    vren_cut_voxels(&cut, v, lo2, hi2);
    T_EQ(vren_render(&im, NULL, v, &o, NULL, &e), ERR_OK);
    float w = img_px(im, 31, 31)[0];
    /* the wall sample is the first after y index 16 - 0.5; value about R - 0.5 */
    double R = 0.35 * n;
    T_NEAR(w, 255 * (R - 0.5) / 20, 255 * 0.6 / 20);
    T_CHECK(w != img_px(full, 31, 31)[0]);
    img_free(im);
    /* a cut covering everything: background */
    double lo3[3] = { -5, -5, -5 }, hi3[3] = { 40, 40, 40 };
    vren_cut_voxels(&cut, v, lo3, hi3);
    T_EQ(vren_render(&im, NULL, v, &o, NULL, &e), ERR_OK);
    float mx = 0;
    for (int i = 0; i < 63 * 63 * 3; i++) {
        mx = im->data[i] > mx ? im->data[i] : mx;
    }
    T_EQ(mx, 0);
    img_free(im);
    /* an oriented box (45 degrees about z) through the centre */
    const double axes[3][3] = { { 1, 1, 0 }, { -1, 1, 0 }, { 0, 0, 1 } };
    double c0[3] = { 0, 0, 0 }, half[3] = { 4, 100, 4 };
    T_EQ(vren_cut_box(&cut, c0, axes, half, &e), ERR_OK);
    T_EQ(vren_render(&im, NULL, v, &o, NULL, &e), ERR_OK);
    T_CHECK(img_px(im, 31, 31)[0] != img_px(full, 31, 31)[0]);
    T_EQ(img_px(im, 5, 5)[0], img_px(full, 5, 5)[0]);
    img_free(im);
    half[0] = 0;
    T_EQ(vren_cut_box(&cut, c0, axes, half, &e), ERR_RANGE);
    img_free(full);
    vol_unref(v);
}

static void
cancel_and_errors(void)
{
    Vol *v = vren_sphere(16);
    VrenOpts o;
    vren_opts_default(&o);
    o.view.w = o.view.h = 32;
    Progress pg;
    progress_init(&pg, 0);
    progress_cancel(&pg);
    Img *im = (Img *)1, *dp = (Img *)1;
    Err e;
    err_clear(&e);
    /* a cancel set before the start (or by another thread) stops it: no output */
    T_EQ(vren_render(&im, &dp, v, &o, &pg, &e), ERR_CANCELLED);
    T_CHECK(im == NULL && dp == NULL);
    progress_init(&pg, 0);
    T_EQ(vren_render(&im, &dp, v, &o, &pg, &e), ERR_OK);
    /* 32 x 32 pixels: four 16 x 16 tiles */
    T_EQ(atomic_load(&pg.done), 4);
    T_EQ(atomic_load(&pg.total), 4);
    img_free(im);
    img_free(dp);
    o.step = -1;
    T_EQ(vren_render(&im, NULL, v, &o, NULL, &e), ERR_RANGE);
    T_CHECK(im == NULL);
    o.step = 1e-6;
    T_EQ(vren_render(&im, NULL, v, &o, NULL, &e), ERR_RANGE);
    o.step = 0;
    o.preview = 0;
    T_EQ(vren_render(&im, NULL, v, &o, NULL, &e), ERR_RANGE);
    o.preview = 1;
    o.view.w = 0;
    T_EQ(vren_render(&im, NULL, v, &o, NULL, &e), ERR_RANGE);
    o.view.w = 32;
    o.tf.t[0].width = 0;
    T_EQ(vren_render(&im, NULL, v, &o, NULL, &e), ERR_RANGE);
    vol_unref(v);
}

static void
tf_levoy(void)
{
    Tf tf;
    tf_surface(&tf, 100, 2.0, 0.8, T_WHITE);
    float rgb[3];
    /* a = 0.8 (1 - |100 - f| / (r |g|)) */
    T_NEAR(tf_classify(&tf, 100, 5, rgb), 0.8, 1e-12);
    T_NEAR(tf_classify(&tf, 105, 5, rgb), 0.8 * 0.5, 1e-12);
    T_NEAR(tf_classify(&tf, 89, 5, rgb), 0, 1e-12);
    T_NEAR(tf_classify(&tf, 100, 0, rgb), 0.8, 1e-12);
    T_NEAR(tf_classify(&tf, 100.5, 0, rgb), 0, 1e-12);
    T_CHECK(tf_may_show(&tf, 80, 95, 5));
    T_CHECK(!tf_may_show(&tf, 80, 89, 5));
    Err e;
    err_clear(&e);
    for (int i = 0; tf_preset_names[i]; i++) {
        T_EQ(tf_preset(&tf, tf_preset_names[i], true, -1000, 2000, &e), ERR_OK);
        T_EQ(tf_check(&tf, &e), ERR_OK);
        T_EQ(tf_preset(&tf, tf_preset_names[i], false, 0, 255, &e), ERR_OK);
        T_EQ(tf_check(&tf, &e), ERR_OK);
    }
    T_EQ(tf_preset(&tf, "liver", true, 0, 1, &e), ERR_USAGE);
    tf_preset(&tf, "brain", false, 0, 200, &e);
    /* transparent: linear between tissues, times min(1, |g| / grad_ref), times
     * the ceiling clamp(2 - 2 |g| / grad_max, 0, 1); MRI brain at vmax 200:
     * tissues 56 (0), 70 (0.35), 82 (0.35), 92 (0), grad_ref 8, grad_max 24 */
    T_NEAR(tf.grad_ref, 8, 1e-12);
    T_NEAR(tf.grad_max, 24, 1e-12);
    double f = 63;           /* halfway between 56 (0) and 70 (0.35) */
    T_NEAR(tf_classify(&tf, f, 12, rgb), 0.175, 1e-9);
    T_NEAR(tf_classify(&tf, f, 0.5 * tf.grad_ref, rgb), 0.0875, 1e-9);
    T_NEAR(tf_classify(&tf, f, 18, rgb), 0.0875, 1e-9);
    T_NEAR(tf_classify(&tf, f, 1e9, rgb), 0, 0);
    T_NEAR(tf_classify(&tf, 76, 12, rgb), 0.35, 1e-9);
    T_NEAR(tf_classify(&tf, 100, 12, rgb), 0, 0);   /* the scalp range */
    T_NEAR(tf_classify(&tf, f, 0, rgb), 0, 0);
    tf.grad_max = -1;
    T_EQ(tf_check(&tf, &e), ERR_RANGE);
}

/* Largest difference of two images of the same size (inf when not). */
static double
vren_maxdiff(const Img *a, const Img *b)
{
    if (!a || !b || a->w != b->w || a->h != b->h || a->nc != b->nc) {
        return INFINITY;
    }
    double m = 0;
    for (size_t i = 0; i < (size_t)a->w * (size_t)a->h * (size_t)a->nc; i++) {
        double d = fabs((double)a->data[i] - (double)b->data[i]);
        m = d > m ? d : m;
    }
    return m;
}

/* The per-volume bricks with the gradient cache: skipping (brick jumps and
 * the active-brick hull clip) on/off and 1 vs 3 threads identical, on tiles
 * that do not divide the picture; the cached gradients within 0.5 grey of
 * the per-sample ones. */
static void
cached_bricks_exact(void)
{
    Err e;
    err_clear(&e);
    Vol *v = NULL;
    T_EQ(phantom_make(&v, PHANTOM_SHEPP_LOGAN, 40, 1.0, NULL, &e), ERR_OK);
    VrenBricks *bg = NULL, *bn = NULL;
    T_EQ(vren_bricks_new(&bg, v, &e), ERR_OK);
    T_EQ(vren_bricks_make(&bn, v, false, &e), ERR_OK);
    VrenOpts o;
    vren_opts_default(&o);
    o.view.w = 37;
    o.view.h = 29;
    o.view.az = 35;
    o.view.el = -25;
    for (int m = 0; m < 2; m++) {
        if (m == 0) {
            tf_surface(&o.tf, 0.25, 1.5, 1.0, T_WHITE);
        } else {
            T_EQ(tf_preset(&o.tf, "brain", false, 0, 1, &e), ERR_OK);
        }
        Img *a = NULL, *b = NULL, *c = NULL, *d = NULL, *f = NULL;
        o.bricks = bg;
        o.threads = 1;
        o.no_skip = false;
        T_EQ(vren_render(&a, NULL, v, &o, NULL, &e), ERR_OK);
        o.no_skip = true;
        T_EQ(vren_render(&b, NULL, v, &o, NULL, &e), ERR_OK);
        o.no_skip = false;
        o.threads = 3;
        T_EQ(vren_render(&c, NULL, v, &o, NULL, &e), ERR_OK);
        o.bricks = bn;
        T_EQ(vren_render(&d, NULL, v, &o, NULL, &e), ERR_OK);
        o.bricks = NULL;
        T_EQ(vren_render(&f, NULL, v, &o, NULL, &e), ERR_OK);
        T_CHECK(img_same(a, b));
        T_CHECK(img_same(a, c));
        T_CHECK(img_same(d, f));
        T_CHECK(vren_maxdiff(a, d) < 0.5);
        /* something is drawn: not all background */
        double sum = 0;
        for (size_t i = 0; a && i < (size_t)a->w * (size_t)a->h * 3; i++) {
            sum += a->data[i];
        }
        T_CHECK(sum > 1000);
        img_free(a);
        img_free(b);
        img_free(c);
        img_free(d);
        img_free(f);
    }
    vren_bricks_free(bg);
    vren_bricks_free(bn);
    vol_unref(v);
}

/* The step from an accuracy target: on Shepp-Logan at 256 x 256 (the
 * estimate sees 1 ray in 2 x 2), the step chosen keeps the true error of the
 * full picture (against its own full reference) near the target, a tighter
 * target never gives a larger step, and the estimate's curve falls with the
 * step.  Bad targets are refused. */
static void
step_for_error(void)
{
    Err e;
    err_clear(&e);
    Vol *v = NULL;
    T_EQ(phantom_make(&v, PHANTOM_SHEPP_LOGAN, 48, 1.0, NULL, &e), ERR_OK);
    VrenBricks *br = NULL;
    T_EQ(vren_bricks_new(&br, v, &e), ERR_OK);
    VrenOpts o;
    vren_opts_default(&o);
    tf_surface(&o.tf, 0.25, 1.5, 1.0, T_WHITE);
    o.view.w = o.view.h = 256;
    o.view.az = 30;
    o.view.el = 20;
    o.bricks = br;
    Img *ref = NULL;
    o.step = 1.0 / 16;
    T_EQ(vren_render(&ref, NULL, v, &o, NULL, &e), ERR_OK);
    double prev = INFINITY;
    const double targets[] = { 4, 2, 1, 0.5 };
    for (size_t i = 0; i < sizeof targets / sizeof targets[0]; i++) {
        VrenAcc a;
        T_EQ(vren_step_for_error(&a, v, &o, targets[i], NULL, &e), ERR_OK);
        T_EQ(a.rays_k, 2);
        T_CHECK(a.met);
        T_CHECK(a.rmse <= targets[i]);
        T_CHECK(a.step <= prev);
        prev = a.step;
        for (int k = 1; k < a.n; k++) {
            T_CHECK(a.steps[k] < a.steps[k - 1]);
        }
        /* the coarser candidates all missed the target */
        for (int k = 0; k + 1 < a.n; k++) {
            T_CHECK(a.errs[k] > targets[i]);
        }
        Img *im = NULL;
        o.step = a.step;
        T_EQ(vren_render(&im, NULL, v, &o, NULL, &e), ERR_OK);
        double truth = vren_rmse(im, ref, &o.tf);
        printf("  vren: target %.2f: step %.4g, estimate %.3f, full picture %.3f\n", targets[i],
               a.step, a.rmse, truth);
        T_CHECK(truth <= 1.5 * targets[i]);
        img_free(im);
    }
    VrenAcc a;
    T_EQ(vren_step_for_error(&a, v, &o, 0, NULL, &e), ERR_RANGE);
    T_EQ(vren_step_for_error(&a, v, &o, NAN, NULL, &e), ERR_RANGE);
    img_free(ref);
    vren_bricks_free(br);
    vol_unref(v);
}

/* The fast loops (per-volume bricks with the gradient cache) against the
 * general one (bricks without it) where rays run along faces and edges:
 * views straight down each axis, oblique and perspective views, on
 * Shepp-Logan and on a non-cubic, anisotropic, mirrored volume (the
 * border bricks' clamping, the brick walk's last bricks).  Within float
 * rounding of each other (no seam at brick or tile borders: 1 and 4
 * threads identical), no NaN in composite pictures, mip's misses the same. */
static void
fast_path_edges(void)
{
    Err e;
    err_clear(&e);
    Vol *vols[2] = { NULL, NULL };
    T_EQ(phantom_make(&vols[0], PHANTOM_SHEPP_LOGAN, 40, 1.0, NULL, &e), ERR_OK);
    size_t dims[3] = { 23, 31, 17 };
    vols[1] = vol_new(VOL_F32, dims, "blob", &e);
    T_CHECK(vols[1] != NULL);
    if (!vols[0] || !vols[1]) {
        vol_unref(vols[0]);
        vol_unref(vols[1]);
        return;
    }
    float *fv = vols[1]->data;
    for (size_t z = 0; z < dims[2]; z++) {
        for (size_t y = 0; y < dims[1]; y++) {
            for (size_t x = 0; x < dims[0]; x++) {
                double dx = (x - 11.0) / 9, dy = (y - 15.0) / 12, dz = (z - 8.0) / 6;
                fv[x + dims[0] * (y + dims[1] * z)] =
                    (float)(1.0 / (1.0 + 4 * (dx * dx + dy * dy + dz * dz)));
            }
        }
    }
    Mat4 m;
    mat4_identity(&m);
    m.m[0][0] = 1.3;
    m.m[1][1] = -0.8;   /* mirrored */
    m.m[2][2] = 2.0;
    vol_geometry_set(vols[1], &m, vols[1]->xform);
    static const double views[][3] = {
        { 0, 0, 0 }, { 90, 0, 0 }, { 180, 0, 0 }, { -90, 0, 0 }, { 0, 90, 0 }, { 0, -90, 0 },
        { 33, 21, 0 }, { -140, -55, 0 }, { 20, 10, 1 },
    };
    for (int vi = 0; vi < 2; vi++) {
        Vol *v = vols[vi];
        VrenBricks *bg = NULL, *bn = NULL;
        T_EQ(vren_bricks_new(&bg, v, &e), ERR_OK);
        T_EQ(vren_bricks_make(&bn, v, false, &e), ERR_OK);
        for (int mode = 0; mode < 3; mode++) {
            VrenOpts o;
            vren_opts_default(&o);
            if (mode == 0) {
                tf_surface(&o.tf, vi ? 0.5 : 0.25, 1.5, 1.0, T_WHITE);
            } else if (mode == 1) {
                T_EQ(tf_preset(&o.tf, "brain", false, 0, 1, &e), ERR_OK);
            } else {
                o.tf.mode = TF_MIP;
                o.tf.lo = 0;
                o.tf.hi = 1;
            }
            o.view.w = 45;
            o.view.h = 38;
            for (size_t k = 0; k < sizeof views / sizeof views[0]; k++) {
                o.view.az = views[k][0];
                o.view.el = views[k][1];
                o.view.perspective = views[k][2] > 0;
                Img *a = NULL, *b = NULL, *c = NULL;
                o.threads = 1;
                o.bricks = bg;
                T_EQ(vren_render(&a, NULL, v, &o, NULL, &e), ERR_OK);
                o.threads = 4;
                T_EQ(vren_render(&c, NULL, v, &o, NULL, &e), ERR_OK);
                o.bricks = bn;
                T_EQ(vren_render(&b, NULL, v, &o, NULL, &e), ERR_OK);
                T_CHECK(img_same(a, c));
                bool ok = a && b;
                double md = 0;
                size_t n = a ? (size_t)a->w * (size_t)a->h * (size_t)a->nc : 0;
                for (size_t i = 0; ok && i < n; i++) {
                    bool na = isnan(a->data[i]), nb = isnan(b->data[i]);
                    if (mode < 2 && (na || nb)) {
                        ok = false;
                    } else if (na != nb) {
                        ok = false;
                    } else if (!na) {
                        double d = fabs((double)a->data[i] - (double)b->data[i]);
                        md = d > md ? d : md;
                    }
                }
                T_CHECK(ok);
                T_CHECK(md <= (mode < 2 ? 1.0 : 1e-5));
                if (!ok || md > (mode < 2 ? 1.0 : 1e-5)) {
                    printf("  vren: volume %d mode %d view %g/%g/%g: max diff %g\n", vi, mode,
                           views[k][0], views[k][1], views[k][2], md);
                }
                img_free(a);
                img_free(b);
                img_free(c);
            }
        }
        vren_bricks_free(bg);
        vren_bricks_free(bn);
    }
    vol_unref(vols[0]);
    vol_unref(vols[1]);
}

/* Random scenes, fast loops against the general one (sent there by a
 * cut-away block that removes nothing; with and without the gradient
 * cache): volumes of 2..14
 * voxels a side with random values (smooth and noisy), a random rotated,
 * anisotropic (sometimes mirrored) voxel-to-patient matrix, random views
 * (perspective too), the three modes.  The same tolerance as above. */
static void
fast_path_random(void)
{
    Err e;
    err_clear(&e);
    unsigned long seed = 12345;
    int worst = -1;
    double worst_d = 0;
    for (int it = 0; it < 120; it++) {
        size_t dims[3];
        for (int a = 0; a < 3; a++) {
            seed = seed * 6364136223846793005UL + 1442695040888963407UL;
            dims[a] = 2 + (size_t)((seed >> 33) % 13);
        }
        Vol *v = vol_new(VOL_F32, dims, "random", &e);
        T_CHECK(v != NULL);
        if (!v) {
            return;
        }
        float *fv = v->data;
        bool noisy = it % 3 == 0;
        for (size_t i = 0; i < vol_count(v); i++) {
            seed = seed * 6364136223846793005UL + 1442695040888963407UL;
            double r = (double)(seed >> 11) / 9007199254740992.0;
            size_t x = i % dims[0], y = i / dims[0] % dims[1], z = i / (dims[0] * dims[1]);
            double sm = 0.5 + 0.5 * sin(0.7 * (double)x + 0.3) * cos(0.5 * (double)y) *
                        sin(0.4 * (double)z + 1.0);
            fv[i] = (float)(noisy ? r : sm);
        }
        /* rotation about a random axis, random spacings, sometimes a flip */
        double ang[3];
        for (int a = 0; a < 3; a++) {
            seed = seed * 6364136223846793005UL + 1442695040888963407UL;
            ang[a] = (double)(seed >> 11) / 9007199254740992.0 * 6.283;
        }
        double ca = cos(ang[0]), sa = sin(ang[0]), cb = cos(ang[1]), sb = sin(ang[1]);
        double rot[3][3] = { { ca * cb, -sa, ca * sb }, { sa * cb, ca, sa * sb },
                             { -sb, 0, cb } };
        double sp[3] = { 0.6 + ang[2] / 6.283, 1.0, 1.7 - ang[2] / 9.0 };
        Mat4 m;
        mat4_identity(&m);
        for (int r = 0; r < 3; r++) {
            for (int k = 0; k < 3; k++) {
                m.m[r][k] = rot[r][k] * sp[k] * (k == 2 && it % 4 == 1 ? -1 : 1);
            }
            m.m[r][3] = 10.0 * r - 7.0;
        }
        vol_geometry_set(v, &m, v->xform);
        VrenBricks *bg = NULL, *bn = NULL;
        T_EQ(vren_bricks_new(&bg, v, &e), ERR_OK);
        T_EQ(vren_bricks_make(&bn, v, false, &e), ERR_OK);
        VrenOpts o;
        vren_opts_default(&o);
        int mode = it % 3;
        if (mode == 0) {
            tf_surface(&o.tf, 0.5, 1.5, 1.0, T_WHITE);
        } else if (mode == 1) {
            T_EQ(tf_preset(&o.tf, "brain", false, 0, 1, &e), ERR_OK);
        } else {
            o.tf.mode = TF_MIP;
            o.tf.lo = 0;
            o.tf.hi = 1;
        }
        seed = seed * 6364136223846793005UL + 1442695040888963407UL;
        o.view.az = (double)((seed >> 33) % 360) - 180;
        o.view.el = (double)((seed >> 20) % 181) - 90;
        o.view.perspective = it % 5 == 2;
        o.view.w = 23 + it % 7;
        o.view.h = 19 + it % 5;
        o.step = it % 4 == 3 ? 0.37 : 0;
        o.threads = 1;
        Img *a = NULL, *b = NULL;
        o.bricks = bg;
        T_EQ(vren_render(&a, NULL, v, &o, NULL, &e), ERR_OK);
        /* the general loop: a cut-away block far from every ray (it removes
         * nothing) sends the rays there, in every mode */
        VrenCut far;
        static const double ax[3][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
        double ctr[3] = { 1e6, -1e6, 1e6 }, half[3] = { 1, 1, 1 };
        T_EQ(vren_cut_box(&far, ctr, ax, half, &e), ERR_OK);
        o.cuts = &far;
        o.n_cuts = 1;
        o.bricks = it % 2 ? bn : bg;
        T_EQ(vren_render(&b, NULL, v, &o, NULL, &e), ERR_OK);
        o.cuts = NULL;
        o.n_cuts = 0;
        bool ok = a && b;
        double md = 0;
        size_t n = ok ? (size_t)a->w * (size_t)a->h * (size_t)a->nc : 0;
        for (size_t i = 0; ok && i < n; i++) {
            bool na = isnan(a->data[i]), nb = isnan(b->data[i]);
            if ((mode < 2 && (na || nb)) || na != nb) {
                ok = false;
            } else if (!na) {
                double d = fabs((double)a->data[i] - (double)b->data[i]);
                md = d > md ? d : md;
            }
        }
        double tol = mode < 2 ? 1.0 : 1e-5;
        T_CHECK(ok && md <= tol);
        if (!ok || md > tol || md > worst_d) {
            if (!ok || md > tol) {
                printf("  vren: random scene %d (%zux%zux%zu, mode %d): max diff %g%s\n", it,
                       dims[0], dims[1], dims[2], mode, md, ok ? "" : " (NaN pattern)");
            }
            worst_d = md > worst_d ? md : worst_d;
            worst = it;
        }
        img_free(a);
        img_free(b);
        vren_bricks_free(bg);
        vren_bricks_free(bn);
        vol_unref(v);
    }
    printf("  vren: 120 random scenes, largest fast/general difference %.3g (scene %d)\n",
           worst_d, worst);
}

void t_vren(void);
void
t_vren(void)
{
    T_RUN(tf_levoy);
    T_RUN(step_for_error);
    T_RUN(fast_path_edges);
    T_RUN(fast_path_random);
    T_RUN(mip_sphere_analytic);
    T_RUN(slab_closed_form);
    T_RUN(shaded_const_no_nan);
    T_RUN(miss_graze_background);
    T_RUN(skip_and_threads_exact);
    T_RUN(cut_blocks);
    T_RUN(cancel_and_errors);
    T_RUN(cached_bricks_exact);
}
