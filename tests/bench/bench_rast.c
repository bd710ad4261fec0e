/* bench_rast.c - timing of the surface rasteriser, for `make bench`.
 *
 *   bench_rast [--vol FILE --level L] [--ply OUT.ply] [--png OUT.png]
 *              [--threads N,...] [--reps N] [--az A] [--el E]
 *
 * Renders a 1.3 M-triangle head-sized bumpy ellipsoid (a subdivided cube
 * projected outward, 1,306,800 triangles, vertex normals) -- or, with --vol,
 * the isosurface of a scan at level L (iso_extract; ch2 at 40.5 is a real
 * 1.3 M-triangle head) -- at 800x600, Phong, az 30, el 10, and prints
 * "rast-800x600 INPUT THREADS MEDIAN_MS" for each thread count (median of
 * warm runs after one cold run).  --ply writes the mesh (binary PLY) so that
 * the peer renders the very same triangles.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "alg/iso.h"
#include "alg/rast.h"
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

static void
die(const Err *e)
{
    fprintf(stderr, "bench_rast: %s\n", e->msg);
    exit(1);
}

/* Radius of the bumpy head-like surface in direction u (unit). */
static void
surf_point(const double u[3], float out[3])
{
    double bump = 1 + 0.04 * sin(7 * u[0]) * sin(6 * u[1]) + 0.03 * cos(11 * u[2] + 2 * u[0]);
    out[0] = (float)(72 * u[0] * bump);
    out[1] = (float)(92 * u[1] * bump);
    out[2] = (float)(105 * u[2] * bump);
}

static void
make_mesh(Mesh *m, int n)
{
    Err e;
    mesh_init(m);
    size_t nv = (size_t)6 * (size_t)(n + 1) * (size_t)(n + 1), nt = (size_t)12 * n * n;
    if (mesh_reserve(m, nv, nt, &e)) {
        die(&e);
    }
    for (int f = 0; f < 6; f++) {
        int ax = f / 2;
        double s = f % 2 ? 1 : -1;
        int a1 = (ax + 1) % 3, a2 = (ax + 2) % 3;
        uint32_t base = (uint32_t)m->n_vert;
        for (int j = 0; j <= n; j++) {
            for (int i = 0; i <= n; i++) {
                double c[3];
                c[ax] = s;
                c[a1] = -1 + 2.0 * i / n;
                c[a2] = -1 + 2.0 * j / n;
                double l = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
                double u[3] = { c[0] / l, c[1] / l, c[2] / l };
                float p[3];
                surf_point(u, p);
                mesh_vert_add(m, p, NULL, &e);
            }
        }
        for (int j = 0; j < n; j++) {
            for (int i = 0; i < n; i++) {
                uint32_t a = base + (uint32_t)(j * (n + 1) + i), b = a + 1;
                uint32_t c = a + (uint32_t)(n + 1), d = c + 1;
                /* e_a1 x e_a2 = e_ax: counter-clockwise from outside on + faces */
                if (s > 0) {
                    mesh_tri_add(m, a, b, d, &e);
                    mesh_tri_add(m, a, d, c, &e);
                } else {
                    mesh_tri_add(m, a, d, b, &e);
                    mesh_tri_add(m, a, c, d, &e);
                }
            }
        }
    }
    /* area-weighted vertex normals */
    memset(m->nrm, 0, sizeof(float) * 3 * m->n_vert);
    for (size_t t = 0; t < m->n_tri; t++) {
        const uint32_t *v = m->tri + 3 * t;
        const float *p0 = m->pos + 3 * v[0], *p1 = m->pos + 3 * v[1], *p2 = m->pos + 3 * v[2];
        float e1[3] = { p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2] };
        float e2[3] = { p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2] };
        float nn[3] = { e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                        e1[0] * e2[1] - e1[1] * e2[0] };
        for (int k = 0; k < 3; k++) {
            for (int j = 0; j < 3; j++) {
                m->nrm[3 * v[k] + j] += nn[j];
            }
        }
    }
    for (size_t i = 0; i < m->n_vert; i++) {
        float *q = m->nrm + 3 * i;
        float l = sqrtf(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
        if (l > 0) {
            q[0] /= l;
            q[1] /= l;
            q[2] /= l;
        }
    }
}

static void
write_ply(const Mesh *m, const char *path)
{
    FILE *f = fopen(path, "wb");
    if (!f) {
        perror(path);
        exit(1);
    }
    fprintf(f, "ply\nformat binary_little_endian 1.0\nelement vertex %zu\n"
            "property float x\nproperty float y\nproperty float z\n"
            "property float nx\nproperty float ny\nproperty float nz\n"
            "element face %zu\nproperty list uchar int vertex_indices\nend_header\n",
            m->n_vert, m->n_tri);
    for (size_t i = 0; i < m->n_vert; i++) {
        fwrite(m->pos + 3 * i, sizeof(float), 3, f);
        fwrite(m->nrm + 3 * i, sizeof(float), 3, f);
    }
    for (size_t t = 0; t < m->n_tri; t++) {
        unsigned char three = 3;
        int32_t v[3] = { (int32_t)m->tri[3 * t], (int32_t)m->tri[3 * t + 1],
                         (int32_t)m->tri[3 * t + 2] };
        fwrite(&three, 1, 1, f);
        fwrite(v, sizeof v, 1, f);
    }
    if (fclose(f)) {
        perror(path);
        exit(1);
    }
}

int
main(int argc, char **argv)
{
    const char *ply = NULL, *png = NULL, *threads = "1,2", *vol = NULL;
    double level = 40.5, az = 30, el = 10;
    int reps = 15;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--ply")) {
            ply = argv[i + 1];
        } else if (!strcmp(argv[i], "--png")) {
            png = argv[i + 1];
        } else if (!strcmp(argv[i], "--threads")) {
            threads = argv[i + 1];
        } else if (!strcmp(argv[i], "--reps")) {
            reps = atoi(argv[i + 1]);
        } else if (!strcmp(argv[i], "--vol")) {
            vol = argv[i + 1];
        } else if (!strcmp(argv[i], "--level")) {
            level = atof(argv[i + 1]);
        } else if (!strcmp(argv[i], "--az")) {
            az = atof(argv[i + 1]);
        } else if (!strcmp(argv[i], "--el")) {
            el = atof(argv[i + 1]);
        }
    }
    if (reps < 1 || reps > 1000) {
        reps = 15;
    }
    Mesh m;
    char input[300];
    if (vol) {
        Err e;
        Vol *v;
        IsoOpts o;
        iso_opts_default(&o);
        o.level = level;
        mesh_init(&m);
        if (vio_read(&v, vol, NULL, &e) || iso_extract(&m, v, &o, NULL, &e)) {
            die(&e);
        }
        vol_unref(v);
        const char *b = strrchr(vol, '/');
        snprintf(input, sizeof input, "%s@%g-%.2fM", b ? b + 1 : vol, level, m.n_tri / 1e6);
    } else {
        make_mesh(&m, 330);
        snprintf(input, sizeof input, "bumpy-%.1fM", m.n_tri / 1e6);
    }
    if (ply) {
        write_ply(&m, ply);
    }
    RastMesh rm = { &m, { 225, 190, 160 }, NULL };
    RastScene s;
    rast_scene_default(&s);
    s.meshes = &rm;
    s.n_meshes = 1;
    s.view.w = 800;
    s.view.h = 600;
    s.view.az = az;
    s.view.el = el;
    const char *p = threads;
    while (*p) {
        int th = atoi(p);
        s.threads = th;
        double t[1000];
        Err e;
        Img *im;
        if (rast_render(&im, &s, NULL, &e)) {
            die(&e);
        }
        if (png) {
            Pix *px = pix_from_img(im, 0, 255, &e);
            if (!px || out_png_write(png, px, NULL, &e)) {
                die(&e);
            }
            pix_free(px);
            png = NULL;
        }
        img_free(im);
        for (int r = 0; r < reps; r++) {
            double t0 = now_ms();
            if (rast_render(&im, &s, NULL, &e)) {
                die(&e);
            }
            t[r] = now_ms() - t0;
            img_free(im);
        }
        qsort(t, (size_t)reps, sizeof *t, cmp_d);
        printf("rast-800x600 %s %d %.2f\n", input, th, t[reps / 2]);
        fflush(stdout);
        while (*p && *p != ',') {
            p++;
        }
        if (*p == ',') {
            p++;
        }
    }
    mesh_done(&m);
    return 0;
}
