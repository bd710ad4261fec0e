/* Tests of marching cubes: case tables against the trilinear interpolant,
 * closed manifolds on random fields, phantoms' area and volume, ties. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "alg/iso.h"
#include "alg/iso_tables.h"
#include "alg/meshm.h"
#include "alg/phantom.h"
#include "core/alloc.h"
#include "core/mat.h"
#include "io/vio.h"
#include "t.h"

/* xorshift, fixed seeds */
static uint64_t iso_rng = 88172645463325252ULL;

static double
t_iso_rand(void)
{
    iso_rng ^= iso_rng << 13;
    iso_rng ^= iso_rng >> 7;
    iso_rng ^= iso_rng << 17;
    return (double)(iso_rng >> 11) / 9007199254740992.0;
}

static Vol *
t_iso_vol(int nx, int ny, int nz, const float *vals)
{
    Err e;
    size_t d[3] = { (size_t)nx, (size_t)ny, (size_t)nz };
    Vol *v = vol_new(VOL_F32, d, "t", &e);
    if (v && vals) {
        memcpy(v->data, vals, sizeof(float) * (size_t)nx * ny * nz);
    }
    return v;
}

static int
t_iso_run(Mesh *m, Vol *v, double level, int threads, Err *e)
{
    IsoOpts o;
    iso_opts_default(&o);
    o.level = level;
    o.threads = threads;
    mesh_init(m);
    return iso_extract(m, v, &o, NULL, e);
}

/* Trilinear value of corner values g at (x, y, z) in [0,1]^3. */
static double
t_iso_tri(const double g[8], double x, double y, double z)
{
    double v = 0;
    for (int c = 0; c < 8; c++) {
        v += g[c] * ((c & 1) ? x : 1 - x) * ((c & 2) ? y : 1 - y) * ((c & 4) ? z : 1 - z);
    }
    return v;
}

/* Components of {g >= 0} and {g < 0} of the interpolant sampled at N^3. */
enum { TN = 41 };
static int t_lab[TN * TN * TN], t_stack[TN * TN * TN];
static uint8_t t_in[TN * TN * TN];

static void
t_iso_regions(const double g[8], int *nin, int *nout)
{
    for (int z = 0; z < TN; z++) {
        for (int y = 0; y < TN; y++) {
            for (int x = 0; x < TN; x++) {
                int i = x + TN * (y + TN * z);
                t_in[i] = t_iso_tri(g, x / (TN - 1.0), y / (TN - 1.0), z / (TN - 1.0)) >= 0;
                t_lab[i] = -1;
            }
        }
    }
    *nin = *nout = 0;
    for (int i = 0; i < TN * TN * TN; i++) {
        if (t_lab[i] >= 0) {
            continue;
        }
        if (t_in[i]) {
            (*nin)++;
        } else {
            (*nout)++;
        }
        int sp = 0;
        t_stack[sp++] = i;
        t_lab[i] = 1;
        while (sp) {
            int j = t_stack[--sp];
            int x = j % TN, y = j / TN % TN, z = j / (TN * TN);
            int nb[6] = { x > 0 ? j - 1 : -1, x < TN - 1 ? j + 1 : -1,
                          y > 0 ? j - TN : -1, y < TN - 1 ? j + TN : -1,
                          z > 0 ? j - TN * TN : -1, z < TN - 1 ? j + TN * TN : -1 };
            for (int k = 0; k < 6; k++) {
                if (nb[k] >= 0 && t_lab[nb[k]] < 0 && t_in[nb[k]] == t_in[i]) {
                    t_lab[nb[k]] = 1;
                    t_stack[sp++] = nb[k];
                }
            }
        }
    }
}

/* Entry of corner values g, and whether small changes of g keep it. */
static int
t_iso_key(const double g[8], bool *stable)
{
    const IsoTables *t = iso_tables();
    int cfg = 0;
    for (int c = 0; c < 8; c++) {
        cfg |= (g[c] >= 0) << c;
    }
    int k = iso_key(t, cfg, g);
    *stable = true;
    for (int r = 0; r < 12; r++) {
        double h[8];
        for (int c = 0; c < 8; c++) {
            h[c] = g[c] * (1 + 0.06 * (t_iso_rand() - 0.5)) + 0.02 * (t_iso_rand() - 0.5);
            if ((h[c] >= 0) != (g[c] >= 0)) {
                h[c] = g[c];
            }
        }
        if (iso_key(t, cfg, h) != k) {
            *stable = false;
        }
    }
    return k;
}

/* Decodes an entry index into (configuration, face key, interior bits). */
static void
t_iso_decode(int ent, int *cfg, int *fb, int *ib)
{
    const IsoTables *t = iso_tables();
    for (int c = 0; c < 256; c++) {
        int n = t->cfg[c].simple ? 1 : 16 << t->cfg[c].namb;
        if (ent >= t->cfg[c].base && ent < t->cfg[c].base + n) {
            *cfg = c;
            *fb = (ent - t->cfg[c].base) >> 4;
            *ib = (ent - t->cfg[c].base) & 15;
            return;
        }
    }
    *cfg = *fb = *ib = -1;
}

/* One cell: the mesh iso_extract makes for it must have the interpolant's
 * topology: pieces = components, each planar with its boundary loops. */
static bool
t_iso_cell_check(const double g[8], bool verbose)
{
    int cfg, fb, ib;
    bool stable;
    int k = t_iso_key(g, &stable);
    t_iso_decode(k, &cfg, &fb, &ib);
    int nin, nout, ein, eout;
    t_iso_regions(g, &nin, &nout);
    iso_case_regions(cfg, fb, ib, &ein, &eout);
    bool ok = nin == ein && nout == eout;
    float vals[8];
    for (int c = 0; c < 8; c++) {
        vals[c] = (float)g[c];
    }
    Vol *v = t_iso_vol(2, 2, 2, vals);
    Mesh m;
    Err e;
    MeshMeasure mm;
    MeshComp *cs = NULL;
    long nc = 0;
    t_iso_run(&m, v, 0.0, 1, &e);
    meshm_components(&cs, &nc, &mm, &m, &e);
    const IsoEnt *en = &iso_tables()->ent[k];
    ok &= nc == en->groups && mm.manifold && mm.oriented && mm.degenerate == 0 &&
          mm.duplicate == 0;
    for (long i = 0; i < nc; i++) {
        ok &= cs[i].genus == 0 && cs[i].boundary_loops >= 1 && cs[i].boundary_loops <= 2;
    }
    if (!ok && verbose) {
        printf("  cell cfg %d fb %d ib %d: regions in %d/%d out %d/%d, pieces %ld/%d\n", cfg,
               fb, ib, nin, ein, nout, eout, nc, en->groups);
    }
    alloc_free(cs);
    mesh_done(&m);
    vol_unref(v);
    return ok;
}

static void
iso_tables_built(void)
{
    const IsoTables *t = iso_tables();
    T_CHECK(t->ok);
    /* only case 13 combinations that the interpolant cannot produce (a
     * region graph with a cycle) lack a construction; the sampling below
     * never meets them */
    int fb_cfg_ok = 1;
    for (int c = 0; c < 256; c++) {
        int n = t->cfg[c].simple ? 1 : 16 << t->cfg[c].namb;
        for (int k = 0; k < n; k++) {
            if (t->ent[t->cfg[c].base + k].fallback && c != 105 && c != 150) {
                fb_cfg_ok = 0;
            }
        }
    }
    T_CHECK(fb_cfg_ok);
    T_CHECK(t->n_fallback <= 24);
    T_EQ(t->cfg[0].simple, 1);
    T_EQ(t->ent[t->cfg[1].base].ntri, 1);
    /* case 2 (an edge's two corners): a quad in two triangles */
    T_EQ(t->ent[t->cfg[3].base].ntri, 2);
    /* case 8 (one face's four corners) likewise; case 5 a pentagon */
    T_EQ(t->ent[t->cfg[15].base].ntri, 2);
    T_EQ(t->ent[t->cfg[7].base].ntri, 3);
    /* 72 + 30 + 16 + 2 configurations have ambiguous faces, 2 of them six */
    int amb = 0, six = 0, tubes = 0;
    for (int c = 0; c < 256; c++) {
        amb += t->cfg[c].namb > 0;
        six += t->cfg[c].namb == 6;
    }
    for (int i = 0; i < t->n_ent; i++) {
        tubes += t->ent[i].tubes > 0;
        for (int k = 0; k < 3 * t->ent[i].ntri; k++) {
            T_CHECK(t->tri[3 * t->ent[i].tri + k] < 12 + t->ent[i].nextra);
        }
    }
    T_EQ(amb, 120);
    T_EQ(six, 2);
    T_CHECK(tubes > 0);
}

/* Every one of the 256 configurations, several corner value sets each. */
static void
iso_all_configs_topology(void)
{
    iso_rng = 1234567;
    int bad = 0, checked = 0;
    for (int cfg = 1; cfg < 255; cfg++) {
        int done = 0;
        for (int trial = 0; trial < 200 && done < 3; trial++) {
            double g[8];
            for (int c = 0; c < 8; c++) {
                double a = 0.2 + t_iso_rand();
                g[c] = (cfg >> c & 1) ? a : -a;
            }
            bool stable;
            t_iso_key(g, &stable);
            if (!stable) {
                continue;
            }
            done++;
            checked++;
            bad += !t_iso_cell_check(g, bad < 5);
        }
        T_CHECK(done > 0);
    }
    T_EQ(bad, 0);
    T_CHECK(checked >= 3 * 254 - 10);
}

/* Every reachable case (configuration x face decisions x interior
 * decisions: all Marching Cubes 33 sub-cases, up to symmetry, and more) is
 * found by sampling and checked against the interpolant. */
static void
iso_all_subcases_topology(void)
{
    const IsoTables *t = iso_tables();
    static bool seen[16384];
    memset(seen, 0, sizeof seen);
    iso_rng = 99991;
    int found = 0, bad = 0, tubes = 0, centres = 0;
    for (int cfg = 1; cfg < 255; cfg++) {
        if (t->cfg[cfg].simple) {
            continue;
        }
        for (int trial = 0; trial < 3000; trial++) {
            double g[8];
            for (int c = 0; c < 8; c++) {
                double a = 0.05 + t_iso_rand();
                a = a * a;
                g[c] = (cfg >> c & 1) ? a : -a;
            }
            bool stable;
            int k = t_iso_key(g, &stable);
            if (!stable || seen[k]) {
                continue;
            }
            seen[k] = true;
            found++;
            T_EQ(t->ent[k].fallback, 0);
            tubes += t->ent[k].tubes > 0;
            centres += t->ent[k].nextra > 0;
            bad += !t_iso_cell_check(g, bad < 5);
        }
    }
    printf("  %d cases met and checked (%d with a tube, %d with a centre vertex)\n", found,
           tubes, centres);
    T_EQ(bad, 0);
    T_CHECK(found >= 600);
    T_CHECK(tubes >= 50);
}

/* Random small fields, outside on the border: closed oriented manifolds. */
static void
t_iso_random_fields(int count, int levels, bool ties)
{
    int bad = 0;
    for (int n = 0; n < count; n++) {
        int nx = 3 + (int)(t_iso_rand() * 6), ny = 3 + (int)(t_iso_rand() * 6);
        int nz = 3 + (int)(t_iso_rand() * 6);
        Vol *v = t_iso_vol(nx, ny, nz, NULL);
        float *f = v->data;
        for (int z = 0; z < nz; z++) {
            for (int y = 0; y < ny; y++) {
                for (int x = 0; x < nx; x++) {
                    bool border = x == 0 || y == 0 || z == 0 || x == nx - 1 || y == ny - 1 ||
                                  z == nz - 1;
                    double r = t_iso_rand() * 2 - 1;
                    if (ties) {
                        r = floor(r * levels + 0.5) / levels;   /* many samples == 0 */
                    }
                    *f++ = border ? -1.0f : (float)r;
                }
            }
        }
        if (n % 7 == 3) {
            /* a mirrored, sheared, anisotropic frame */
            Mat4 mt;
            mat4_identity(&mt);
            mt.m[0][0] = -0.7;
            mt.m[0][1] = 0.2;
            mt.m[1][1] = 1.3;
            mt.m[2][2] = 2.5;
            mt.m[2][0] = 0.3;
            vol_geometry_set(v, &mt, VOL_XFORM_HEADER);
        }
        Mesh m;
        Err e;
        MeshMeasure mm;
        int rc = t_iso_run(&m, v, 0.0, 1 + n % 3, &e);
        rc |= meshm_measure(&mm, &m, &e);
        bool ok = rc == 0 && mm.closed && mm.manifold && mm.oriented && mm.degenerate == 0 &&
                  mm.duplicate == 0 && mm.nonfinite == 0 && (m.n_tri == 0 || mm.volume_mm3 > 0);
        /* closed surfaces: Euler characteristic even, genus >= 0 */
        ok &= (mm.euler % 2) == 0 && mm.genus_total >= 0;
        if (!ok && bad < 3) {
            printf("  field %d (%dx%dx%d): closed %d manifold %d oriented %d degenerate %ld "
                   "duplicate %ld volume %g\n", n, nx, ny, nz, mm.closed, mm.manifold,
                   mm.oriented, mm.degenerate, mm.duplicate, mm.volume_mm3);
        }
        bad += !ok;
        mesh_done(&m);
        vol_unref(v);
    }
    T_EQ(bad, 0);
}

static void
iso_random_fields_closed(void)
{
    iso_rng = 4242;
    t_iso_random_fields(3000, 0, false);
}

/* Integer-like fields at an integer level: a third of the samples equal it. */
static void
iso_random_fields_with_ties(void)
{
    iso_rng = 777;
    t_iso_random_fields(2000, 1, true);
    t_iso_random_fields(1000, 2, true);
}

/* Inside where >= level: a block of samples exactly at the level, its
 * faces whole cell faces at the level, is enclosed without holes. */
static void
iso_whole_faces_at_level(void)
{
    int n = 8;
    Vol *v = t_iso_vol(n, n, n, NULL);
    float *f = v->data;
    for (int z = 0; z < n; z++) {
        for (int y = 0; y < n; y++) {
            for (int x = 0; x < n; x++) {
                bool blk = x >= 2 && x <= 5 && y >= 2 && y <= 5 && z >= 2 && z <= 5;
                bool core = x >= 3 && x <= 4 && y >= 3 && y <= 4 && z >= 3 && z <= 4;
                *f++ = core ? 20.0f : (blk ? 10.0f : 0.0f);
            }
        }
    }
    Mesh m;
    Err e;
    MeshMeasure mm;
    T_EQ(t_iso_run(&m, v, 10.0, 2, &e), 0);
    T_EQ(meshm_measure(&mm, &m, &e), 0);
    T_CHECK(mm.closed && mm.manifold && mm.oriented);
    T_EQ(mm.degenerate, 0);
    T_EQ(mm.duplicate, 0);
    T_EQ(mm.components, 1);
    T_EQ(mm.genus_total, 0);
    /* the surface hugs the block's samples: 1/512 of a voxel outside them */
    T_NEAR(mm.bbox_min[0], 2 - 1.0 / 512, 1e-5);
    T_NEAR(mm.bbox_max[2], 5 + 1.0 / 512, 1e-5);
    mesh_done(&m);
    /* and at the level of the core, the block's samples are outside */
    T_EQ(t_iso_run(&m, v, 20.0, 1, &e), 0);
    T_EQ(meshm_measure(&mm, &m, &e), 0);
    T_CHECK(mm.closed && mm.manifold && mm.oriented);
    T_NEAR(mm.bbox_min[0], 3 - 1.0 / 512, 1e-5);
    mesh_done(&m);
    /* a whole slab at the level touching the border: open only at the border */
    f = v->data;
    for (int i = 0; i < n * n * n; i++) {
        f[i] = (i / (n * n)) <= 3 ? 10.0f : 5.0f;
    }
    T_EQ(t_iso_run(&m, v, 10.0, 1, &e), 0);
    T_EQ(meshm_measure(&mm, &m, &e), 0);
    T_EQ(m.n_tri, 2 * (n - 1) * (n - 1));
    T_CHECK(mm.manifold && mm.oriented);
    T_EQ(mm.degenerate, 0);
    T_NEAR(mm.area_mm2, (n - 1) * (n - 1), 1e-9);
    mesh_done(&m);
    vol_unref(v);
}

static void
iso_constant_and_out_of_range(void)
{
    float vals[27];
    for (int i = 0; i < 27; i++) {
        vals[i] = 5.0f;
    }
    Vol *v = t_iso_vol(3, 3, 3, vals);
    Mesh m;
    Err e;
    T_EQ(t_iso_run(&m, v, 5.0, 0, &e), 0);
    T_EQ(m.n_tri, 0);
    T_EQ(m.n_vert, 0);
    T_EQ(t_iso_run(&m, v, 1e30, 0, &e), 0);
    T_EQ(m.n_tri, 0);
    T_EQ(t_iso_run(&m, v, -1e30, 0, &e), 0);
    T_EQ(m.n_tri, 0);
    T_EQ(t_iso_run(&m, v, NAN, 0, &e), ERR_RANGE);
    vol_unref(v);
}

/* One cell, corner 0 inside: one triangle on the three edges of corner 0. */
static void
iso_two_by_two(void)
{
    float vals[8] = { 3, -1, -1, -1, -1, -1, -1, -1 };
    Vol *v = t_iso_vol(2, 2, 2, vals);
    vol_spacing_set(v, 2.0, 3.0, 4.0);
    Mesh m;
    Err e;
    T_EQ(t_iso_run(&m, v, 1.0, 1, &e), 0);
    T_EQ(m.n_tri, 1);
    T_EQ(m.n_vert, 3);
    /* crossings at 0.5 of each edge: (1, 0, 0), (0, 1.5, 0), (0, 0, 2) mm */
    double sum[3] = { 0, 0, 0 };
    for (size_t i = 0; i < 3; i++) {
        for (int a = 0; a < 3; a++) {
            sum[a] += m.pos[3 * i + a];
        }
    }
    T_NEAR(sum[0], 1.0, 1e-6);
    T_NEAR(sum[1], 1.5, 1e-6);
    T_NEAR(sum[2], 2.0, 1e-6);
    /* outward: the face normal points away from corner 0 */
    const float *p0 = m.pos + 3 * m.tri[0], *p1 = m.pos + 3 * m.tri[1], *p2 = m.pos + 3 * m.tri[2];
    double u[3], w[3];
    for (int a = 0; a < 3; a++) {
        u[a] = p1[a] - p0[a];
        w[a] = p2[a] - p0[a];
    }
    double nx = u[1] * w[2] - u[2] * w[1], ny = u[2] * w[0] - u[0] * w[2];
    double nz = u[0] * w[1] - u[1] * w[0];
    T_CHECK(nx > 0 && ny > 0 && nz > 0);
    /* vertex normals agree: outward, unit length */
    for (size_t i = 0; i < 3; i++) {
        const float *n = m.nrm + 3 * i;
        T_CHECK(n[0] > 0 && n[1] > 0 && n[2] > 0);
        T_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0, 1e-5);
    }
    mesh_done(&m);
    vol_unref(v);
}

static void
iso_bad_geometry(void)
{
    float vals[8] = { 3, -1, -1, -1, -1, -1, -1, -1 };
    Vol *v = t_iso_vol(2, 2, 2, vals);
    Mesh m;
    Err e;
    vol_spacing_set(v, 0.0, 1.0, 1.0);
    T_EQ(t_iso_run(&m, v, 0.0, 1, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "spacing");
    T_EQ(m.n_tri, 0);
    v->spacing[0] = -1.0;
    T_EQ(t_iso_run(&m, v, 0.0, 1, &e), ERR_RANGE);
    vol_spacing_set(v, 1.0, 1.0, 1.0);
    IsoOpts o;
    iso_opts_default(&o);
    o.box1[0] = 2;
    o.box1[1] = 1;
    o.box1[2] = 1;
    mesh_init(&m);
    T_EQ(iso_extract(&m, v, &o, NULL, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "box");
    o.box1[0] = 1;
    o.step = 0;
    T_EQ(iso_extract(&m, v, &o, NULL, &e), ERR_RANGE);
    vol_unref(v);
}

/* Phantom errors at three sizes: bounds measured (doc/iso.md) with margin,
 * and shrinking with refinement. */
static void
t_iso_phantom(PhantomKind k, const double *amax, const double *vmax, long genus)
{
    double pa = 1, pv = 1;
    int sizes[3] = { 24, 48, 96 };
    for (int i = 0; i < 3; i++) {
        Vol *v;
        PhantomInfo info;
        Err e;
        T_EQ(phantom_make(&v, k, sizes[i], 0.8, &info, &e), 0);
        Mesh m;
        MeshMeasure mm;
        T_EQ(t_iso_run(&m, v, 0.0, 0, &e), 0);
        T_EQ(meshm_measure(&mm, &m, &e), 0);
        T_CHECK(mm.closed && mm.manifold && mm.oriented);
        T_EQ(mm.components, 1);
        T_EQ(mm.genus_total, genus);
        T_EQ(mm.degenerate + mm.duplicate, 0);
        double ea = fabs(mm.area_mm2 / info.area_mm2 - 1);
        double ev = fabs(mm.volume_mm3 / info.volume_mm3 - 1);
        printf("  %s n=%d: area error %.3g%%, volume error %.3g%%\n", phantom_name(k), sizes[i],
               100 * ea, 100 * ev);
        T_CHECK(ea < amax[i]);
        T_CHECK(ev < vmax[i]);
        T_CHECK(ea < pa && ev < pv);
        pa = ea;
        pv = ev;
        mesh_done(&m);
        vol_unref(v);
    }
}

static void
iso_sphere_accuracy(void)
{
    const double a[3] = { 0.02, 0.006, 0.0015 }, v[3] = { 0.02, 0.006, 0.0015 };
    t_iso_phantom(PHANTOM_SPHERE, a, v, 0);
}

static void
iso_torus_accuracy(void)
{
    const double a[3] = { 0.03, 0.01, 0.003 }, v[3] = { 0.06, 0.02, 0.005 };
    t_iso_phantom(PHANTOM_TORUS, a, v, 1);
}

/* Normals of the sphere point outward along the radius. */
static void
iso_sphere_normals(void)
{
    Vol *v;
    Err e;
    T_EQ(phantom_make(&v, PHANTOM_SPHERE, 40, 1.0, NULL, &e), 0);
    Mesh m;
    T_EQ(t_iso_run(&m, v, 0.0, 2, &e), 0);
    double worst = 1;
    for (size_t i = 0; i < m.n_vert; i++) {
        const float *p = m.pos + 3 * i, *n = m.nrm + 3 * i;
        double r = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        double d = (p[0] * n[0] + p[1] * n[1] + p[2] * n[2]) / r;
        worst = d < worst ? d : worst;
    }
    T_CHECK(worst > 0.995);
    mesh_done(&m);
    vol_unref(v);
}

/* Any thread count gives the same mesh, bit for bit. */
static void
iso_threads_identical(void)
{
    Vol *v;
    Err e;
    T_EQ(phantom_make(&v, PHANTOM_SHEPP_LOGAN, 48, 1.0, NULL, &e), 0);
    Mesh a, b;
    T_EQ(t_iso_run(&a, v, 0.1, 1, &e), 0);
    T_CHECK(a.n_tri > 1000);
    int counts[4] = { 2, 3, 7, 40 };
    for (int i = 0; i < 4; i++) {
        T_EQ(t_iso_run(&b, v, 0.1, counts[i], &e), 0);
        T_EQ(b.n_tri, a.n_tri);
        T_EQ(b.n_vert, a.n_vert);
        if (b.n_tri == a.n_tri && b.n_vert == a.n_vert) {
            T_CHECK(memcmp(a.tri, b.tri, 12 * a.n_tri) == 0);
            T_CHECK(memcmp(a.pos, b.pos, 12 * a.n_vert) == 0);
            T_CHECK(memcmp(a.nrm, b.nrm, 12 * a.n_vert) == 0);
        }
        mesh_done(&b);
    }
    MeshMeasure mm;
    T_EQ(meshm_measure(&mm, &a, &e), 0);
    T_CHECK(mm.closed && mm.manifold && mm.oriented);
    mesh_done(&a);
    vol_unref(v);
}

/* Sub-box: open where the box cuts; step 2: a coarser, similar surface. */
static void
iso_box_and_step(void)
{
    Vol *v;
    PhantomInfo info;
    Err e;
    T_EQ(phantom_make(&v, PHANTOM_SPHERE, 64, 1.0, &info, &e), 0);
    IsoOpts o;
    iso_opts_default(&o);
    Mesh full, m;
    MeshMeasure mf, mm;
    mesh_init(&full);
    T_EQ(iso_extract(&full, v, &o, NULL, &e), 0);
    T_EQ(meshm_measure(&mf, &full, &e), 0);
    o.step = 2;
    mesh_init(&m);
    T_EQ(iso_extract(&m, v, &o, NULL, &e), 0);
    T_EQ(meshm_measure(&mm, &m, &e), 0);
    T_CHECK(mm.closed && mm.manifold);
    T_CHECK(m.n_tri < full.n_tri / 3);
    T_NEAR(mm.area_mm2 / info.area_mm2, 1.0, 0.02);
    T_NEAR(mm.volume_mm3 / info.volume_mm3, 1.0, 0.02);
    mesh_done(&m);
    /* the half x >= 32 (index): open on the cut, x of every vertex >= 32 - 31.5 */
    o.step = 1;
    o.box0[0] = 32;
    o.box1[0] = 63;
    o.box1[1] = 63;
    o.box1[2] = 63;
    mesh_init(&m);
    T_EQ(iso_extract(&m, v, &o, NULL, &e), 0);
    T_EQ(meshm_measure(&mm, &m, &e), 0);
    T_CHECK(!mm.closed && mm.manifold && mm.oriented);
    T_NEAR(mm.bbox_min[0], 0.5, 1e-6);
    T_NEAR(mm.area_mm2, 0.5 * mf.area_mm2, 0.03 * mf.area_mm2);
    mesh_done(&m);
    mesh_done(&full);
    vol_unref(v);
}

/* A mirroring matrix keeps the winding outward (positive volume). */
static void
iso_mirrored_matrix(void)
{
    Vol *v;
    Err e;
    PhantomInfo info;
    T_EQ(phantom_make(&v, PHANTOM_SPHERE, 32, 1.0, &info, &e), 0);
    Mat4 m4 = v->ijk_to_ras;
    m4.m[0][0] = -1.0;
    m4.m[0][3] = 15.5;
    vol_geometry_set(v, &m4, VOL_XFORM_HEADER);
    Mesh m;
    MeshMeasure mm;
    T_EQ(t_iso_run(&m, v, 0.0, 0, &e), 0);
    T_EQ(meshm_measure(&mm, &m, &e), 0);
    T_CHECK(mm.closed && mm.oriented);
    T_NEAR(mm.volume_mm3 / info.volume_mm3, 1.0, 0.02);
    /* normals still outward */
    const float *p = m.pos, *n = m.nrm;
    T_CHECK(p[0] * n[0] + p[1] * n[1] + p[2] * n[2] > 0);
    mesh_done(&m);
    vol_unref(v);
}

static void
iso_cancel(void)
{
    Vol *v;
    Err e;
    T_EQ(phantom_make(&v, PHANTOM_SPHERE, 32, 1.0, NULL, &e), 0);
    Progress pg;
    progress_init(&pg, 0);
    progress_cancel(&pg);
    IsoOpts o;
    iso_opts_default(&o);
    Mesh m;
    mesh_init(&m);
    T_EQ(iso_extract(&m, v, &o, &pg, &e), ERR_CANCELLED);
    T_EQ(m.n_tri, 0);
    T_CHECK(m.pos == NULL);
    progress_init(&pg, 0);
    T_EQ(iso_extract(&m, v, &o, &pg, &e), 0);
    T_EQ(atomic_load(&pg.done), 2 * 31);
    T_EQ(atomic_load(&pg.total), 2 * 31);
    mesh_done(&m);
    vol_unref(v);
}

/* The real head at a skin level (doc/iso.md compares VTK's counts). */
static void
iso_ch2_skin(void)
{
    const char *p = t_sample("ch2.nii.gz");
    if (!p) {
        return;
    }
    Vol *v;
    Err e;
    T_EQ(vio_read(&v, p, NULL, &e), 0);
    Mesh m;
    MeshMeasure mm;
    T_EQ(t_iso_run(&m, v, 40.5, 0, &e), 0);
    T_EQ(meshm_measure(&mm, &m, &e), 0);
    printf("  ch2 at 40.5: %zu triangles, %zu vertices, area %.1f mm2, volume %.1f mm3, "
           "%ld components, closed %d\n", m.n_tri, m.n_vert, mm.area_mm2, mm.volume_mm3,
           mm.components, mm.closed);
    T_CHECK(mm.manifold && mm.oriented);
    T_EQ(mm.degenerate + mm.duplicate, 0);
    T_CHECK(m.n_tri > 1000000 && m.n_tri < 1600000);
    mesh_done(&m);
    vol_unref(v);
}

void t_iso(void);
void
t_iso(void)
{
    T_RUN(iso_tables_built);
    T_RUN(iso_all_configs_topology);
    T_RUN(iso_all_subcases_topology);
    T_RUN(iso_random_fields_closed);
    T_RUN(iso_random_fields_with_ties);
    T_RUN(iso_whole_faces_at_level);
    T_RUN(iso_constant_and_out_of_range);
    T_RUN(iso_two_by_two);
    T_RUN(iso_bad_geometry);
    T_RUN(iso_sphere_accuracy);
    T_RUN(iso_torus_accuracy);
    T_RUN(iso_sphere_normals);
    T_RUN(iso_threads_identical);
    T_RUN(iso_box_and_step);
    T_RUN(iso_mirrored_matrix);
    T_RUN(iso_cancel);
    T_RUN(iso_ch2_skin);
}
