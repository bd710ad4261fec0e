/* bench_vren.c - ray casting timings for `make bench` (run_vren.sh).
 *   bench_vren FILE NAME PRESET THREADS REPS [W]
 *       prints "vren-PRESET NAME THREADS WALL_MS CPU_MS BRICKS_MS": the median
 *       wall and process CPU time of REPS warm W x W renders (default 512),
 *       az 0 el 0, step 1 voxel, after one cold render; the bricks (made once
 *       per volume) apart.  CPU_MS shows what a shared machine hides: with
 *       one thread it is the time the render needs on a free core.
 *   bench_vren acc FILE PRESET W
 *       the speed/accuracy table: steps 2, 1, 0.5, 0.25 voxel and previews
 *       2, 4 against a reference at step 1/16 voxel, RMSE over RGB 0..255
 *       and PSNR, median wall and CPU ms of 3 runs, 2 threads.
 * Presets as the CLI: CT (HU) when the smallest value is below -500. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "alg/tf.h"
#include "alg/vren.h"
#include "io/vio.h"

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
rmse(const Img *a, const Img *b)
{
    double s = 0;
    size_t n = (size_t)a->w * (size_t)a->h * (size_t)a->nc;
    for (size_t i = 0; i < n; i++) {
        /* 8-bit values, as written to a PNG */
        double d = floor(a->data[i] + 0.5) - floor(b->data[i] + 0.5);
        s += d * d;
    }
    return sqrt(s / (double)n);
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
    o.step = 1.0 / 16;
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
        o.step = steps[k];
        o.preview = prev[k];
        Img *im = NULL;
        double tw, tc;
        if (timed(&im, v, &o, 3, &tw, &tc, &e)) {
            fprintf(stderr, "bench_vren: %s\n", e.msg);
            return 1;
        }
        double r = rmse(im, ref);
        char label[48];
        if (prev[k] > 1) {
            snprintf(label, sizeof label, "%g voxel, preview %d", steps[k], prev[k]);
        } else {
            snprintf(label, sizeof label, "%g voxel", steps[k]);
        }
        printf("| %s | %.1f | %.1f | %.3f | %.1f |\n", label, tw, tc, r,
               r > 0 ? 20 * log10(255 / r) : INFINITY);
        img_free(im);
    }
    img_free(ref);
    vren_bricks_free(br);
    vol_unref(v);
    return 0;
}

int
main(int argc, char **argv)
{
    if (argc == 5 && !strcmp(argv[1], "acc")) {
        return accuracy(argv[2], argv[3], atoi(argv[4]));
    }
    if (argc != 6 && argc != 7) {
        fprintf(stderr, "usage: bench_vren FILE NAME PRESET THREADS REPS [W]\n"
                "       bench_vren acc FILE PRESET W\n");
        return 2;
    }
    int th = atoi(argv[4]), reps = atoi(argv[5]), w = argc == 7 ? atoi(argv[6]) : 512;
    reps = reps < 1 ? 1 : reps;
    Err e;
    err_clear(&e);
    Vol *v = NULL;
    VrenOpts o;
    VrenBricks *br = NULL;
    if (setup(&v, &o, argv[1], argv[3], w, &e)) {
        fprintf(stderr, "bench_vren: %s\n", e.msg);
        vol_unref(v);
        return 1;
    }
    double b0 = now_ms(CLOCK_MONOTONIC);
    if (vren_bricks_new(&br, v, &e)) {
        fprintf(stderr, "bench_vren: %s\n", e.msg);
        vol_unref(v);
        return 1;
    }
    double bms = now_ms(CLOCK_MONOTONIC) - b0;
    o.bricks = br;
    o.threads = th;
    double tw, tc;
    if (timed(NULL, v, &o, 1, &tw, &tc, &e) || timed(NULL, v, &o, reps, &tw, &tc, &e)) {
        fprintf(stderr, "bench_vren: %s\n", e.msg);
        return 1;
    }
    printf("vren-%s %s %d %.2f %.2f %.2f\n", argv[3], argv[2], th, tw, tc, bms);
    vren_bricks_free(br);
    vol_unref(v);
    return 0;
}
