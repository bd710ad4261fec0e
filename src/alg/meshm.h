/* meshm.h - measures of a triangle mesh: area, enclosed volume, topology.
 *
 * Layer: alg.  All lengths in the mesh's units (patient mm for isosurfaces).
 *   area        sum of the triangle areas;
 *   volume      divergence theorem, sum over closed components of the signed
 *               tetrahedron volumes (positive for outward orientation);
 *   components  connected through shared vertices;
 *   euler       V - E + F (vertices used by triangles, undirected edges);
 *   genus       (2 - euler - boundary loops) / 2 per component;
 *   closed      every edge has exactly two triangles;
 *   manifold    every edge at most two triangles and the triangles around
 *               every vertex form one fan;
 *   oriented    every edge shared by two triangles is used in opposite
 *               directions (consistent winding).
 * Counts of degenerate (zero-area or repeated-vertex) and duplicate
 * (same three vertices) triangles are reported too.  Linear time and
 * memory (about 40 bytes per triangle while measuring).
 */
#ifndef ANAMICA_MESHM_H
#define ANAMICA_MESHM_H

#include <stdbool.h>

#include "../core/err.h"
#include "../core/mesh.h"

typedef struct MeshMeasure {
    double area_mm2, volume_mm3;
    long components;
    long euler;
    bool closed, manifold, oriented;
    double bbox_min[3], bbox_max[3];   /* of the vertices used by triangles; 0 if none */
    long genus_total;
    /* details */
    long closed_components;
    long vertices_used;
    long edges;
    long boundary_edges;               /* edges with one triangle */
    long nonmanifold_edges;            /* edges with more than two */
    long nonmanifold_vertices;         /* vertices whose triangles form several fans */
    long misoriented_edges;            /* two triangles using the edge the same way */
    long degenerate;                   /* zero area or a repeated vertex */
    long duplicate;                    /* same vertex set as an earlier triangle */
    long nonfinite;                    /* vertices with a NaN or infinite coordinate */
} MeshMeasure;

typedef struct MeshComp {
    long n_vert, n_edge, n_tri;
    long euler, genus, boundary_loops;
    bool closed;
    double area_mm2, volume_mm3;       /* volume 0 unless closed */
    double bbox_min[3], bbox_max[3];
} MeshComp;

/* Fills *out.  ERR_FORMAT when a triangle refers to a missing vertex. */
int meshm_measure(MeshMeasure *out, const Mesh *m, Err *e);

/* As meshm_measure (out may be NULL) and the components, largest area
 * first, in *comps (free with alloc_free; NULL when there are none). */
int meshm_components(MeshComp **comps, long *n_comps, MeshMeasure *out, const Mesh *m, Err *e);

#endif
