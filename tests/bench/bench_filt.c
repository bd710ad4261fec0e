/* bench_filt.c - timings of the 2-D filters, equalisation and zoom, for
 * `make bench`.  Usage: bench_filt OUTDIR [DICOM-or-image ...].  Writes each
 * input as OUTDIR/bench-filt-NAME.mha (float32, what the peers read) and
 * prints "METHOD INPUT THREADS MEDIAN_MS" lines (median of warm runs). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "alg/filt.h"
#include "alg/histeq.h"
#include "alg/oslice.h"
#include "alg/zoom.h"
#include "io/vio.h"

static double
now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

static int
cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

enum { REPS = 41 };

typedef enum { OP_GAUSS, OP_SOBEL, OP_LAPLACE, OP_EQUALIZE, OP_ZOOM, OP_COUNT } Op;
static const char *const op_name[OP_COUNT] = {
    "gauss1.5", "sobel-mag", "laplace", "equalize", "zoom1024",
};

static int
run_op(Op op, Img **o, const Img *im, int threads, Err *e)
{
    switch (op) {
    case OP_GAUSS:
        return filt_gauss(o, im, 1.5, threads, e);
    case OP_SOBEL:
        return filt_sobel(o, im, FILT_SOBEL_MAG, threads, e);
    case OP_LAPLACE:
        return filt_laplace(o, im, 4, threads, e);
    case OP_EQUALIZE:
        return histeq_img(o, im, e);
    default:
        return zoom_bilinear(o, im, 1024, 1024, e);
    }
}

static void
bench(const Img *im, const char *name)
{
    Err e;
    for (int op = 0; op < OP_COUNT; op++) {
        for (int th = 1; th <= 2; th++) {
            if (th == 2 && (op == OP_EQUALIZE || op == OP_ZOOM)) {
                continue; /* single-threaded code: the 2-thread line would repeat it */
            }
            double t[REPS];
            for (int r = 0; r < REPS; r++) {
                Img *o = NULL;
                double t0 = now_ms();
                if (run_op((Op)op, &o, im, th, &e)) {
                    fprintf(stderr, "bench_filt: %s\n", e.msg);
                    exit(1);
                }
                t[r] = now_ms() - t0;
                img_free(o);
            }
            qsort(t, REPS, sizeof *t, cmp_d);
            printf("%s %s %d %.4f\n", op_name[op], name, th, t[REPS / 2]);
        }
    }
}

int
main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_filt OUTDIR [IMAGE ...]\n");
        return 2;
    }
    Err e;
    char path[4096];
    /* a smooth 512x512 test pattern with fine detail, in CT-like units */
    Img *syn = img_new(512, 512, 1, &e);
    for (int y = 0; y < 512; y++) {
        for (int x = 0; x < 512; x++) {
            double r = hypot(x - 256.0, y - 256.0);
            double fine = (x * 7919 + y * 104729) % 97;
            *img_px(syn, x, y) = (float)(1000 * sin(r / 9.0) + 3.0 * fine);
        }
    }
    snprintf(path, sizeof path, "%s/bench-filt-syn512.mha", argv[1]);
    if (vio_write_img(path, syn, &e)) {
        fprintf(stderr, "bench_filt: %s\n", e.msg);
        return 1;
    }
    bench(syn, "syn512");
    img_free(syn);
    for (int i = 2; i < argc; i++) {
        Vol *v;
        Img *im;
        if (vio_read(&v, argv[i], NULL, &e)
            || oslice_extract(&im, v, OSLICE_AXIAL, oslice_count(v, OSLICE_AXIAL) / 2,
                              OSLICE_RADIOLOGICAL, &e)) {
            fprintf(stderr, "bench_filt: %s\n", e.msg);
            return 1;
        }
        vol_unref(v);
        const char *base = strrchr(argv[i], '/');
        base = base ? base + 1 : argv[i];
        char name[256];
        snprintf(name, sizeof name, "%.*s", (int)strcspn(base, "."), base);
        snprintf(path, sizeof path, "%s/bench-filt-%s.mha", argv[1], name);
        if (vio_write_img(path, im, &e)) {
            fprintf(stderr, "bench_filt: %s\n", e.msg);
            return 1;
        }
        bench(im, name);
        img_free(im);
    }
    return 0;
}
