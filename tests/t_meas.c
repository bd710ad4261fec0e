/* t_meas.c - spline areas, stacked-contour volumes, lofts, voxel volumes,
 * distances and angles, against closed forms. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../src/alg/bspline.h"
#include "../src/alg/meas.h"
#include "../src/alg/meshm.h"
#include "../src/alg/phantom.h"
#include "../src/alg/roi.h"
#include "../src/core/alloc.h"
#include "t.h"

static void
circle_pts(double *xy, int n, double r, double cx, double cy)
{
    for (int i = 0; i < n; i++) {
        xy[2 * i] = cx + r * cos(2.0 * M_PI * i / n);
        xy[2 * i + 1] = cy + r * sin(2.0 * M_PI * i / n);
    }
}

/* int_0^1 p(t) q'(t) dt for cubics given by coefficients (1, t, t^2, t^3). */
static double
poly_int_pdq(const double *p, const double *q)
{
    double s = 0.0;
    for (int j = 0; j < 4; j++) {
        for (int k = 1; k < 4; k++) {
            s += p[j] * q[k] * k / (double)(j + k);
        }
    }
    return s;
}

/* The closed form for points on a unit circle, from the uniform B-spline
 * basis (independent of bspline.c's coefficients): the control points are
 * the points times r = 6 / (4 + 2 cos a), and by symmetry
 *   A = n r^2 / 2 * sum_{m,l} sin((l - m) a) int B_m B_l' dt. */
static double
regular_area(int n)
{
    static const double B[4][4] = {
        { 1.0 / 6, -3.0 / 6, 3.0 / 6, -1.0 / 6 },   /* (1 - t)^3 / 6 */
        { 4.0 / 6, 0, -6.0 / 6, 3.0 / 6 },          /* (3t^3 - 6t^2 + 4) / 6 */
        { 1.0 / 6, 3.0 / 6, 3.0 / 6, -3.0 / 6 },    /* (-3t^3 + 3t^2 + 3t + 1) / 6 */
        { 0, 0, 0, 1.0 / 6 },                       /* t^3 / 6 */
    };
    double a = 2.0 * M_PI / n, r = 6.0 / (4.0 + 2.0 * cos(a)), s = 0.0;
    for (int m = 0; m < 4; m++) {
        for (int l = 0; l < 4; l++) {
            s += sin((l - m) * a) * poly_int_pdq(B[m], B[l]);
        }
    }
    return n * r * r / 2.0 * s;
}

/* Shoelace area of the spline sampled at k per piece, Richardson-extrapolated
 * (the polygon error is c / k^2 + O(k^-4)). */
static double
fine_area(const BSpline *s, int k)
{
    double a[2];
    for (int q = 0; q < 2; q++) {
        double *xy;
        int n;
        Err e;
        T_EQ(bspline_sample(s, k << q, &xy, &n, &e), 0);
        double sum = 0.0;
        for (int i = 0; i < n; i++) {
            int j = (i + 1) % n;
            sum += xy[2 * i] * xy[2 * j + 1] - xy[2 * j] * xy[2 * i + 1];
        }
        a[q] = fabs(0.5 * sum);
        alloc_free(xy);
    }
    return (4.0 * a[1] - a[0]) / 3.0;
}

static void
tm_area_closed_form(void)
{
    double xy[2 * 64];
    Err e;
    for (int n = 3; n <= 64; n++) {
        circle_pts(xy, n, 1.0, 0.0, 0.0);
        double px2;
        T_EQ(meas_area(&px2, NULL, xy, n, 1, 1, &e), 0);
        T_NEAR(px2, regular_area(n), 1e-12);
    }
    /* the square 0,0 1,0 1,1 0,1 is the unit circle's n = 4 case scaled by
     * 1/sqrt2 and rotated: half its area */
    static const double sq[] = { 0, 0, 1, 0, 1, 1, 0, 1 };
    double px2;
    T_EQ(meas_area(&px2, NULL, sq, 4, 1, 1, &e), 0);
    T_NEAR(px2, regular_area(4) / 2.0, 1e-14);
    T_CHECK(regular_area(4) > 2.9 && regular_area(4) < 3.2);
}

static void
tm_area_circle_limit(void)
{
    double xy[2 * 64];
    Err e;
    double prev = 1.0;
    for (int n = 4; n <= 64; n *= 2) {
        circle_pts(xy, n, 10.0, 50.0, 40.0);
        double px2, mm2;
        T_EQ(meas_area(&px2, &mm2, xy, n, 0.5, 2.0, &e), 0);
        T_NEAR(mm2, px2, 1e-9);
        double rel = fabs(px2 - M_PI * 100.0) / (M_PI * 100.0);
        T_CHECK(rel < prev);    /* converges monotonically */
        prev = rel;
    }
    T_CHECK(prev < 1e-6);       /* 64 points: fourth order */
}

static void
tm_area_vs_fine_polygon(void)
{
    /* a concave "C" shape */
    static const double cshape[] = { 10, 10, 60, 10, 60, 22, 24, 22, 24, 48, 60, 48, 60, 60,
                                     10, 60 };
    double xy[2 * 16];
    circle_pts(xy, 7, 20.0, 30.0, 30.0);
    const double *shapes[2] = { cshape, xy };
    int ns[2] = { 8, 7 };
    Err e;
    for (int k = 0; k < 2; k++) {
        BSpline *s;
        T_EQ(bspline_fit(&s, shapes[k], ns[k], &e), 0);
        double exact;
        T_EQ(meas_area(&exact, NULL, shapes[k], ns[k], 1, 1, &e), 0);
        double fine = fine_area(s, 2048);
        T_NEAR(exact / fine, 1.0, 1e-9);
        bspline_free(s);
    }
}

/* The pixel count of the ROI mask agrees within half the perimeter. */
static void
tm_area_vs_mask(void)
{
    static const double cshape[] = { 10, 10, 60, 10, 60, 22, 24, 22, 24, 48, 60, 48, 60, 60,
                                     10, 60 };
    Err e;
    double px2;
    T_EQ(meas_area(&px2, NULL, cshape, 8, 1, 1, &e), 0);
    Roi *r;
    T_EQ(roi_new(&r, ROI_BSPLINE, cshape, 8, &e), 0);
    uint8_t *mask;
    size_t count;
    T_EQ(roi_mask(&mask, &count, r, 80, 80, &e), 0);
    double per = 0.0;
    for (int i = 0; i < r->n_poly; i++) {
        int j = (i + 1) % r->n_poly;
        per += hypot(r->poly[2 * j] - r->poly[2 * i], r->poly[2 * j + 1] - r->poly[2 * i + 1]);
    }
    T_CHECK(fabs((double)count - px2) < 0.5 * per);
    T_CHECK(fabs((double)count - px2) / px2 < 0.02);
    alloc_free(mask);
    roi_free(r);
}

static void
tm_area_errors(void)
{
    Err e;
    double px2;
    /* a figure eight crosses itself */
    static const double eight[] = { 0, 0, 10, 10, 20, 0, 10, -10, 0, 0, -10, 10, -20, 0,
                                    -10, -10 };
    T_EQ(meas_area(&px2, NULL, eight, 8, 1, 1, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "crosses itself");
    static const double two[] = { 0, 0, 5, 5 };
    T_EQ(meas_area(&px2, NULL, two, 2, 1, 1, &e), ERR_RANGE);
    static const double line[] = { 0, 0, 1, 1, 2, 2, 3, 3 };
    T_EQ(meas_area(&px2, NULL, line, 4, 1, 1, &e), ERR_RANGE);
    /* coincident points are dropped: the triangle is still a triangle */
    static const double rep[] = { 0, 0, 0, 0, 10, 0, 10, 0, 0, 10, 0, 0 };
    static const double tri[] = { 0, 0, 10, 0, 0, 10 };
    double a1, a2;
    T_EQ(meas_area(&a1, NULL, rep, 6, 1, 1, &e), 0);
    T_EQ(meas_area(&a2, NULL, tri, 3, 1, 1, &e), 0);
    T_NEAR(a1, a2, 1e-12);
    T_EQ(meas_area(&a1, NULL, tri, 3, 0, 1, &e), ERR_RANGE);
}

/* Stack of circles of a sphere of radius R (analytic radii per plane). */
static double
sphere_stack(double R, double d, double gap, Mesh *mesh)
{
    int n = (int)floor(2.0 * R / d + 1e-9);
    MeasContour *c = calloc((size_t)n, sizeof *c);
    double *pts = calloc((size_t)n * 128, sizeof *pts);
    int k = 0;
    for (int i = 0; i < n; i++) {
        double z = -R + d / 2 + i * d, r2 = R * R - z * z;
        if (r2 <= 0) {
            continue;
        }
        circle_pts(pts + 128 * k, 64, sqrt(r2), 0, 0);
        c[k].slice = k;
        c[k].xy = pts + 128 * k;
        c[k].n = 64;
        k++;
    }
    MeasStack st = { c, k, 1.0, 1.0, d - gap, gap };
    MeasVolume v;
    Err e;
    T_EQ(meas_stack_volume(&v, &st, &e), 0);
    T_EQ(v.n_slices, k);
    if (mesh) {
        T_EQ(meas_loft(mesh, &st, 128, NULL, NULL, &e), 0);
    }
    meas_volume_free(&v);
    free(c);
    free(pts);
    return v.volume_mm3;
}

static void
tm_sphere_stack(void)
{
    double R = 20.0, exact = 4.0 / 3.0 * M_PI * R * R * R;
    double prev = 1.0;
    static const double ds[] = { 8, 4, 2, 1, 0.5 };
    for (int i = 0; i < 5; i++) {
        double rel = fabs(sphere_stack(R, ds[i], 0.0, NULL) - exact) / exact;
        T_CHECK(rel < prev);
        prev = rel;
    }
    T_CHECK(prev < 1e-3);
    /* a gap shortens the end slabs: the volume shrinks by about gap/2 per end */
    double v0 = sphere_stack(R, 2.0, 0.0, NULL), v1 = sphere_stack(R, 2.0, 1.0, NULL);
    T_CHECK(v1 < v0);
    T_CHECK(fabs(v1 - exact) / exact < 0.01);
}

static void
tm_cylinder_exact(void)
{
    double pts[2 * 16];
    circle_pts(pts, 16, 7.0, 3.0, 4.0);
    double a;
    Err e;
    T_EQ(meas_area(&a, NULL, pts, 16, 1, 1, &e), 0);
    MeasContour c[9];
    for (int i = 0; i < 9; i++) {
        c[i] = (MeasContour){ 20 + (i * 5) % 9, pts, 16 };   /* any order */
    }
    MeasStack st = { c, 9, 0.8, 0.5, 2.0, 0.5 };
    MeasVolume v;
    T_EQ(meas_stack_volume(&v, &st, &e), 0);
    T_EQ(v.first_slice, 20);
    T_EQ(v.last_slice, 28);
    T_NEAR(v.area_mm2[3], a * 0.4, 1e-12);
    /* height: 8 gaps of 2.5 mm plus two half slabs of 1 mm */
    T_NEAR(v.volume_mm3, a * 0.4 * (8 * 2.5 + 2.0), 1e-9);
    meas_volume_free(&v);
    /* one contour: a slab */
    st.n_c = 1;
    T_EQ(meas_stack_volume(&v, &st, &e), 0);
    T_NEAR(v.volume_mm3, a * 0.4 * 2.0, 1e-12);
    meas_volume_free(&v);
    /* the lofted prism: closed and its volume that of the ring polygons */
    st.n_c = 9;
    Mesh m;
    mesh_init(&m);
    T_EQ(meas_loft(&m, &st, 400, NULL, NULL, &e), 0);
    MeshMeasure mm;
    T_EQ(meshm_measure(&mm, &m, &e), 0);
    T_CHECK(mm.closed && mm.manifold && mm.oriented);
    T_EQ(mm.components, 1);
    T_EQ(mm.genus_total, 0);
    T_NEAR(mm.volume_mm3 / (a * 0.4 * 22.0), 1.0, 1e-3);
    T_NEAR(mm.bbox_min[2], 20 * 2.5 - 1.0, 1e-4);
    T_NEAR(mm.bbox_max[2], 28 * 2.5 + 1.0, 1e-4);
    mesh_done(&m);
}

static void
mirror_map(void *ctx, double x, double y, double z, float out[3])
{
    (void)ctx;
    out[0] = (float)-x;
    out[1] = (float)y;
    out[2] = (float)z;
}

static void
tm_loft_sphere(void)
{
    Mesh m;
    mesh_init(&m);
    double v = sphere_stack(20.0, 2.0, 0.0, &m);
    MeshMeasure mm;
    Err e;
    T_EQ(meshm_measure(&mm, &m, &e), 0);
    T_CHECK(mm.closed && mm.manifold && mm.oriented);
    T_EQ(mm.genus_total, 0);
    T_EQ(mm.degenerate, 0);
    T_NEAR(mm.volume_mm3 / v, 1.0, 0.01);
    mesh_done(&m);
    /* a mirroring map still gives outward triangles (positive volume) */
    double pts[2 * 8];
    circle_pts(pts, 8, 5.0, 0, 0);
    MeasContour c[3] = { { 0, pts, 8 }, { 1, pts, 8 }, { 2, pts, 8 } };
    MeasStack st = { c, 3, 1, 1, 1, 0 };
    mesh_init(&m);
    T_EQ(meas_loft(&m, &st, 0, mirror_map, NULL, &e), 0);
    T_EQ(meshm_measure(&mm, &m, &e), 0);
    T_CHECK(mm.closed && mm.oriented);
    T_CHECK(mm.volume_mm3 > 0);
    mesh_done(&m);
}

/* Contours starting at different points and turning the other way still
 * loft into a mesh whose rings match (no twist: volume near the prism's). */
static void
tm_loft_matching(void)
{
    double p0[2 * 12], p1[2 * 12];
    circle_pts(p0, 12, 10.0, 0, 0);
    for (int i = 0; i < 12; i++) {
        int k = (17 - i) % 12;   /* reversed and shifted */
        p1[2 * i] = p0[2 * k];
        p1[2 * i + 1] = p0[2 * k + 1];
    }
    MeasContour c[2] = { { 0, p0, 12 }, { 1, p1, 12 } };
    MeasStack st = { c, 2, 1, 1, 4, 0 };
    Mesh m;
    mesh_init(&m);
    Err e;
    T_EQ(meas_loft(&m, &st, 96, NULL, NULL, &e), 0);
    MeshMeasure mm;
    T_EQ(meshm_measure(&mm, &m, &e), 0);
    MeasVolume v;
    T_EQ(meas_stack_volume(&v, &st, &e), 0);
    T_NEAR(mm.volume_mm3 / v.volume_mm3, 1.0, 2e-3);
    meas_volume_free(&v);
    mesh_done(&m);
}

static void
tm_stack_errors(void)
{
    double pts[2 * 8];
    circle_pts(pts, 8, 5.0, 0, 0);
    MeasContour c[3] = { { 4, pts, 8 }, { 6, pts, 8 }, { 5, pts, 3 } };
    MeasStack st = { c, 2, 1, 1, 1, 0 };
    MeasVolume v;
    Err e;
    T_EQ(meas_stack_volume(&v, &st, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "slice 5 has no contour");
    c[1].slice = 4;
    T_EQ(meas_stack_volume(&v, &st, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "slice 4 has two contours");
    /* a bad contour names its slice */
    static const double line[] = { 0, 0, 1, 1, 2, 2 };
    c[1] = (MeasContour){ 5, line, 3 };
    T_EQ(meas_stack_volume(&v, &st, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "slice 5");
    st.n_c = 0;
    T_EQ(meas_stack_volume(&v, &st, &e), ERR_RANGE);
    st.n_c = 1;
    st.thickness = 0;
    T_EQ(meas_stack_volume(&v, &st, &e), ERR_RANGE);
    Mesh m;
    mesh_init(&m);
    st.thickness = 1;
    T_EQ(meas_loft(&m, &st, 2, NULL, NULL, &e), ERR_RANGE);
    mesh_done(&m);
}

static void
tm_voxel_volume(void)
{
    Vol *v;
    PhantomInfo info;
    Err e;
    T_EQ(phantom_make(&v, PHANTOM_SPHERE, 64, 0.5, &info, &e), 0);
    size_t n;
    double mm3;
    T_EQ(meas_voxel_volume(&n, &mm3, v, 0.0, INFINITY, &e), 0);
    T_NEAR(mm3, n * 0.125, 1e-9);
    T_NEAR(mm3 / info.volume_mm3, 1.0, 0.01);
    /* everything */
    T_EQ(meas_voxel_volume(&n, &mm3, v, -INFINITY, INFINITY, &e), 0);
    T_EQ(n, 64 * 64 * 64);
    T_EQ(meas_voxel_volume(&n, &mm3, v, 1.0, 0.0, &e), ERR_RANGE);
    vol_unref(v);
}

static void
tm_distance_angle(void)
{
    double a[3] = { 1, 2, 3 }, b[3] = { 4, 6, 3 }, c[3] = { 1, 2, 10 };
    T_NEAR(meas_distance(a, b), 5.0, 1e-15);
    T_NEAR(meas_distance(a, a), 0.0, 0);
    double deg;
    Err e;
    T_EQ(meas_angle(&deg, a, b, c, &e), 0);
    T_NEAR(deg, 90.0, 1e-12);
    double d[3] = { -2, -2, 3 };   /* opposite to b from a */
    T_EQ(meas_angle(&deg, a, b, d, &e), 0);
    T_NEAR(deg, 180.0, 1e-12);
    T_EQ(meas_angle(&deg, a, b, b, &e), 0);
    T_NEAR(deg, 0.0, 1e-12);
    double f[3] = { 1 + 1, 2 + sqrt(3.0), 3 };   /* 60 degrees from the x axis */
    double g[3] = { 2, 2, 3 };
    T_EQ(meas_angle(&deg, a, f, g, &e), 0);
    T_NEAR(deg, 60.0, 1e-12);
    T_EQ(meas_angle(&deg, a, a, b, &e), ERR_RANGE);
}

void t_meas(void);
void
t_meas(void)
{
    T_RUN(tm_area_closed_form);
    T_RUN(tm_area_circle_limit);
    T_RUN(tm_area_vs_fine_polygon);
    T_RUN(tm_area_vs_mask);
    T_RUN(tm_area_errors);
    T_RUN(tm_sphere_stack);
    T_RUN(tm_cylinder_exact);
    T_RUN(tm_loft_sphere);
    T_RUN(tm_loft_matching);
    T_RUN(tm_stack_errors);
    T_RUN(tm_voxel_volume);
    T_RUN(tm_distance_angle);
}
