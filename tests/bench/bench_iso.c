/* bench_iso.c - marching cubes timings for `make bench` (run_iso.sh).
 *   bench_iso make-smooth OUT.nii N      writes the smooth sphere-plus-torus field
 *   bench_iso FILE LEVEL THREADS REPS    prints "iso FILE THREADS MEDIAN_MS
 *                                        CELLS TRIANGLES VERTICES"
 * Each measurement: one cold run (tables, page faults), then the median of
 * REPS warm runs of iso_extract alone (the volume is loaded once). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "alg/iso.h"
#include "core/mat.h"
#include "io/nii.h"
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

/* max of a sphere and a torus (signed distances, mm, positive inside),
 * side by side in an n^3 volume of 1 mm voxels; the surface is at 0 */
static int
make_smooth(const char *path, int n)
{
    Err e;
    size_t d[3] = { (size_t)n, (size_t)n, (size_t)n };
    Vol *v = vol_new(VOL_F32, d, "smooth", &e);
    if (!v) {
        fprintf(stderr, "bench_iso: %s\n", e.msg);
        return 1;
    }
    float *f = v->data;
    double c = 0.5 * (n - 1);
    for (int z = 0; z < n; z++) {
        for (int y = 0; y < n; y++) {
            for (int x = 0; x < n; x++) {
                double px = x - c, py = y - c, pz = z - c;
                double ds = 0.22 * n - sqrt((px + 0.2 * n) * (px + 0.2 * n) + py * py + pz * pz);
                double q = sqrt((px - 0.22 * n) * (px - 0.22 * n) + py * py) - 0.16 * n;
                double dt = 0.07 * n - sqrt(q * q + pz * pz);
                *f++ = (float)(ds > dt ? ds : dt);
            }
        }
    }
    int rc = nii_write(path, v, &e);
    if (rc) {
        fprintf(stderr, "bench_iso: %s\n", e.msg);
    }
    vol_unref(v);
    return rc != 0;
}

int
main(int argc, char **argv)
{
    if (argc == 4 && strcmp(argv[1], "make-smooth") == 0) {
        return make_smooth(argv[2], atoi(argv[3]));
    }
    if (argc != 5) {
        fprintf(stderr, "usage: bench_iso FILE LEVEL THREADS REPS | make-smooth OUT.nii N\n");
        return 2;
    }
    Err e;
    Vol *v;
    if (vio_read(&v, argv[1], NULL, &e) || !vol_values(v, &e)) {
        fprintf(stderr, "bench_iso: %s\n", e.msg);
        return 1;
    }
    IsoOpts o;
    iso_opts_default(&o);
    o.level = atof(argv[2]);
    o.threads = atoi(argv[3]);
    int reps = atoi(argv[4]);
    reps = reps < 1 ? 1 : (reps > 99 ? 99 : reps);
    double t[100];
    size_t ntri = 0, nv = 0;
    for (int r = 0; r <= reps; r++) {
        Mesh m;
        mesh_init(&m);
        double t0 = now_ms();
        if (iso_extract(&m, v, &o, NULL, &e)) {
            fprintf(stderr, "bench_iso: %s\n", e.msg);
            return 1;
        }
        t[r] = now_ms() - t0;
        ntri = m.n_tri;
        nv = m.n_vert;
        mesh_done(&m);
    }
    qsort(t + 1, (size_t)reps, sizeof *t, cmp_d);
    size_t cells = (v->dim[0] - 1) * (v->dim[1] - 1) * (v->dim[2] - 1);
    printf("iso %s %d %.3f %zu %zu %zu\n", argv[1], o.threads, t[1 + reps / 2], cells, ntri, nv);
    vol_unref(v);
    return 0;
}
