/* meshio.c - PLY and STL writers (see meshio.h). */
#include "meshio.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "../core/bswap.h"
#include "afile.h"

/* Output is staged in a small buffer of little-endian records. */
typedef struct MeshioBuf {
    AFile *af;
    uint8_t b[1 << 16];
    size_t n;
    int rc;
    Err *e;
} MeshioBuf;

static void
meshio_flush(MeshioBuf *w)
{
    if (w->n && !w->rc) {
        w->rc = afile_write(w->af, w->b, w->n, w->e);
    }
    w->n = 0;
}

static void
meshio_put(MeshioBuf *w, const void *p, size_t n)
{
    if (w->n + n > sizeof w->b) {
        meshio_flush(w);
    }
    memcpy(w->b + w->n, p, n);
    w->n += n;
}

static void
meshio_f32(MeshioBuf *w, float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    if (!bswap_host_is_little()) {
        u = bswap_u32(u);
    }
    meshio_put(w, &u, 4);
}

static void
meshio_u32(MeshioBuf *w, uint32_t u)
{
    if (!bswap_host_is_little()) {
        u = bswap_u32(u);
    }
    meshio_put(w, &u, 4);
}

static int
meshio_check(const char *path, const Mesh *m, Err *e)
{
    if (m->n_vert > INT32_MAX || m->n_tri > UINT32_MAX) {
        return err_set(e, ERR_RANGE, "%s: mesh too large for the format (%zu vertices, %zu "
                       "triangles)", path, m->n_vert, m->n_tri);
    }
    for (size_t i = 0; i < 3 * m->n_tri; i++) {
        if (m->tri[i] >= m->n_vert) {
            return err_set(e, ERR_RANGE, "%s: triangle %zu refers to vertex %u of %zu", path,
                           i / 3, m->tri[i], m->n_vert);
        }
    }
    return ERR_OK;
}

static int
meshio_finish(MeshioBuf *w, AFile *af, Err *e)
{
    meshio_flush(w);
    if (w->rc) {
        afile_abort(af);
        return w->rc;
    }
    return afile_commit(af, e);
}

int
meshio_write_ply(const char *path, const Mesh *m, Err *e)
{
    int rc = meshio_check(path, m, e);
    if (rc) {
        return rc;
    }
    AFile af;
    if ((rc = afile_open(&af, path, false, e))) {
        return rc;
    }
    static _Thread_local MeshioBuf w;
    w.af = &af;
    w.e = e;
    w.n = 0;
    w.rc = 0;
    char hdr[512];
    int hn = snprintf(hdr, sizeof hdr,
                      "ply\nformat binary_little_endian 1.0\ncomment anamica isosurface, "
                      "patient mm (RAS+)\nelement vertex %zu\nproperty float x\n"
                      "property float y\nproperty float z\n%s"
                      "element face %zu\nproperty list uchar int vertex_indices\nend_header\n",
                      m->n_vert,
                      m->nrm ? "property float nx\nproperty float ny\nproperty float nz\n" : "",
                      m->n_tri);
    meshio_put(&w, hdr, (size_t)hn);
    for (size_t i = 0; i < m->n_vert && !w.rc; i++) {
        for (int a = 0; a < 3; a++) {
            meshio_f32(&w, m->pos[3 * i + a]);
        }
        if (m->nrm) {
            for (int a = 0; a < 3; a++) {
                meshio_f32(&w, m->nrm[3 * i + a]);
            }
        }
    }
    for (size_t t = 0; t < m->n_tri && !w.rc; t++) {
        uint8_t three = 3;
        meshio_put(&w, &three, 1);
        for (int k = 0; k < 3; k++) {
            meshio_u32(&w, m->tri[3 * t + k]);
        }
    }
    return meshio_finish(&w, &af, e);
}

int
meshio_write_stl(const char *path, const Mesh *m, Err *e)
{
    int rc = meshio_check(path, m, e);
    if (rc) {
        return rc;
    }
    AFile af;
    if ((rc = afile_open(&af, path, false, e))) {
        return rc;
    }
    static _Thread_local MeshioBuf w;
    w.af = &af;
    w.e = e;
    w.n = 0;
    w.rc = 0;
    uint8_t hdr[80];
    memset(hdr, ' ', sizeof hdr);
    /* must not start with "solid": readers would take it for ASCII STL */
    const char *txt = "binary STL from anamica, patient mm (RAS+)";
    memcpy(hdr, txt, strlen(txt));
    meshio_put(&w, hdr, sizeof hdr);
    meshio_u32(&w, (uint32_t)m->n_tri);
    for (size_t t = 0; t < m->n_tri && !w.rc; t++) {
        const float *p[3];
        for (int k = 0; k < 3; k++) {
            p[k] = m->pos + 3 * (size_t)m->tri[3 * t + k];
        }
        double u[3], v[3], n[3];
        for (int a = 0; a < 3; a++) {
            u[a] = (double)p[1][a] - p[0][a];
            v[a] = (double)p[2][a] - p[0][a];
        }
        n[0] = u[1] * v[2] - u[2] * v[1];
        n[1] = u[2] * v[0] - u[0] * v[2];
        n[2] = u[0] * v[1] - u[1] * v[0];
        double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (int a = 0; a < 3; a++) {
            meshio_f32(&w, len > 0 ? (float)(n[a] / len) : 0.0f);
        }
        for (int k = 0; k < 3; k++) {
            for (int a = 0; a < 3; a++) {
                meshio_f32(&w, p[k][a]);
            }
        }
        uint16_t attr = 0;
        meshio_put(&w, &attr, 2);
    }
    return meshio_finish(&w, &af, e);
}

int
meshio_write(const char *path, const Mesh *m, Err *e)
{
    size_t n = strlen(path);
    if (n >= 4 && strcasecmp(path + n - 4, ".ply") == 0) {
        return meshio_write_ply(path, m, e);
    }
    if (n >= 4 && strcasecmp(path + n - 4, ".stl") == 0) {
        return meshio_write_stl(path, m, e);
    }
    return err_set(e, ERR_USAGE, "%s: unknown mesh format; the name must end in .ply or .stl",
                   path);
}
