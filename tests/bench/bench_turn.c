/* bench_turn.c - the turning-function metric (fast O(mn log mn) vs the brute
 * force), and spline areas and stacked volumes on realistic contour counts.
 * Prints: method input threads fast_ms brute=brute_ms ratio (medians);
 * brute~ms at 1024 vertices is scaled from 16384 of its evaluations. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../../src/alg/meas.h"
#include "../../src/alg/turn.h"
#include "../../src/core/alloc.h"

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

static uint64_t rng = 99;

static double
rnd(void)
{
    rng = rng * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(rng >> 11) / 9007199254740992.0;
}

static void
star(double *xy, int n)
{
    for (int i = 0; i < n; i++) {
        double a = 2.0 * M_PI * (i + 0.8 * rnd()) / n, r = 0.5 + rnd();
        xy[2 * i] = r * cos(a);
        xy[2 * i + 1] = r * sin(a);
    }
}

static double
median(double *t, int n)
{
    qsort(t, (size_t)n, sizeof *t, cmp_d);
    return t[n / 2];
}

int
main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 5;
    reps = reps < 1 ? 1 : reps;
    Err e;
    static const int sizes[] = { 64, 256, 1024 };
    for (int s = 0; s < 3; s++) {
        int n = sizes[s];
        double *p = malloc(sizeof(double) * 4 * n);
        star(p, n);
        star(p + 2 * n, n);
        TurnFn a, b;
        if (turn_from_polygon(&a, p, n, &e) || turn_from_polygon(&b, p + 2 * n, n, &e)) {
            fprintf(stderr, "bench_turn: %s\n", e.msg);
            return 1;
        }
        double tf[64], tb[64];
        TurnMatch mf, mb;
        for (int r = 0; r < reps && r < 64; r++) {
            double t0 = now_ms();
            turn_distance(&mf, &a, &b, &e);
            tf[r] = now_ms() - t0;
        }
        int rb = reps < 3 ? reps : 3;
        bool est = n >= 1024;
        for (int r = 0; r < rb; r++) {
            double t0 = now_ms();
            if (est) {
                /* the full brute force takes most of a minute here: time 16384
                 * of its a.n * b.n direct evaluations and scale */
                volatile double sink = 0;
                for (int q = 0; q < 16384; q++) {
                    sink += turn_sq_at(&a, &b, (q + 0.5) / 16384.0);
                }
                (void)sink;
                tb[r] = (now_ms() - t0) * ((double)a.n * b.n / 16384.0);
            } else {
                turn_distance_brute(&mb, &a, &b, &e);
                tb[r] = now_ms() - t0;
            }
        }
        double f = median(tf, reps < 64 ? reps : 64), bms = median(tb, rb);
        char in[32], peer[48];
        snprintf(in, sizeof in, "polygons-%dx%d", n, n);
        snprintf(peer, sizeof peer, est ? "brute~%.0f" : "brute=%.3f", bms);
        printf("%-16s %-28s %7d %12.3f %22s %7.4f\n", "turn-metric", in, 1, f, peer, f / bms);
        if (!est && fabs(mf.dist - mb.dist) > 1e-6 * (1 + mb.dist)) {
            fprintf(stderr, "bench_turn: fast %.9g != brute %.9g at %d\n", mf.dist, mb.dist, n);
            return 1;
        }
        turn_free(&a);
        turn_free(&b);
        free(p);
    }
    /* areas: 40 contours of 32 points (a realistic organ trace), and the stack */
    enum { NC = 40, NP = 32 };
    static double pts[NC][2 * NP];
    MeasContour c[NC];
    for (int k = 0; k < NC; k++) {
        double r = 20.0 * sqrt(1.0 - pow((k - NC / 2 + 0.5) / (NC / 2), 2));
        for (int i = 0; i < NP; i++) {
            pts[k][2 * i] = 100 + r * cos(2 * M_PI * i / NP) * (1 + 0.1 * rnd());
            pts[k][2 * i + 1] = 100 + r * sin(2 * M_PI * i / NP) * (1 + 0.1 * rnd());
        }
        c[k] = (MeasContour){ k, pts[k], NP };
    }
    MeasStack st = { c, NC, 0.8, 0.8, 1.0, 0.0 };
    double ta[64], tv[64], tl[64];
    for (int r = 0; r < reps && r < 64; r++) {
        double t0 = now_ms(), a;
        for (int k = 0; k < NC; k++) {
            meas_area(&a, NULL, pts[k], NP, 0.8, 0.8, &e);
        }
        ta[r] = (now_ms() - t0) / NC;
        t0 = now_ms();
        MeasVolume v;
        meas_stack_volume(&v, &st, &e);
        meas_volume_free(&v);
        tv[r] = now_ms() - t0;
        t0 = now_ms();
        Mesh m;
        mesh_init(&m);
        meas_loft(&m, &st, 0, NULL, NULL, &e);
        mesh_done(&m);
        tl[r] = now_ms() - t0;
    }
    int nr = reps < 64 ? reps : 64;
    printf("%-16s %-28s %7d %12.3f %22s %7s\n", "spline-area", "contour-32pts", 1,
           median(ta, nr), "-", "-");
    printf("%-16s %-28s %7d %12.3f %22s %7s\n", "stack-volume", "40-contours-32pts", 1,
           median(tv, nr), "-", "-");
    printf("%-16s %-28s %7d %12.3f %22s %7s\n", "loft-mesh", "40-contours-32pts", 1,
           median(tl, nr), "-", "-");
    return 0;
}
