/* bench_vren.c - ray casting timings for `make bench` (run_vren.sh).
 *   bench_vren FILE NAME PRESET THREADS REPS [W [OUT.png]]
 *       THREADS one count or a comma list (1,2); for each, prints
 *       "vren-PRESET NAME THREADS WALL_MS CPU_MS BRICKS_MS RMSE PSNR": the
 *       median wall and process CPU time of REPS warm W x W renders (default
 *       512), az 0 el 0, step 1 voxel, after one cold render; the bricks
 *       (made once per volume) apart.  CPU_MS shows what a shared machine
 *       hides: with one thread it is the time the render needs on a free
 *       core.  RMSE (8-bit values 0..255, all pixels and channels) and PSNR
 *       dB of the last frame against a reference of the same scene at step
 *       1/VREN_REF_DIV voxel (default 16), rendered once, untimed, on all
 *       cores.  OUT.png: the last frame as the CLI would write it.  Then
 *       the same at the steps of VREN_STEPS (voxels, default 2,0.5,0.25),
 *       each line ending in " step=S".
 *   bench_vren acc FILE PRESET W
 *       the speed/accuracy table: steps 2, 1, 0.5, 0.25 voxel and previews
 *       2, 4 against a reference at step 1/16 voxel, RMSE and PSNR as above,
 *       median wall and CPU ms of 3 runs, 2 threads.
 * 8-bit values as the CLI's PNG: RGB 0..255 rounded; mip scan values through
 * the window tf.lo..tf.hi, clamped (missed rays: tf.lo).
 * Presets as the CLI: CT (HU) when the smallest value is below -500. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "alg/tf.h"
#include "alg/vren.h"
#include "alg/vren_acc.h"
#include "core/alloc.h"
#include "core/pix.h"
#include "io/vio.h"
#include "show/out_png.h"

static double
now_ms(clockid_t id)
{
    struct timespec t;
    clock_gettime(id, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

static int
cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int
setup(Vol **v, VrenOpts *o, const char *file, const char *preset, int w, Err *e)
{
    if (vio_read(v, file, NULL, e)) {
        return 1;
    }
    double vmin, vmax;
    vol_range(*v, &vmin, &vmax);
    vren_opts_default(o);
    if (tf_preset(&o->tf, preset, isfinite(vmin) && vmin < -500, vmin, vmax, e)) {
        return 1;
    }
    o->view.w = o->view.h = w;
    return 0;
}

/* median wall and CPU ms of reps renders; *out the last image */
static int
timed(Img **out, Vol *v, const VrenOpts *o, int reps, double *wall, double *cpu, Err *e)
{
    double *tw = malloc((size_t)reps * sizeof *tw), *tc = malloc((size_t)reps * sizeof *tc);
    if (!tw || !tc) {
        free(tw);
        free(tc);
        return 1;
    }
    Img *im = NULL;
    for (int r = 0; r < reps; r++) {
        img_free(im);
        im = NULL;
        double w0 = now_ms(CLOCK_MONOTONIC), c0 = now_ms(CLOCK_PROCESS_CPUTIME_ID);
        if (vren_render(&im, NULL, v, o, NULL, e)) {
            free(tw);
            free(tc);
            return 1;
        }
        tc[r] = now_ms(CLOCK_PROCESS_CPUTIME_ID) - c0;
        tw[r] = now_ms(CLOCK_MONOTONIC) - w0;
    }
    qsort(tw, (size_t)reps, sizeof *tw, cmp_d);
    qsort(tc, (size_t)reps, sizeof *tc, cmp_d);
    *wall = tw[reps / 2];
    *cpu = tc[reps / 2];
    free(tw);
    free(tc);
    if (out) {
        *out = im;
    } else {
        img_free(im);
    }
    return 0;
}

static double
psnr(double r)
{
    return r > 0 ? 20 * log10(255 / r) : INFINITY;
}

/* The last frame as `anamica render` writes it (mip: missed rays as tf.lo). */
static int
write_png(const char *path, Img *im, const Tf *tf, Err *e)
{
    if (tf->mode == TF_MIP) {
        for (size_t i = 0; i < (size_t)im->w * (size_t)im->h * (size_t)im->nc; i++) {
            im->data[i] = isnan(im->data[i]) ? (float)tf->lo : im->data[i];
        }
    }
    Pix *p = tf->mode == TF_MIP ? pix_from_img(im, tf->lo, tf->hi, e)
                                : pix_from_img(im, 0, 255, e);
    if (!p) {
        return 1;
    }
    int rc = out_png_write(path, p, "bench_vren", e);
    pix_free(p);
    return rc;
}

/* The reference step divisor: VREN_REF_DIV (default 16; 4 for a quick run). */
static double
ref_div(void)
{
    const char *s = getenv("VREN_REF_DIV");
    double d = s ? atof(s) : 16;
    return d >= 1 ? d : 16;
}

/* The reference frame: step min spacing / div, all cores, untimed. */
static int
reference(Img **ref, Vol *v, const VrenOpts *o, double div, Err *e)
{
    VrenOpts r = *o;
    r.step = vren_min_spacing(v) / div;
    r.preview = 1;
    r.threads = 0;
    return vren_render(ref, NULL, v, &r, NULL, e);
}

static int
accuracy(const char *file, const char *preset, int w)
{
    Err e;
    err_clear(&e);
    Vol *v = NULL;
    VrenOpts o;
    VrenBricks *br = NULL;
    if (setup(&v, &o, file, preset, w, &e) || vren_bricks_new(&br, v, &e)) {
        fprintf(stderr, "bench_vren: %s\n", e.msg);
        vol_unref(v);
        return 1;
    }
    o.bricks = br;
    o.threads = 2;
    Img *ref = NULL;
    double rw, rc;
    double sp = vren_min_spacing(v);
    o.step = sp / 16;
    if (timed(&ref, v, &o, 1, &rw, &rc, &e)) {
        fprintf(stderr, "bench_vren: %s\n", e.msg);
        return 1;
    }
    printf("reference step 1/16 voxel: %.0f ms wall, %.0f ms cpu\n", rw, rc);
    printf("| step / preview | wall ms | cpu ms | RMSE | PSNR dB |\n");
    printf("|---|---|---|---|---|\n");
    static const double steps[] = { 2, 1, 0.5, 0.25, 1, 1 };
    static const int prev[] = { 1, 1, 1, 1, 2, 4 };
    for (int k = 0; k < 6; k++) {
        o.step = steps[k] * sp;
        o.preview = prev[k];
        Img *im = NULL;
        double tw, tc;
        if (timed(&im, v, &o, 3, &tw, &tc, &e)) {
            fprintf(stderr, "bench_vren: %s\n", e.msg);
            return 1;
        }
        double r = vren_rmse(im, ref, &o.tf);
        char label[48];
        if (prev[k] > 1) {
            snprintf(label, sizeof label, "%g voxel, preview %d", steps[k], prev[k]);
        } else {
            snprintf(label, sizeof label, "%g voxel", steps[k]);
        }
        printf("| %s | %.1f | %.1f | %.3f | %.1f |\n", label, tw, tc, r, psnr(r));
        img_free(im);
    }
    img_free(ref);
    vren_bricks_free(br);
    vol_unref(v);
    return 0;
}

static int
fail(Err *e, VrenBricks *br, Vol *v, Img *ref)
{
    fprintf(stderr, "bench_vren: %s\n", e->msg);
    img_free(ref);
    vren_bricks_free(br);
    vol_unref(v);
    return 1;
}

int
main(int argc, char **argv)
{
    alloc_keep_heap();   /* as the anamica binary */
    if (argc == 5 && !strcmp(argv[1], "acc")) {
        return accuracy(argv[2], argv[3], atoi(argv[4]));
    }
    if (argc < 6 || argc > 8) {
        fprintf(stderr, "usage: bench_vren FILE NAME PRESET THREADS[,THREADS...] REPS"
                " [W [OUT.png]]\n       bench_vren acc FILE PRESET W\n");
        return 2;
    }
    int reps = atoi(argv[5]), w = argc >= 7 ? atoi(argv[6]) : 512;
    const char *png = argc == 8 ? argv[7] : NULL;
    reps = reps < 1 ? 1 : reps;
    int ths[16], nth = 0;
    for (const char *t = argv[4]; *t;) {
        char *end;
        long th = strtol(t, &end, 10);
        if (end == t || th < 0 || th > 1024 || (*end && *end != ',') || nth == 16) {
            fprintf(stderr, "bench_vren: THREADS '%s': want up to 16 counts like 1 or 1,2\n",
                    argv[4]);
            return 2;
        }
        ths[nth++] = (int)th;
        t = *end ? end + 1 : end;
    }
    if (nth == 0) {
        fprintf(stderr, "bench_vren: THREADS is empty: want counts like 1 or 1,2\n");
        return 2;
    }
    Err e;
    err_clear(&e);
    Vol *v = NULL;
    VrenOpts o;
    VrenBricks *br = NULL;
    Img *ref = NULL;
    if (setup(&v, &o, argv[1], argv[3], w, &e)) {
        return fail(&e, br, v, ref);
    }
    double b0 = now_ms(CLOCK_MONOTONIC);
    if (vren_bricks_new(&br, v, &e)) {
        return fail(&e, br, v, ref);
    }
    double bms = now_ms(CLOCK_MONOTONIC) - b0;
    o.bricks = br;
    /* once per (volume, preset), before and apart from the timed frames */
    if (reference(&ref, v, &o, ref_div(), &e)) {
        return fail(&e, br, v, ref);
    }
    /* step 1 voxel (the default), then VREN_STEPS: more steps (voxels), their
     * lines ending in " step=S", for the comparison at equal error in
     * run_vren.sh */
    double steps[17] = { 1 };
    int nst = 1;
    const char *sl = getenv("VREN_STEPS");
    for (const char *t = sl ? sl : "2,0.5,0.25"; *t && nst < 17;) {
        char *end;
        double st = strtod(t, &end);
        if (end == t) {
            break;
        }
        t = *end == ',' ? end + 1 : end;
        if (st > 0 && st != 1) {
            steps[nst++] = st;
        }
    }
    for (int si = 0; si < nst; si++) {
        o.step = si ? steps[si] * vren_min_spacing(v) : 0;
        for (int k = 0; k < nth; k++) {
            o.threads = ths[k];
            double tw, tc;
            Img *im = NULL;
            if (timed(NULL, v, &o, 1, &tw, &tc, &e) || timed(&im, v, &o, reps, &tw, &tc, &e)) {
                return fail(&e, br, v, ref);
            }
            double r = vren_rmse(im, ref, &o.tf);
            char suffix[32] = "";
            if (si) {
                snprintf(suffix, sizeof suffix, " step=%g", steps[si]);
            }
            printf("vren-%s %s %d %.2f %.2f %.2f %.3f %.2f%s\n", argv[3], argv[2], o.threads,
                   tw, tc, bms, r, psnr(r), suffix);
            fflush(stdout);
            if (!si && png && k == nth - 1 && write_png(png, im, &o.tf, &e)) {
                img_free(im);
                return fail(&e, br, v, ref);
            }
            img_free(im);
        }
    }
    img_free(ref);
    vren_bricks_free(br);
    vol_unref(v);
    return 0;
}
