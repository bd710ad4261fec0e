/* Tests of the PLY and STL writers: files read back byte by byte. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "alg/iso.h"
#include "alg/phantom.h"
#include "core/alloc.h"
#include "io/meshio.h"
#include "io/rfile.h"
#include "t.h"

/* The file's bytes (NUL-terminated), or NULL. */
static unsigned char *
t_slurp(const char *path, size_t *n)
{
    char *b = NULL;
    Err e;
    err_clear(&e);
    return rfile_slurp(path, (size_t)1 << 28, &b, n, &e) ? NULL : (unsigned char *)b;
}

static float
t_f32(const unsigned char *p)
{
    uint32_t u = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
                 (uint32_t)p[3] << 24;
    float f;
    memcpy(&f, &u, 4);
    return f;
}

static uint32_t
t_u32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void
t_sphere_mesh(Mesh *m)
{
    Vol *v;
    Err e;
    phantom_make(&v, PHANTOM_SPHERE, 12, 2.0, NULL, &e);
    IsoOpts o;
    iso_opts_default(&o);
    mesh_init(m);
    iso_extract(m, v, &o, NULL, &e);
    vol_unref(v);
}

static void
meshio_ply_read_back(void)
{
    Mesh m;
    t_sphere_mesh(&m);
    T_CHECK(m.n_tri > 100);
    const char *p = t_tmp("meshio_s.ply");
    Err e;
    T_EQ(meshio_write(p, &m, &e), 0);
    size_t n;
    unsigned char *b = t_slurp(p, &n);
    T_CHECK(b != NULL);
    if (!b) {
        return;
    }
    char want[128];
    snprintf(want, sizeof want, "element vertex %zu\n", m.n_vert);
    T_CONTAINS((char *)b, want);
    snprintf(want, sizeof want, "element face %zu\n", m.n_tri);
    T_CONTAINS((char *)b, want);
    T_CONTAINS((char *)b, "format binary_little_endian 1.0\n");
    T_CONTAINS((char *)b, "property float nz\n");
    const char *end = strstr((char *)b, "end_header\n");
    T_CHECK(end != NULL);
    size_t h = (size_t)(end - (char *)b) + strlen("end_header\n");
    T_EQ(n, h + 24 * m.n_vert + 13 * m.n_tri);
    /* vertices 0 and last, their normals, the last triangle */
    const unsigned char *vd = b + h;
    T_NEAR(t_f32(vd), m.pos[0], 0);
    T_NEAR(t_f32(vd + 8), m.pos[2], 0);
    T_NEAR(t_f32(vd + 12), m.nrm[0], 0);
    size_t lv = m.n_vert - 1;
    T_NEAR(t_f32(vd + 24 * lv + 4), m.pos[3 * lv + 1], 0);
    const unsigned char *fd = vd + 24 * m.n_vert + 13 * (m.n_tri - 1);
    T_EQ(fd[0], 3);
    T_EQ(t_u32(fd + 1), m.tri[3 * m.n_tri - 3]);
    T_EQ(t_u32(fd + 9), m.tri[3 * m.n_tri - 1]);
    alloc_free(b);
    mesh_done(&m);
}

static void
meshio_stl_read_back(void)
{
    Mesh m;
    t_sphere_mesh(&m);
    const char *p = t_tmp("meshio_s.STL");
    Err e;
    T_EQ(meshio_write(p, &m, &e), 0);
    size_t n;
    unsigned char *b = t_slurp(p, &n);
    T_CHECK(b != NULL);
    if (!b) {
        return;
    }
    T_EQ(n, 84 + 50 * m.n_tri);
    T_CHECK(memcmp(b, "solid", 5) != 0);
    T_EQ(t_u32(b + 80), m.n_tri);
    /* triangle 0: its corners, and a unit normal pointing away from the centre */
    const unsigned char *t0 = b + 84;
    const float *a = m.pos + 3 * m.tri[0];
    T_NEAR(t_f32(t0 + 12), a[0], 0);
    T_NEAR(t_f32(t0 + 20), a[2], 0);
    const float *c = m.pos + 3 * m.tri[2];
    T_NEAR(t_f32(t0 + 36), c[0], 0);
    double nx = t_f32(t0), ny = t_f32(t0 + 4), nz = t_f32(t0 + 8);
    T_NEAR(nx * nx + ny * ny + nz * nz, 1.0, 1e-6);
    T_CHECK(nx * a[0] + ny * a[1] + nz * a[2] > 0);
    alloc_free(b);
    mesh_done(&m);
}

static void
meshio_errors(void)
{
    Mesh m;
    t_sphere_mesh(&m);
    Err e;
    T_EQ(meshio_write(t_tmp("meshio_x.obj"), &m, &e), ERR_USAGE);
    T_CONTAINS(e.msg, ".ply or .stl");
    T_EQ(meshio_write("/nonexistent-dir/x.ply", &m, &e), ERR_IO);
    m.tri[0] = (uint32_t)m.n_vert;
    T_EQ(meshio_write(t_tmp("meshio_bad.ply"), &m, &e), ERR_RANGE);
    mesh_done(&m);
    /* an empty mesh is a valid file */
    mesh_init(&m);
    T_EQ(meshio_write(t_tmp("meshio_empty.stl"), &m, &e), 0);
}

void t_meshio(void);
void
t_meshio(void)
{
    T_RUN(meshio_ply_read_back);
    T_RUN(meshio_stl_read_back);
    T_RUN(meshio_errors);
}
