/* Tests of the closed interpolating cubic B-spline (src/alg/bspline.c). */
#include <math.h>
#include <string.h>

#include "alg/bspline.h"
#include "core/alloc.h"
#include "t.h"

/* Area by Green's formula from the exposed coefficients, integrated exactly:
 * int_0^1 x y' dt with x = sum a_j t^j, y' = sum j b_j t^(j-1) is
 * sum_{j,k} a_j k b_k / (j + k). */
static double
green_area(const BSpline *s)
{
    double a = 0;
    for (int i = 0; i < s->n; i++) {
        double cx[4], cy[4];
        bspline_piece(s, i, cx, cy);
        for (int j = 0; j < 4; j++) {
            for (int k = 1; k < 4; k++) {
                a += (cx[j] * k * cy[k] - cy[j] * k * cx[k]) / (j + k);
            }
        }
    }
    return 0.5 * a;
}

static void
interpolates_points_exactly(void)
{
    const double xy[] = { 10, 10, 50, 12, 70, 40, 45, 80, 15, 60, 5, 30 };
    BSpline *s;
    Err e;
    T_EQ(bspline_fit(&s, xy, 6, &e), ERR_OK);
    if (!s) {
        return;
    }
    T_EQ(s->n, 6);
    for (int i = 0; i < 6; i++) {
        double p[2];
        bspline_eval(s, i, p, NULL, NULL);
        T_NEAR(p[0], xy[2 * i], 1e-12);
        T_NEAR(p[1], xy[2 * i + 1], 1e-12);
        /* the end of the previous piece is the same point */
        bspline_eval_piece(s, (i + 5) % 6, 1.0, p, NULL, NULL);
        T_NEAR(p[0], xy[2 * i], 1e-12);
        T_NEAR(p[1], xy[2 * i + 1], 1e-12);
    }
    /* the control points solve the 1-4-1 system */
    for (int i = 0; i < 6; i++) {
        for (int k = 0; k < 2; k++) {
            double l = s->ctl[2 * ((i + 5) % 6) + k], c = s->ctl[2 * i + k];
            double r = s->ctl[2 * ((i + 1) % 6) + k];
            T_NEAR((l + 4 * c + r) / 6, xy[2 * i + k], 1e-12);
        }
    }
    /* wraps: u = n is P_0 again, u = -1 is P_{n-1} */
    double p[2];
    bspline_eval(s, 6.0, p, NULL, NULL);
    T_NEAR(p[0], 10, 1e-12);
    bspline_eval(s, -1.0, p, NULL, NULL);
    T_NEAR(p[0], 5, 1e-12);
    T_NEAR(p[1], 30, 1e-12);
    bspline_free(s);
}

static void
c2_at_every_joint(void)
{
    const double xy[] = { 0, 0, 4, -1, 9, 3, 7, 8, 2, 6, -1, 3, 0.5, 1.5 };
    BSpline *s;
    Err e;
    T_EQ(bspline_fit(&s, xy, 7, &e), ERR_OK);
    if (!s) {
        return;
    }
    for (int i = 0; i < s->n; i++) {
        int j = (i + 1) % s->n;
        double pa[2], da[2], ca[2], pb[2], db[2], cb[2];
        bspline_eval_piece(s, i, 1.0, pa, da, ca);
        bspline_eval_piece(s, j, 0.0, pb, db, cb);
        for (int k = 0; k < 2; k++) {
            T_NEAR(pa[k], pb[k], 1e-12);
            T_NEAR(da[k], db[k], 1e-12);
            T_NEAR(ca[k], cb[k], 1e-12);
        }
    }
    /* derivative against a central difference inside a piece */
    double p1[2], p2[2], d[2], h = 1e-6;
    bspline_eval(s, 2.3 + h, p1, NULL, NULL);
    bspline_eval(s, 2.3 - h, p2, NULL, NULL);
    bspline_eval(s, 2.3, NULL, d, NULL);
    T_NEAR(d[0], (p1[0] - p2[0]) / (2 * h), 1e-6);
    T_NEAR(d[1], (p1[1] - p2[1]) / (2 * h), 1e-6);
    bspline_free(s);
}

/* Points on a circle of radius 10: the spline stays near the circle.  Errors
 * measured (relative): 4 points radius 2.8%, area 2.9%; 8 points 0.12% and
 * 0.12%; 32 points 3.9e-6 and 4.2e-6.  The bounds are about twice those. */
static void
circle_through_points(void)
{
    const int counts[3] = { 4, 8, 32 };
    const double rad_tol[3] = { 0.06, 0.0025, 1e-5 }, area_tol[3] = { 0.06, 0.0025, 1e-5 };
    for (int c = 0; c < 3; c++) {
        int n = counts[c];
        double xy[64];
        for (int i = 0; i < n; i++) {
            xy[2 * i] = 50 + 10 * cos(2 * M_PI * i / n);
            xy[2 * i + 1] = 40 + 10 * sin(2 * M_PI * i / n);
        }
        BSpline *s;
        Err e;
        T_EQ(bspline_fit(&s, xy, n, &e), ERR_OK);
        if (!s) {
            return;
        }
        double worst = 0;
        for (int k = 0; k < 100 * n; k++) {
            double p[2];
            bspline_eval(s, k / 100.0, p, NULL, NULL);
            worst = fmax(worst, fabs(hypot(p[0] - 50, p[1] - 40) - 10) / 10);
        }
        T_CHECK(worst < rad_tol[c]);
        /* counter-clockwise in (x, y) maths axes is clockwise on a y-down screen: A > 0 */
        double a = green_area(s);
        T_CHECK(fabs(a - M_PI * 100) / (M_PI * 100) < area_tol[c]);
        T_CHECK(!bspline_self_intersects(s, 16, NULL, NULL));
        bspline_free(s);
    }
}

static void
square_area_is_exact_polynomial_integral(void)
{
    /* symmetric input: the spline through the square's corners; Green's
     * formula on the coefficients against a fine polygon of samples */
    const double xy[] = { 0, 0, 10, 0, 10, 10, 0, 10 };
    BSpline *s;
    Err e;
    T_EQ(bspline_fit(&s, xy, 4, &e), ERR_OK);
    if (!s) {
        return;
    }
    double *pts;
    int m;
    T_EQ(bspline_sample(s, 2000, &pts, &m, &e), ERR_OK);
    T_EQ(m, 8000);
    double shoelace = 0;
    for (int i = 0; i < m; i++) {
        int j = (i + 1) % m;
        shoelace += pts[2 * i] * pts[2 * j + 1] - pts[2 * j] * pts[2 * i + 1];
    }
    alloc_free(pts);
    T_NEAR(green_area(s), 0.5 * shoelace, 1e-4);
    /* the spline bulges out of the square: more than 100, less than the circle through it */
    T_CHECK(green_area(s) > 100 && green_area(s) < M_PI * 50);
    bspline_free(s);
}

static void
degenerate_inputs(void)
{
    BSpline *s;
    Err e;
    const double two[] = { 0, 0, 5, 5 };
    T_EQ(bspline_fit(&s, two, 2, &e), ERR_RANGE);
    T_CHECK(s == NULL);
    T_CONTAINS(e.msg, "at least 3 points, got 2");
    /* repeats dropped: 5 given, 2 distinct */
    const double rep[] = { 0, 0, 0, 0, 5, 5, 5, 5, 0, 0 };
    T_EQ(bspline_fit(&s, rep, 5, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "3 distinct points, got 2");
    const double line[] = { 0, 0, 1, 1, 2, 2, 5, 5 };
    T_EQ(bspline_fit(&s, line, 4, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "lie on one line");
    const double inf[] = { 0, 0, 1, INFINITY, 2, 0 };
    T_EQ(bspline_fit(&s, inf, 3, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "point 2");
    /* a closing copy of the first point and a doubled point are dropped */
    const double closed[] = { 0, 0, 4, 0, 4, 0, 4, 3, 0, 0 };
    T_EQ(bspline_fit(&s, closed, 5, &e), ERR_OK);
    if (s) {
        T_EQ(s->n, 3);
        double p[2];
        bspline_eval(s, 2, p, NULL, NULL);
        T_NEAR(p[0], 4, 1e-12);
        T_NEAR(p[1], 3, 1e-12);
        bspline_free(s);
    }
    /* three points: the smallest system (both neighbours are the others) */
    const double tri[] = { 0, 0, 6, 0, 0, 6 };
    T_EQ(bspline_fit(&s, tri, 3, &e), ERR_OK);
    if (s) {
        for (int k = 0; k < 2; k++) {
            /* C_i = (3 P_i - (P_j + P_k) / 2) / ... : check the system directly */
            double c0 = s->ctl[k], c1 = s->ctl[2 + k], c2 = s->ctl[4 + k];
            T_NEAR(c2 + 4 * c0 + c1, 6 * tri[k], 1e-12);
            T_NEAR(c0 + 4 * c1 + c2, 6 * tri[2 + k], 1e-12);
        }
        bspline_free(s);
    }
}

static void
self_intersection_detected(void)
{
    /* points given in bow-tie order: the curve crosses itself */
    const double diamond[] = { 0, 0, 10, 10, 20, 0, 10, -10 };
    const double bow[] = { 0, 0, 20, 10, 20, 0, 0, 10 };
    BSpline *s;
    Err e;
    int a = -1, b = -1;
    T_EQ(bspline_fit(&s, bow, 4, &e), ERR_OK);
    if (s) {
        T_CHECK(bspline_self_intersects(s, 16, &a, &b));
        T_CHECK(a >= 0 && b > a && b < 4);
        bspline_free(s);
    }
    T_EQ(bspline_fit(&s, diamond, 4, &e), ERR_OK);
    if (s) {
        T_CHECK(!bspline_self_intersects(s, 16, NULL, NULL)); /* a diamond: simple */
        bspline_free(s);
    }
    /* polygons */
    const double sq[] = { 0, 0, 4, 0, 4, 4, 0, 4 };
    const double bt[] = { 0, 0, 4, 4, 4, 0, 0, 4 };
    const double fold[] = { 0, 0, 4, 0, 2, 0, 2, 3 };
    int ea, eb;
    T_CHECK(!bspline_poly_self_intersects(sq, 4, NULL, NULL));
    T_CHECK(bspline_poly_self_intersects(bt, 4, &ea, &eb));
    T_EQ(ea, 0);
    T_EQ(eb, 2);
    T_CHECK(bspline_poly_self_intersects(fold, 4, NULL, NULL));
}

static void
sampling_and_step(void)
{
    const double xy[] = { 0, 0, 100, 0, 100, 100, 0, 100 };
    BSpline *s;
    Err e;
    T_EQ(bspline_fit(&s, xy, 4, &e), ERR_OK);
    if (!s) {
        return;
    }
    int k = bspline_samples_for_step(s, 0.5);
    T_CHECK(k >= 200 && k <= 300); /* pieces are a bit over 100 long */
    double *pts;
    int m;
    T_EQ(bspline_sample(s, k, &pts, &m, &e), ERR_OK);
    double worst = 0;
    for (int i = 0; i < m; i++) {
        int j = (i + 1) % m;
        worst = fmax(worst, hypot(pts[2 * j] - pts[2 * i], pts[2 * j + 1] - pts[2 * i + 1]));
    }
    T_CHECK(worst <= 0.5);
    T_NEAR(pts[0], 0, 1e-12);
    T_NEAR(pts[2 * k], 100, 1e-12); /* sample k is P_1 */
    alloc_free(pts);
    T_EQ(bspline_sample(s, 0, &pts, &m, &e), ERR_RANGE);
    bspline_free(s);
}

void t_bspline(void);
void
t_bspline(void)
{
    T_RUN(interpolates_points_exactly);
    T_RUN(c2_at_every_joint);
    T_RUN(circle_through_points);
    T_RUN(square_area_is_exact_polynomial_integral);
    T_RUN(degenerate_inputs);
    T_RUN(self_intersection_detected);
    T_RUN(sampling_and_step);
}
