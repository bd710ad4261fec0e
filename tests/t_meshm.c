/* Tests of the mesh measures on hand-made meshes with known answers. */
#include <math.h>
#include <string.h>

#include "alg/meshm.h"
#include "core/alloc.h"
#include "t.h"

/* Unit cube [0,1]^3 shifted by dx along x: 8 vertices, 12 outward triangles. */
static void
t_cube(Mesh *m, double dx)
{
    uint32_t b = (uint32_t)m->n_vert;
    for (int c = 0; c < 8; c++) {
        float p[3] = { (float)((c & 1) + dx), (float)(c >> 1 & 1), (float)(c >> 2 & 1) };
        mesh_vert_add(m, p, NULL, NULL);
    }
    static const uint8_t f[12][3] = {
        { 0, 2, 1 }, { 1, 2, 3 }, { 4, 5, 6 }, { 5, 7, 6 }, { 0, 1, 4 }, { 1, 5, 4 },
        { 2, 6, 3 }, { 3, 6, 7 }, { 0, 4, 2 }, { 2, 4, 6 }, { 1, 3, 5 }, { 3, 7, 5 },
    };
    for (int t = 0; t < 12; t++) {
        mesh_tri_add(m, b + f[t][0], b + f[t][1], b + f[t][2], NULL);
    }
}

static void
meshm_cube(void)
{
    Mesh m;
    mesh_init(&m);
    t_cube(&m, 0);
    MeshMeasure mm;
    Err e;
    T_EQ(meshm_measure(&mm, &m, &e), 0);
    T_NEAR(mm.area_mm2, 6.0, 1e-12);
    T_NEAR(mm.volume_mm3, 1.0, 1e-12);
    T_CHECK(mm.closed && mm.manifold && mm.oriented);
    T_EQ(mm.components, 1);
    T_EQ(mm.closed_components, 1);
    T_EQ(mm.euler, 2);
    T_EQ(mm.genus_total, 0);
    T_EQ(mm.edges, 18);
    T_EQ(mm.vertices_used, 8);
    T_NEAR(mm.bbox_max[0], 1.0, 0);
    T_EQ(mm.degenerate + mm.duplicate + mm.boundary_edges, 0);
    mesh_done(&m);
}

static void
meshm_two_cubes_components(void)
{
    Mesh m;
    mesh_init(&m);
    t_cube(&m, 0);
    t_cube(&m, 3);
    /* grow the second: scale x by 2 about x = 3 */
    for (size_t v = 8; v < 16; v++) {
        m.pos[3 * v] = 3 + 2 * (m.pos[3 * v] - 3);
    }
    MeshComp *cs;
    long n;
    MeshMeasure mm;
    Err e;
    T_EQ(meshm_components(&cs, &n, &mm, &m, &e), 0);
    T_EQ(n, 2);
    T_NEAR(mm.volume_mm3, 3.0, 1e-12);
    T_NEAR(cs[0].area_mm2, 10.0, 1e-12);   /* the larger first */
    T_NEAR(cs[0].volume_mm3, 2.0, 1e-12);
    T_NEAR(cs[1].volume_mm3, 1.0, 1e-12);
    T_NEAR(cs[0].bbox_min[0], 3.0, 0);
    T_EQ(cs[1].n_tri, 12);
    T_EQ(cs[1].euler, 2);
    alloc_free(cs);
    mesh_done(&m);
}

static void
meshm_open_flipped_and_bad(void)
{
    Mesh m;
    MeshMeasure mm;
    MeshComp *cs;
    long n;
    Err e;
    mesh_init(&m);
    t_cube(&m, 0);
    m.n_tri--;   /* a hole: one boundary loop of 3 edges; a disk */
    T_EQ(meshm_components(&cs, &n, &mm, &m, &e), 0);
    T_CHECK(!mm.closed && mm.manifold && mm.oriented);
    T_EQ(mm.boundary_edges, 3);
    T_EQ(cs[0].boundary_loops, 1);
    T_EQ(cs[0].euler, 1);
    T_EQ(cs[0].genus, 0);
    T_NEAR(mm.volume_mm3, 0.0, 0);   /* open: no enclosed volume */
    alloc_free(cs);
    m.n_tri++;
    uint32_t t = m.tri[0];   /* flip one triangle */
    m.tri[0] = m.tri[1];
    m.tri[1] = t;
    T_EQ(meshm_measure(&mm, &m, &e), 0);
    T_CHECK(mm.closed && mm.manifold && !mm.oriented);
    T_EQ(mm.misoriented_edges, 3);
    m.tri[1] = m.tri[0];
    m.tri[0] = t;
    /* a duplicate and a degenerate triangle; a third triangle on an edge */
    mesh_tri_add(&m, 0, 2, 1, NULL);
    mesh_tri_add(&m, 0, 0, 1, NULL);
    T_EQ(meshm_measure(&mm, &m, &e), 0);
    T_EQ(mm.duplicate, 1);
    T_EQ(mm.degenerate, 1);
    T_CHECK(!mm.manifold);
    T_CHECK(mm.nonmanifold_edges >= 1);
    m.tri[3 * m.n_tri - 1] = 99;
    T_EQ(meshm_measure(&mm, &m, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "vertex 99");
    mesh_done(&m);
}

/* Two triangles touching at one vertex: every edge fine, the vertex not. */
static void
meshm_bowtie_vertex(void)
{
    Mesh m;
    mesh_init(&m);
    float p[5][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { -1, 0, 0 }, { 0, -1, 0 } };
    for (int i = 0; i < 5; i++) {
        mesh_vert_add(&m, p[i], NULL, NULL);
    }
    mesh_tri_add(&m, 0, 1, 2, NULL);
    mesh_tri_add(&m, 0, 3, 4, NULL);
    MeshMeasure mm;
    Err e;
    T_EQ(meshm_measure(&mm, &m, &e), 0);
    T_EQ(mm.nonmanifold_vertices, 1);
    T_EQ(mm.nonmanifold_edges, 0);
    T_CHECK(!mm.manifold);
    T_EQ(mm.components, 1);
    T_NEAR(mm.area_mm2, 1.0, 1e-12);
    mesh_done(&m);
    mesh_init(&m);
    T_EQ(meshm_measure(&mm, &m, &e), 0);
    T_EQ(mm.components, 0);
    T_CHECK(mm.closed && mm.manifold);
}

void t_meshm(void);
void
t_meshm(void)
{
    T_RUN(meshm_cube);
    T_RUN(meshm_two_cubes_components);
    T_RUN(meshm_open_flipped_and_bad);
    T_RUN(meshm_bowtie_vertex);
}
