/* mesh.h - indexed triangle mesh with shared vertices and per-vertex normals.
 *
 * Layer: core.  Positions and normals are float triples in patient mm;
 * triangles index vertices counter-clockwise seen from outside (outward
 * orientation).  An embedded struct: mesh_init / mesh_done.
 */
#ifndef ANAMICA_MESH_H
#define ANAMICA_MESH_H

#include <stddef.h>
#include <stdint.h>

#include "err.h"

typedef struct Mesh {
    size_t n_vert, n_tri;
    size_t cap_vert, cap_tri;
    float *pos;       /* owned: 3 * n_vert */
    float *nrm;       /* owned: 3 * n_vert (may be NULL: no normals) */
    uint32_t *tri;    /* owned: 3 * n_tri */
} Mesh;

void mesh_init(Mesh *m);
void mesh_done(Mesh *m);   /* frees and re-inits; safe on an inited mesh */

/* Grows capacity to at least n_vert vertices and n_tri triangles. */
int mesh_reserve(Mesh *m, size_t n_vert, size_t n_tri, Err *e);

/* Appends a vertex (normal may be NULL -> 0,0,0); returns its index or -1. */
long mesh_vert_add(Mesh *m, const float p[3], const float n[3], Err *e);
int mesh_tri_add(Mesh *m, uint32_t a, uint32_t b, uint32_t c, Err *e);

#endif
