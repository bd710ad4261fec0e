/* bench_section.c - one 512x512 oblique plane through a volume, median of warm runs.
 * Usage: bench_section FILE THREADS REPS       -> "section FILE THREADS MEDIAN_MS MPIX_S"
 *        bench_section accuracy                -> the smooth-field error table of
 *                                                 doc/sections.md
 * The plane: through the volume's centre, normal (0.3, 0.5, 0.8), 512x512
 * pixels centred on the intersection; the geometry line ("plane ORG UX UY")
 * goes to stderr so the peer samples exactly the same points. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "alg/section.h"
#include "io/vio.h"

static double
now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

static int
cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double
field(const double q[3])
{
    return sin(q[0] / 5) * cos(q[1] / 7) * sin(q[2] / 6 + 1);
}

static int
accuracy(void)
{
    printf("# voxel_mm output_mm max_err rms_err (f = sin(x/5) cos(y/7) sin(z/6+1), 48 mm cube)\n");
    static const double hs[] = { 4, 2, 1, 0.5 };
    static const double os[] = { 1, 0.5, 0.25 };
    for (int a = 0; a < 4; a++) {
        int n = (int)lround(48 / hs[a]) + 1;
        size_t dim[3] = { (size_t)n, (size_t)n, (size_t)n };
        Err e;
        Vol *v = vol_new(VOL_F32, dim, "smooth", &e);
        if (!v) {
            return 1;
        }
        vol_spacing_set(v, hs[a], hs[a], hs[a]);
        float *d = v->data;
        for (int k = 0; k < n; k++) {
            for (int j = 0; j < n; j++) {
                for (int i = 0; i < n; i++) {
                    double q[3] = { i * hs[a], j * hs[a], k * hs[a] };
                    d[vol_index(v, (size_t)i, (size_t)j, (size_t)k)] = (float)field(q);
                }
            }
        }
        for (int b = 0; b < 3; b++) {
            SectPlane pl;
            double p[3] = { 23, 25, 21 }, nn[3] = { 0.3, 0.5, 0.8 };
            section_plane_normal(&pl, p, nn, &e);
            SectOpts o;
            section_opts_default(&o);
            o.spacing = os[b];
            Img *im = NULL;
            if (section_extract(&im, v, &pl, &o, NULL, NULL, &e)) {
                return 1;
            }
            double mx = 0, ss = 0;
            long cnt = 0;
            for (int y = 0; y < im->h; y++) {
                for (int x = 0; x < im->w; x++) {
                    float g = img_get(im, x, y, 0);
                    if (isfinite(g)) {
                        double q[3];
                        for (int c = 0; c < 3; c++) {
                            q[c] = im->org[c] + x * im->ux[c] + y * im->uy[c];
                        }
                        double er = fabs(g - field(q));
                        mx = fmax(mx, er);
                        ss += er * er;
                        cnt++;
                    }
                }
            }
            printf("%g %g %.3e %.3e\n", hs[a], os[b], mx, sqrt(ss / (double)cnt));
            img_free(im);
        }
        vol_unref(v);
    }
    return 0;
}

int
main(int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "accuracy") == 0) {
        return accuracy();
    }
    if (argc != 4) {
        fprintf(stderr, "usage: bench_section FILE THREADS REPS | accuracy\n");
        return 2;
    }
    Err e;
    Vol *v = NULL;
    if (vio_read(&v, argv[1], NULL, &e) || !vol_values(v, &e)) {
        fprintf(stderr, "%s\n", e.msg);
        return 1;
    }
    int threads = atoi(argv[2]), reps = atoi(argv[3]);
    reps = reps < 1 ? 1 : (reps > 1000 ? 1000 : reps);
    double c[3] = { (v->dim[0] - 1) / 2.0, (v->dim[1] - 1) / 2.0, (v->dim[2] - 1) / 2.0 }, p[3];
    vol_index_to_ras(v, c, p);
    SectPlane pl;
    double nn[3] = { 0.3, 0.5, 0.8 };
    section_plane_normal(&pl, p, nn, &e);
    SectOpts o;
    section_opts_default(&o);
    o.w = o.h = 512;
    o.threads = threads;
    static double t[1001];
    Img *im = NULL;
    for (int r = 0; r <= reps; r++) {
        img_free(im);
        im = NULL;
        double t0 = now_ms();
        if (section_extract(&im, v, &pl, &o, NULL, NULL, &e)) {
            fprintf(stderr, "%s\n", e.msg);
            return 1;
        }
        t[r] = now_ms() - t0;
    }
    qsort(t + 1, (size_t)reps, sizeof *t, cmp_d);   /* run 0 is the cold one */
    double ms = t[1 + reps / 2];
    fprintf(stderr, "plane %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
            im->org[0], im->org[1], im->org[2], im->ux[0], im->ux[1], im->ux[2], im->uy[0],
            im->uy[1], im->uy[2]);
    printf("section %s %d %.3f %.1f\n", argv[1], threads, ms, 512.0 * 512 / ms / 1e3);
    img_free(im);
    vol_unref(v);
    return 0;
}
