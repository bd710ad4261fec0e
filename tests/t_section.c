/* Planar and curved sections, cut-outs: exactness on the ramp, agreement with
 * orthogonal slices, box corners, decided degenerate cases, convergence. */
#include <math.h>
#include <string.h>

#include "alg/csection.h"
#include "alg/cutout.h"
#include "alg/iso.h"
#include "alg/meshm.h"
#include "alg/oslice.h"
#include "alg/phantom.h"
#include "alg/rast.h"
#include "alg/section.h"
#include "core/alloc.h"
#include "t.h"

static Vol *
sec_phantom(PhantomKind k, int n, double s)
{
    Err e;
    Vol *v = NULL;
    T_EQ(phantom_make(&v, k, n, s, NULL, &e), ERR_OK);
    return v;
}

static void
sec_pos(const Img *im, double x, double y, double p[3])
{
    for (int k = 0; k < 3; k++) {
        p[k] = im->org[k] + x * im->ux[k] + y * im->uy[k];
    }
}

/* Trilinear interpolation of a linear field is the field: every sample of
 * every plane equals x + 2y + 3z at its recorded position. */
static void
ramp_exact_planes(void)
{
    Vol *v = sec_phantom(PHANTOM_RAMP, 17, 1.5);
    if (!v) {
        return;
    }
    static const double nrm[][3] = { { 0, 0, 1 }, { 1, 2, 3 }, { -0.3, 1, 0.2 }, { 1, 0, 0.01 },
                                     { 0.7, -0.7, 0.1 } };
    static const double sp[] = { 0, 0.7, 2.3 };
    for (size_t k = 0; k < sizeof nrm / sizeof nrm[0]; k++) {
        for (size_t s = 0; s < sizeof sp / sizeof sp[0]; s++) {
            Err e;
            SectPlane pl;
            double p[3] = { 1.1, -2.3, 0.7 };
            T_EQ(section_plane_normal(&pl, p, nrm[k], &e), ERR_OK);
            SectOpts o;
            section_opts_default(&o);
            o.spacing = sp[s];
            o.threads = (int)s + 1;
            Img *im = NULL;
            T_EQ(section_extract(&im, v, &pl, &o, NULL, NULL, &e), ERR_OK);
            if (!im) {
                continue;
            }
            long finite = 0;
            double worst = 0;
            for (int y = 0; y < im->h; y++) {
                for (int x = 0; x < im->w; x++) {
                    float f = img_get(im, x, y, 0);
                    if (!isfinite(f)) {
                        continue;
                    }
                    double q[3];
                    sec_pos(im, x, y, q);
                    worst = fmax(worst, fabs(f - (q[0] + 2 * q[1] + 3 * q[2])));
                    finite++;
                }
            }
            T_CHECK(finite > im->w * im->h / 3);
            T_NEAR(worst, 0, 2e-4);
            img_free(im);
        }
    }
    vol_unref(v);
}

/* A plane through voxel centres, parallel to the axes, is the orthogonal slice. */
static void
axis_planes_equal_oslice(void)
{
    Vol *v = sec_phantom(PHANTOM_SHEPP_LOGAN, 20, 1.25);
    if (!v) {
        return;
    }
    static const struct {
        OsliceAxis ax;
        double n[3];
    } c[] = { { OSLICE_AXIAL, { 0, 0, 1 } }, { OSLICE_CORONAL, { 0, -1, 0 } },
              { OSLICE_SAGITTAL, { 1, 0, 0 } } };
    for (size_t k = 0; k < 3; k++) {
        Err e;
        Img *a = NULL, *b = NULL;
        T_EQ(oslice_extract(&a, v, c[k].ax, 7, OSLICE_RADIOLOGICAL, &e), ERR_OK);
        double ijk[3] = { 3, 4, 5 }, p[3];
        ijk[oslice_voxel_axis(v, c[k].ax)] = 7;
        vol_index_to_ras(v, ijk, p);
        SectPlane pl;
        T_EQ(section_plane_normal(&pl, p, c[k].n, &e), ERR_OK);
        T_EQ(section_extract(&b, v, &pl, NULL, NULL, NULL, &e), ERR_OK);
        if (!a || !b) {
            img_free(a);
            img_free(b);
            continue;
        }
        T_EQ(b->w, a->w);
        T_EQ(b->h, a->h);
        long diff = 0;
        for (int i = 0; i < a->w * a->h && b->w == a->w && b->h == a->h; i++) {
            diff += a->data[i] != b->data[i];
        }
        T_EQ(diff, 0);
        for (int j = 0; j < 3; j++) {
            T_NEAR(b->org[j], a->org[j], 1e-9);
            T_NEAR(b->ux[j], a->ux[j], 1e-12);
            T_NEAR(b->uy[j], a->uy[j], 1e-12);
        }
        for (int j = 0; j < IMG_EDGE_COUNT; j++) {
            T_STREQ(b->edge[j], a->edge[j]);
        }
        img_free(a);
        img_free(b);
    }
    vol_unref(v);
}

static bool
sec_near3(const double a[3], double x, double y, double z, double tol)
{
    return fabs(a[0] - x) <= tol && fabs(a[1] - y) <= tol && fabs(a[2] - z) <= tol;
}

/* Corners against the analytic intersection with the cube [-10, 10]^3. */
static void
corners_analytic(void)
{
    Vol *v = sec_phantom(PHANTOM_RAMP, 11, 2.0);
    if (!v) {
        return;
    }
    Err e;
    SectPlane pl;
    SectInfo in;
    double p[3] = { 0, 0, 3 }, n[3] = { 0, 0, 2 };
    T_EQ(section_plane_normal(&pl, p, n, &e), ERR_OK);
    T_EQ(section_intersect(&in, v, &pl, &e), ERR_OK);
    T_EQ(in.n_corners, 4);
    for (int k = 0; k < in.n_corners; k++) {
        T_NEAR(fabs(in.corner[k][0]), 10, 1e-12);
        T_NEAR(fabs(in.corner[k][1]), 10, 1e-12);
        T_NEAR(in.corner[k][2], 3, 1e-12);
    }
    T_NEAR(in.umax - in.umin, 20, 1e-12);
    /* x + y + z = 0: the regular hexagon of the permutations of (10, -10, 0) */
    double o[3] = { 0, 0, 0 }, d[3] = { 1, 1, 1 };
    T_EQ(section_plane_normal(&pl, o, d, &e), ERR_OK);
    T_EQ(section_intersect(&in, v, &pl, &e), ERR_OK);
    T_EQ(in.n_corners, 6);
    static const double hex[6][3] = { { 10, -10, 0 }, { 10, 0, -10 }, { -10, 10, 0 },
                                      { 0, 10, -10 }, { -10, 0, 10 }, { 0, -10, 10 } };
    int found = 0;
    for (int k = 0; k < in.n_corners; k++) {
        for (int j = 0; j < 6; j++) {
            found += sec_near3(in.corner[k], hex[j][0], hex[j][1], hex[j][2], 1e-9);
        }
    }
    T_EQ(found, 6);
    /* consecutive corners are neighbours: 10 sqrt 2 apart */
    for (int k = 0; k < in.n_corners; k++) {
        const double *a = in.corner[k], *b = in.corner[(k + 1) % in.n_corners];
        T_NEAR(sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                    (a[2] - b[2]) * (a[2] - b[2])), 10 * sqrt(2.0), 1e-9);
    }
    vol_unref(v);
}

/* Misses, grazes, edges, corners, zero normals, bad spacing. */
static void
degenerate_planes(void)
{
    Vol *v = sec_phantom(PHANTOM_RAMP, 11, 2.0);
    if (!v) {
        return;
    }
    Err e;
    SectPlane pl;
    Img *im = NULL;
    double p[3] = { 0, 0, 50 }, nz[3] = { 0, 0, 1 }, n0[3] = { 0, 0, 0 };
    T_EQ(section_plane_normal(&pl, p, n0, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "zero length");
    T_EQ(section_plane_normal(&pl, p, nz, &e), ERR_OK);
    SectInfo in;
    T_EQ(section_extract(&im, v, &pl, NULL, &in, NULL, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "misses the volume");
    T_NEAR(in.dist_mm, 40, 1e-9);
    T_CHECK(im == NULL);
    /* in the top face: the full face */
    p[2] = 10;
    section_plane_normal(&pl, p, nz, &e);
    T_EQ(section_extract(&im, v, &pl, NULL, &in, NULL, &e), ERR_OK);
    if (im) {
        T_EQ(in.n_corners, 4);
        T_EQ(im->w, 11);
        T_EQ(im->h, 11);
        long nan = 0;
        for (int i = 0; i < im->w * im->h; i++) {
            nan += !isfinite(im->data[i]);
        }
        T_EQ(nan, 0);
        img_free(im);
        im = NULL;
    }
    /* along the edge x = y = 10: one pixel wide */
    double pe[3] = { 10, 10, 0 }, ne[3] = { 1, 1, 0 };
    section_plane_normal(&pl, pe, ne, &e);
    T_EQ(section_extract(&im, v, &pl, NULL, &in, NULL, &e), ERR_OK);
    if (im) {
        T_EQ(in.n_corners, 2);
        T_EQ((long)im->w * im->h, 11);
        T_NEAR(im->data[0] + im->data[10], 2 * 30.0, 1e-3);
        img_free(im);
        im = NULL;
    }
    /* through the corner (10, 10, 10) only: 1x1 */
    double pc[3] = { 10, 10, 10 }, nc[3] = { 1, 1, 1 };
    section_plane_normal(&pl, pc, nc, &e);
    T_EQ(section_extract(&im, v, &pl, NULL, &in, NULL, &e), ERR_OK);
    if (im) {
        T_EQ(in.n_corners, 1);
        T_EQ(im->w, 1);
        T_EQ(im->h, 1);
        T_NEAR(im->data[0], 60, 1e-3);
        img_free(im);
        im = NULL;
    }
    SectOpts o;
    section_opts_default(&o);
    o.spacing = -1;
    p[2] = 0;
    section_plane_normal(&pl, p, nz, &e);
    T_EQ(section_extract(&im, v, &pl, &o, NULL, NULL, &e), ERR_RANGE);
    o.spacing = 1e-4;
    T_EQ(section_extract(&im, v, &pl, &o, NULL, NULL, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "too big");
    /* a requested size: exactly WxH, centred */
    o.spacing = 0;
    o.w = 64;
    o.h = 32;
    T_EQ(section_extract(&im, v, &pl, &o, NULL, NULL, &e), ERR_OK);
    if (im) {
        T_EQ(im->w, 64);
        T_EQ(im->h, 32);
        T_NEAR(im->spacing[0], 20.0 / 31, 1e-12);
        double c[3];
        sec_pos(im, 31.5, 15.5, c);
        T_CHECK(sec_near3(c, 0, 0, 0, 1e-9));
        img_free(im);
    }
    vol_unref(v);
}

/* A point picked on the section maps back to the patient point it shows. */
static void
picked_points_map_back(void)
{
    Vol *v = sec_phantom(PHANTOM_SHEPP_LOGAN, 24, 1.0);
    if (!v) {
        return;
    }
    Err e;
    SectPlane pl;
    double p[3] = { 1, 2, -1 };
    T_EQ(section_plane_angles(&pl, p, 30, 20, 15, -25, &e), ERR_OK);
    Img *im = NULL;
    T_EQ(section_extract(&im, v, &pl, NULL, NULL, NULL, &e), ERR_OK);
    const float *f = vol_values(v, &e);
    if (!im || !f) {
        img_free(im);
        vol_unref(v);
        return;
    }
    long checked = 0, bad = 0;
    for (int y = 0; y < im->h; y += 2) {
        for (int x = 0; x < im->w; x += 3) {
            double q[3];
            sec_pos(im, x, y, q);
            double want = section_sample(v, f, q);
            float got = img_get(im, x, y, 0);
            if (isnan(want) != isnan(got)) {
                bad++;
            } else if (!isnan(want)) {
                bad += fabs(want - got) > 1e-5;
                /* and it lies on the plane */
                double d = (q[0] - p[0]) * pl.n[0] + (q[1] - p[1]) * pl.n[1] +
                           (q[2] - p[2]) * pl.n[2];
                bad += fabs(d) > 1e-9;
                checked++;
            }
        }
    }
    T_CHECK(checked > 50);
    T_EQ(bad, 0);
    img_free(im);
    vol_unref(v);
}

/* The 1993 angles: template az/el, then the normal in the screen frame. */
static void
angles_meaning(void)
{
    Err e;
    SectPlane pl;
    double p[3] = { 0, 0, 0 };
    T_EQ(section_plane_angles(&pl, p, 0, 0, 0, 0, &e), ERR_OK);
    T_CHECK(sec_near3(pl.n, 0, 1, 0, 1e-12));   /* faces the viewer: coronal */
    T_EQ(section_plane_angles(&pl, p, 0, 90, 0, 0, &e), ERR_OK);
    T_CHECK(sec_near3(pl.n, 0, 0, 1, 1e-12));   /* from above: axial */
    T_EQ(section_plane_angles(&pl, p, 0, 0, 0, 90, &e), ERR_OK);
    T_CHECK(sec_near3(pl.n, 0, 0, 1, 1e-12));   /* B2 90: normal to screen up = S */
    T_EQ(section_plane_angles(&pl, p, 0, 0, 90, 0, &e), ERR_OK);
    T_CHECK(sec_near3(pl.n, -1, 0, 0, 1e-12));  /* screen right = patient left */
    T_EQ(section_plane_angles(&pl, p, 90, 0, 0, 0, &e), ERR_OK);
    T_CHECK(sec_near3(pl.n, -1, 0, 0, 1e-12));  /* eye at the patient's left */
    /* u, v, n orthonormal for any angles */
    T_EQ(section_plane_angles(&pl, p, 33, -12, 47, 61, &e), ERR_OK);
    T_NEAR(pl.u[0] * pl.v[0] + pl.u[1] * pl.v[1] + pl.u[2] * pl.v[2], 0, 1e-12);
    T_NEAR(pl.u[0] * pl.n[0] + pl.u[1] * pl.n[1] + pl.u[2] * pl.n[2], 0, 1e-12);
    T_NEAR(pl.v[0] * pl.n[0] + pl.v[1] * pl.n[1] + pl.v[2] * pl.n[2], 0, 1e-12);
    T_EQ(section_plane_angles(&pl, p, NAN, 0, 0, 0, &e), ERR_RANGE);
}

/* The smooth field f = sin(x/5) cos(y/7) sin(z/6 + 1): the error of the
 * plane's samples against f falls as h^2 (trilinear) with the voxel size h. */
static double
sec_smooth_err(int n, double h)
{
    size_t dim[3] = { (size_t)n, (size_t)n, (size_t)n };
    Err e;
    Vol *v = vol_new(VOL_F32, dim, "smooth", &e);
    if (!v) {
        return NAN;
    }
    vol_spacing_set(v, h, h, h);
    float *d = v->data;
    for (int k = 0; k < n; k++) {
        for (int j = 0; j < n; j++) {
            for (int i = 0; i < n; i++) {
                d[vol_index(v, (size_t)i, (size_t)j, (size_t)k)] =
                    (float)(sin(i * h / 5) * cos(j * h / 7) * sin(k * h / 6 + 1));
            }
        }
    }
    SectPlane pl;
    double p[3] = { 10, 11, 12 }, nn[3] = { 0.3, 0.5, 0.8 };
    section_plane_normal(&pl, p, nn, &e);
    SectOpts o;
    section_opts_default(&o);
    o.spacing = 0.37;
    Img *im = NULL;
    double worst = NAN;
    if (section_extract(&im, v, &pl, &o, NULL, NULL, &e) == ERR_OK) {
        worst = 0;
        for (int y = 0; y < im->h; y++) {
            for (int x = 0; x < im->w; x++) {
                float g = img_get(im, x, y, 0);
                if (isfinite(g)) {
                    double q[3];
                    sec_pos(im, x, y, q);
                    double want = sin(q[0] / 5) * cos(q[1] / 7) * sin(q[2] / 6 + 1);
                    worst = fmax(worst, fabs(g - want));
                }
            }
        }
        img_free(im);
    }
    vol_unref(v);
    return worst;
}

static void
smooth_field_converges(void)
{
    double e1 = sec_smooth_err(13, 2.0), e2 = sec_smooth_err(25, 1.0), e3 = sec_smooth_err(49,
                                                                                          0.5);
    /* the interpolation error of trilinear is <= h^2/8 sum |f_ii|: here about
     * (1/25 + 1/49 + 1/36) h^2 / 8 */
    double bound = (1.0 / 25 + 1.0 / 49 + 1.0 / 36) / 8;
    T_CHECK(e1 <= bound * 4 + 1e-6);
    T_CHECK(e2 <= bound * 1 + 1e-6);
    T_CHECK(e3 <= bound * 0.25 + 1e-6);
    T_CHECK(e1 / e2 > 3.2 && e1 / e2 < 4.8);
    T_CHECK(e2 / e3 > 3.2 && e2 / e3 < 4.8);
}

/* --- curved sections ------------------------------------------------------------- */

static Img *
sec_axial(Vol *v, long k)
{
    Err e;
    Img *im = NULL;
    T_EQ(oslice_extract(&im, v, OSLICE_AXIAL, k, OSLICE_RADIOLOGICAL, &e), ERR_OK);
    return im;
}

static void
curve_ramp_exact(void)
{
    Vol *v = sec_phantom(PHANTOM_RAMP, 21, 1.0);
    Img *sl = v ? sec_axial(v, 10) : NULL;
    if (!sl) {
        vol_unref(v);
        return;
    }
    Err e;
    double xy[] = { 2, 3, 8, 10, 12, 14, 18, 9, 19, 2 };
    CSection *cs = NULL;
    T_EQ(csection_extract(&cs, v, sl, xy, 5, NULL, NULL, &e), ERR_OK);
    if (cs) {
        T_EQ(cs->n_points, 5);
        /* default depth: the whole volume along S-I, superior up */
        T_NEAR(cs->dmax, 10, 1e-9);
        T_NEAR(cs->dmin, -10, 1e-9);
        T_EQ(cs->img->h, 21);
        T_CHECK(sec_near3(cs->w, 0, 0, 1, 1e-12));
        T_STREQ(cs->img->edge[IMG_EDGE_TOP], "S");
        T_CHECK(cs->length_mm > 25 && cs->length_mm < 60);
        T_EQ(cs->img->w, (int)floor(cs->length_mm + 1e-9) + 1);
        long finite = 0;
        double worst = 0;
        for (int y = 0; y < cs->img->h; y++) {
            for (int x = 0; x < cs->img->w; x++) {
                float g = img_get(cs->img, x, y, 0);
                const float *q = cs->pos + 3 * ((size_t)y * (size_t)cs->img->w + (size_t)x);
                if (isfinite(g)) {
                    worst = fmax(worst, fabs(g - (q[0] + 2 * q[1] + 3 * q[2])));
                    finite++;
                }
            }
        }
        T_CHECK(finite > cs->img->w * cs->img->h * 9 / 10);
        T_NEAR(worst, 0, 1e-3);
        /* the curve passes through every picked point */
        for (int i = 0; i < 5; i++) {
            double c[3], want[3];
            csection_curve_at(cs, cs->knot[i], c);
            sec_pos(sl, xy[2 * i], xy[2 * i + 1], want);
            T_CHECK(sec_near3(c, want[0], want[1], want[2], 1e-9));
        }
        T_CHECK(!csection_folds(cs));
        /* its surface mesh: a vertex a pixel, two triangles a cell */
        Mesh m;
        mesh_init(&m);
        float *val = NULL;
        T_EQ(csection_mesh(&m, &val, cs, 1, &e), ERR_OK);
        T_EQ(m.n_vert, (size_t)cs->img->w * (size_t)cs->img->h);
        T_CHECK(m.n_tri > 0 && m.n_tri <= 2 * (size_t)(cs->img->w - 1) * (size_t)(cs->img->h - 1));
        mesh_done(&m);
        alloc_free(val);
        csection_free(cs);
    }
    img_free(sl);
    vol_unref(v);
}

static void
curve_arc_length(void)
{
    Vol *v = sec_phantom(PHANTOM_RAMP, 41, 1.0);
    Img *sl = v ? sec_axial(v, 20) : NULL;
    if (!sl) {
        vol_unref(v);
        return;
    }
    Err e;
    CSectOpts o;
    csection_opts_default(&o);
    o.depth = 4;
    /* two points: the straight segment, exactly */
    double line[] = { 5, 7, 13, 13 };
    CSection *cs = NULL;
    T_EQ(csection_extract(&cs, v, sl, line, 2, &o, NULL, &e), ERR_OK);
    if (cs) {
        T_NEAR(cs->length_mm, 10, 1e-9);
        T_EQ(cs->img->w, 11);
        T_EQ(cs->img->h, 5);
        csection_free(cs);
        cs = NULL;
    }
    /* a half circle of radius 15 through 9 points: length 15 pi within 0.2% */
    double arc[18];
    for (int i = 0; i < 9; i++) {
        double t = M_PI * i / 8;
        arc[2 * i] = 20 + 15 * cos(t);
        arc[2 * i + 1] = 20 + 15 * sin(t);
    }
    T_EQ(csection_extract(&cs, v, sl, arc, 9, &o, NULL, &e), ERR_OK);
    if (cs) {
        T_NEAR(cs->length_mm, 15 * M_PI, 15 * M_PI * 2e-3);
        csection_free(cs);
    }
    img_free(sl);
    vol_unref(v);
}

static void
curve_degenerate(void)
{
    Vol *v = sec_phantom(PHANTOM_RAMP, 21, 1.0);
    Img *sl = v ? sec_axial(v, 10) : NULL;
    if (!sl) {
        vol_unref(v);
        return;
    }
    Err e;
    CSection *cs = NULL;
    double one[] = { 3, 3 };
    T_EQ(csection_extract(&cs, v, sl, one, 1, NULL, NULL, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "at least 2");
    double same[] = { 3, 3, 3, 3, 3, 3 };
    T_EQ(csection_extract(&cs, v, sl, same, 3, NULL, NULL, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "all the same");
    double bad[] = { 3, 3, NAN, 4 };
    T_EQ(csection_extract(&cs, v, sl, bad, 2, NULL, NULL, &e), ERR_RANGE);
    /* repeats are dropped */
    double rep[] = { 3, 3, 3, 3, 9, 4, 9, 4, 15, 10 };
    T_EQ(csection_extract(&cs, v, sl, rep, 5, NULL, NULL, &e), ERR_OK);
    if (cs) {
        T_EQ(cs->n_points, 3);
        T_CHECK(!csection_folds(cs));
        csection_free(cs);
        cs = NULL;
    }
    /* folding back on itself: valid, flagged */
    double fold[] = { 3, 3, 15, 3, 3, 3.5 };
    T_EQ(csection_extract(&cs, v, sl, fold, 3, NULL, NULL, &e), ERR_OK);
    if (cs) {
        T_CHECK(csection_folds(cs));
        T_CHECK(cs->length_mm > 23);
        csection_free(cs);
        cs = NULL;
    }
    /* leaving the volume: NaN there, not an error */
    double out[] = { -10, 5, 10, 5 };
    T_EQ(csection_extract(&cs, v, sl, out, 2, NULL, NULL, &e), ERR_OK);
    if (cs) {
        T_CHECK(isnan(img_get(cs->img, 0, 5, 0)));
        T_CHECK(isfinite(img_get(cs->img, cs->img->w - 1, 5, 0)));
        csection_free(cs);
        cs = NULL;
    }
    CSectOpts o;
    csection_opts_default(&o);
    o.depth = -1;
    T_EQ(csection_extract(&cs, v, sl, out, 2, &o, NULL, &e), ERR_RANGE);
    img_free(sl);
    vol_unref(v);
}

/* --- cut-outs ---------------------------------------------------------------------- */

static void
clip_sphere(void)
{
    Err e;
    PhantomInfo info;
    Vol *v = NULL;
    T_EQ(phantom_make(&v, PHANTOM_SPHERE, 32, 1.0, &info, &e), ERR_OK);
    if (!v) {
        return;
    }
    IsoOpts io;
    iso_opts_default(&io);
    Mesh m, half, boxed;
    mesh_init(&m);
    mesh_init(&half);
    mesh_init(&boxed);
    T_EQ(iso_extract(&m, v, &io, NULL, &e), ERR_OK);
    MeshMeasure all, hm;
    T_EQ(meshm_measure(&all, &m, &e), ERR_OK);
    double p[3] = { 0, 0, 0 }, n[3] = { 0, 0, 1 };
    T_EQ(cutout_clip_plane(&half, &m, p, n, &e), ERR_OK);
    T_EQ(meshm_measure(&hm, &half, &e), ERR_OK);
    T_NEAR(hm.area_mm2, all.area_mm2 / 2, all.area_mm2 * 0.01);
    float zmax = -1e9f;
    for (size_t i = 0; i < half.n_vert; i++) {
        zmax = fmaxf(zmax, half.pos[3 * i + 2]);
    }
    T_NEAR(zmax, 0, 1e-5);
    /* box: the octant x, y, z > 0 removed: 7/8 of the area left */
    double b0[3] = { 0, 0, 0 }, b1[3] = { 100, 100, 100 };
    T_EQ(cutout_clip_box(&boxed, &m, b0, b1, &e), ERR_OK);
    MeshMeasure bm;
    T_EQ(meshm_measure(&bm, &boxed, &e), ERR_OK);
    T_NEAR(bm.area_mm2, all.area_mm2 * 7 / 8, all.area_mm2 * 0.01);
    long inside = 0;
    for (size_t i = 0; i < boxed.n_vert; i++) {
        const float *q = boxed.pos + 3 * i;
        inside += q[0] > 1e-4f && q[1] > 1e-4f && q[2] > 1e-4f;
    }
    T_EQ(inside, 0);
    /* the equator: length 2 pi R within 1% */
    float *seg = NULL;
    size_t ns = 0;
    T_EQ(cutout_plane_segments(&seg, &ns, &m, p, n, &e), ERR_OK);
    double len = 0, worst = 0;
    for (size_t s = 0; s < ns; s++) {
        const float *a = seg + 6 * s, *b = a + 3;
        len += sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                    (a[2] - b[2]) * (a[2] - b[2]));
        worst = fmax(worst, fabs(a[2]));
    }
    T_NEAR(len, 2 * M_PI * info.radius_mm[0], 2 * M_PI * info.radius_mm[0] * 0.01);
    T_NEAR(worst, 0, 1e-5);
    alloc_free(seg);
    /* rendered: the textured cut face (grey) and the surface (skin colour) */
    CutOpts o;
    cutout_opts_default(&o);
    o.level = 0;
    double pz[3] = { 0, 0, 0 }, nz[3] = { 0, 1, 0 };
    section_plane_normal(&o.plane, pz, nz, &e);
    o.view.w = 96;
    o.view.h = 96;
    o.view.az = 50;
    o.view.el = 20;
    for (int mode = 0; mode < 2; mode++) {
        o.mode = mode ? CUTOUT_TEMPLATE : CUTOUT_CUT;
        /* the whole plane hides what lies behind it: look from the kept side */
        o.view.az = mode ? 200 : 50;
        Img *im = NULL;
        T_EQ(cutout_render(&im, v, &m, &o, NULL, &e), ERR_OK);
        if (!im) {
            continue;
        }
        long grey = 0, skin = 0, yellow = 0;
        for (int i = 0; i < im->w * im->h; i++) {
            const float *c = im->data + 3 * i;
            grey += c[0] == c[1] && c[1] == c[2] && c[0] > 20;
            skin += c[0] > c[2] + 20 && c[1] > c[2] + 10 && c[0] < 250;
            yellow += c[0] == 255 && c[1] == 230 && c[2] == 40;
        }
        T_CHECK(grey > 300);
        T_CHECK(skin > 100);
        T_CHECK(mode ? yellow > 40 : yellow == 0);
        img_free(im);
    }
    mesh_done(&m);
    mesh_done(&half);
    mesh_done(&boxed);
    vol_unref(v);
}

/* rast: per-vertex colours are interpolated; NULL keeps the mesh colour. */
static void
rast_vertex_colours(void)
{
    Err e;
    Mesh m;
    mesh_init(&m);
    float p[4][3] = { { -1, 0, -1 }, { 1, 0, -1 }, { -1, 0, 1 }, { 1, 0, 1 } };
    for (int i = 0; i < 4; i++) {
        mesh_vert_add(&m, p[i], NULL, &e);
    }
    mesh_tri_add(&m, 0, 1, 2, &e);
    mesh_tri_add(&m, 1, 3, 2, &e);
    float rgb[12] = { 0, 255, 0, 0, 255, 0, 0, 255, 0, 0, 255, 0 };
    RastScene sc;
    rast_scene_default(&sc);
    RastMesh rm = { &m, { 255, 0, 0 }, rgb };
    sc.meshes = &rm;
    sc.n_meshes = 1;
    sc.use_vert_rgb = true;
    sc.view.w = 32;
    sc.view.h = 32;
    sc.threads = 1;
    Img *a = NULL, *b = NULL;
    T_EQ(rast_render(&a, &sc, NULL, &e), ERR_OK);
    rm.vert_rgb = NULL;
    T_EQ(rast_render(&b, &sc, NULL, &e), ERR_OK);
    if (a && b) {
        const float *ca = img_px(a, 16, 16), *cb = img_px(b, 16, 16);
        T_CHECK(ca[1] > 100 && ca[0] == ca[2]);
        T_CHECK(cb[0] > 100 && cb[1] == cb[2]);
        T_NEAR(ca[1], cb[0], 1e-3);   /* same light, other channel */
    }
    img_free(a);
    img_free(b);
    mesh_done(&m);
}

void t_section(void);
void
t_section(void)
{
    T_RUN(ramp_exact_planes);
    T_RUN(axis_planes_equal_oslice);
    T_RUN(corners_analytic);
    T_RUN(degenerate_planes);
    T_RUN(picked_points_map_back);
    T_RUN(angles_meaning);
    T_RUN(smooth_field_converges);
    T_RUN(curve_ramp_exact);
    T_RUN(curve_arc_length);
    T_RUN(curve_degenerate);
    T_RUN(clip_sphere);
    T_RUN(rast_vertex_colours);
}
