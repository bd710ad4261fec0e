/* bench_io.c - timings of the foundation's operations, for `make bench`.
 * Prints "NAME INPUT MEDIAN_MS" lines; tests/bench.sh pairs them with the
 * peers' numbers.  Each measurement: one cold run, then the median of warm runs. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "alg/oslice.h"
#include "core/pix.h"
#include "io/vio.h"
#include "show/out_png.h"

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

enum { REPS = 9 };

static double
median(double *t, int n)
{
    qsort(t, (size_t)n, sizeof *t, cmp_d);
    return t[n / 2];
}

static void
bench_load(const char *name, const char *path)
{
    double t[REPS];
    Err e;
    for (int r = 0; r < REPS; r++) {
        Vol *v;
        double t0 = now_ms();
        if (vio_read(&v, path, NULL, &e) || !vol_values(v, &e)) {
            fprintf(stderr, "bench: %s\n", e.msg);
            exit(1);
        }
        t[r] = now_ms() - t0;
        vol_unref(v);
    }
    printf("%s %s %.3f\n", name, path, median(t, REPS));
}

static void
bench_slice(const char *path)
{
    Err e;
    Vol *v;
    if (vio_read(&v, path, NULL, &e) || !vol_values(v, &e)) {
        fprintf(stderr, "bench: %s\n", e.msg);
        exit(1);
    }
    for (int a = 0; a < OSLICE_COUNT; a++) {
        double t[REPS];
        for (int r = 0; r < REPS; r++) {
            Img *im;
            double t0 = now_ms();
            oslice_extract(&im, v, (OsliceAxis)a, oslice_count(v, (OsliceAxis)a) / 2,
                           OSLICE_RADIOLOGICAL, &e);
            t[r] = now_ms() - t0;
            img_free(im);
        }
        printf("slice-%s %s %.4f\n", oslice_axis_name((OsliceAxis)a), path, median(t, REPS));
    }
    double t[REPS];
    for (int r = 0; r < REPS; r++) {
        Img *im;
        oslice_extract(&im, v, OSLICE_AXIAL, 90, OSLICE_RADIOLOGICAL, &e);
        double t0 = now_ms();
        Pix *p = pix_from_img(im, 0, 200, &e);
        out_png_write("build/bench-slice.png", p, NULL, &e);
        t[r] = now_ms() - t0;
        pix_free(p);
        img_free(im);
    }
    printf("png-write %s %.3f\n", path, median(t, REPS));
    vol_unref(v);
}

int
main(int argc, char **argv)
{
    for (int i = 1; i + 1 < argc; i += 2) {
        if (strcmp(argv[i], "slice") == 0) {
            bench_slice(argv[i + 1]);
        } else {
            bench_load(argv[i], argv[i + 1]);
        }
    }
    return 0;
}
