#include "mesh.h"

#include <string.h>

#include "alloc.h"

void
mesh_init(Mesh *m)
{
    memset(m, 0, sizeof *m);
}

void
mesh_done(Mesh *m)
{
    alloc_free(m->pos);
    alloc_free(m->nrm);
    alloc_free(m->tri);
    mesh_init(m);
}

static int
mesh_grow(void **p, size_t *cap, size_t want, size_t elem, const char *what, Err *e)
{
    if (want <= *cap) {
        return ERR_OK;
    }
    size_t ncap = *cap ? *cap : 1024;
    while (ncap < want) {
        ncap *= 2;
    }
    void *np = alloc_array(ncap, elem, what, e);
    if (!np) {
        return ERR_NOMEM;
    }
    if (*p) {
        memcpy(np, *p, *cap * elem);
        alloc_free(*p);
    }
    *p = np;
    *cap = ncap;
    return ERR_OK;
}

int
mesh_reserve(Mesh *m, size_t n_vert, size_t n_tri, Err *e)
{
    size_t cv = m->cap_vert;
    if (mesh_grow((void **)&m->pos, &cv, n_vert, 3 * sizeof(float), "mesh vertices", e)) {
        return ERR_NOMEM;
    }
    size_t cn = m->cap_vert;
    if (mesh_grow((void **)&m->nrm, &cn, n_vert, 3 * sizeof(float), "mesh normals", e)) {
        return ERR_NOMEM;
    }
    m->cap_vert = cv;
    return mesh_grow((void **)&m->tri, &m->cap_tri, n_tri, 3 * sizeof(uint32_t),
                     "mesh triangles", e);
}

long
mesh_vert_add(Mesh *m, const float p[3], const float n[3], Err *e)
{
    if (m->n_vert >= UINT32_MAX) {
        err_set(e, ERR_RANGE, "mesh has more than 2^32 vertices");
        return -1;
    }
    if (m->n_vert == m->cap_vert && mesh_reserve(m, m->n_vert + 1, m->n_tri, e)) {
        return -1;
    }
    float *dp = m->pos + 3 * m->n_vert, *dn = m->nrm + 3 * m->n_vert;
    memcpy(dp, p, 3 * sizeof(float));
    if (n) {
        memcpy(dn, n, 3 * sizeof(float));
    } else {
        memset(dn, 0, 3 * sizeof(float));
    }
    return (long)m->n_vert++;
}

int
mesh_tri_add(Mesh *m, uint32_t a, uint32_t b, uint32_t c, Err *e)
{
    if (m->n_tri == m->cap_tri && mesh_reserve(m, m->n_vert, m->n_tri + 1, e)) {
        return ERR_NOMEM;
    }
    uint32_t *t = m->tri + 3 * m->n_tri++;
    t[0] = a;
    t[1] = b;
    t[2] = c;
    return ERR_OK;
}
