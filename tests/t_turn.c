/* t_turn.c - turning functions and the Arkin et al. metric. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../src/alg/turn.h"
#include "../src/core/alloc.h"
#include "t.h"

static uint64_t turn_rng = 12345;

static double
rnd(void)
{
    turn_rng = turn_rng * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(turn_rng >> 11) / 9007199254740992.0;
}

/* A random star-shaped polygon of n vertices (simple by construction). */
static void
rand_poly(double *xy, int n)
{
    double ang[256];
    double acc = 0.0;
    for (int i = 0; i < n; i++) {
        acc += 0.2 + rnd();
        ang[i] = acc;
    }
    for (int i = 0; i < n; i++) {
        double a = ang[i] / acc * 2.0 * M_PI, r = 0.3 + rnd();
        xy[2 * i] = r * cos(a);
        xy[2 * i + 1] = r * sin(a);
    }
}

static double
dist_of(const double *p, int n, const double *q, int m, bool brute)
{
    TurnFn a, b;
    TurnMatch r;
    Err e;
    T_EQ(turn_from_polygon(&a, p, n, &e), 0);
    T_EQ(turn_from_polygon(&b, q, m, &e), 0);
    int rc = brute ? turn_distance_brute(&r, &a, &b, &e) : turn_distance(&r, &a, &b, &e);
    T_EQ(rc, 0);
    turn_free(&a);
    turn_free(&b);
    return r.dist;
}

static void
transform(double *out, const double *in, int n, double rot, double sc, double tx, int shift,
          bool reverse)
{
    for (int i = 0; i < n; i++) {
        int k = (i + shift) % n;
        if (reverse) {
            k = (n - 1 - i + shift) % n;
        }
        double x = in[2 * k], y = in[2 * k + 1];
        out[2 * i] = sc * (x * cos(rot) - y * sin(rot)) + tx;
        out[2 * i + 1] = sc * (x * sin(rot) + y * cos(rot)) - 2 * tx;
    }
}

static void
tf_square(void)
{
    static const double sq[] = { 0, 0, 2, 0, 2, 2, 0, 2 };
    TurnFn t;
    Err e;
    T_EQ(turn_from_polygon(&t, sq, 4, &e), 0);
    T_EQ(t.n, 4);
    T_NEAR(t.s[1], 0.25, 1e-15);
    T_NEAR(t.s[3], 0.75, 1e-15);
    T_NEAR(t.theta[0], 0.0, 1e-15);
    T_NEAR(t.theta[3], 1.5 * M_PI, 1e-15);
    T_NEAR(t.turn[0], 0.5 * M_PI, 1e-15);
    /* int Theta = (0 + pi/2 + pi + 3pi/2) / 4 */
    T_NEAR(t.integral, 0.75 * M_PI, 1e-14);
    turn_free(&t);
    /* clockwise input is reversed; collinear and repeated vertices dropped */
    static const double cw[] = { 0, 0, 0, 2, 0, 2, 1, 2, 2, 2, 2, 0 };
    T_EQ(turn_from_polygon(&t, cw, 6, &e), 0);
    T_EQ(t.n, 4);
    turn_free(&t);
}

static void
tf_errors(void)
{
    TurnFn t;
    Err e;
    static const double line[] = { 0, 0, 1, 1, 2, 2 };
    T_EQ(turn_from_polygon(&t, line, 3, &e), ERR_RANGE);
    static const double two[] = { 0, 0, 1, 1, 0, 0 };
    T_EQ(turn_from_polygon(&t, two, 3, &e), ERR_RANGE);
    /* a pentagram winds twice */
    double star[10];
    for (int i = 0; i < 5; i++) {
        star[2 * i] = cos(4.0 * M_PI * i / 5);
        star[2 * i + 1] = sin(4.0 * M_PI * i / 5);
    }
    T_EQ(turn_from_polygon(&t, star, 5, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "turns 2 times");
    double nan_p[] = { 0, 0, 1, 0, NAN, 1 };
    T_EQ(turn_from_polygon(&t, nan_p, 3, &e), ERR_RANGE);
}

static void
tf_identical_invariant(void)
{
    double p[2 * 40], q[2 * 40];
    for (int rep = 0; rep < 20; rep++) {
        int n = 3 + (int)(rnd() * 37);
        rand_poly(p, n);
        T_NEAR(dist_of(p, n, p, n, false), 0.0, 1e-6);
        /* rotation, scale, translation and start point */
        transform(q, p, n, 6.0 * rnd() - 3.0, 0.01 + 100 * rnd(), 50 * rnd(),
                  (int)(rnd() * n), false);
        T_NEAR(dist_of(p, n, q, n, false), 0.0, 1e-6);
        /* a reversed vertex order is made counter-clockwise first */
        transform(q, p, n, 1.0, 2.0, 0.0, 3 % n, true);
        T_NEAR(dist_of(p, n, q, n, false), 0.0, 1e-6);
    }
}

static void
tf_fast_equals_brute(void)
{
    double p[2 * 64], q[2 * 64];
    int bad = 0;
    double worst = 0.0;
    for (int rep = 0; rep < 400; rep++) {
        int n = 3 + (int)(rnd() * 40), m = 3 + (int)(rnd() * 40);
        rand_poly(p, n);
        rand_poly(q, m);
        double f = dist_of(p, n, q, m, false), b = dist_of(p, n, q, m, true);
        double d = fabs(f * f - b * b);
        worst = d > worst ? d : worst;
        bad += d > 1e-9;
    }
    T_EQ(bad, 0);
    T_CHECK(worst < 1e-9);
}

/* The events are enough: no shift on a fine grid beats the minimum. */
static void
tf_grid_never_better(void)
{
    double p[2 * 24], q[2 * 24];
    for (int rep = 0; rep < 20; rep++) {
        int n = 3 + (int)(rnd() * 20), m = 3 + (int)(rnd() * 20);
        rand_poly(p, n);
        rand_poly(q, m);
        TurnFn a, b;
        TurnMatch r;
        Err e;
        T_EQ(turn_from_polygon(&a, p, n, &e), 0);
        T_EQ(turn_from_polygon(&b, q, m, &e), 0);
        T_EQ(turn_distance(&r, &a, &b, &e), 0);
        double best = INFINITY;
        for (int k = 0; k < 4000; k++) {
            double t = k / 4000.0, c = a.integral - b.integral + 2 * M_PI * t;
            double h = turn_sq_at(&a, &b, t) - c * c;
            best = h < best ? h : best;
        }
        T_CHECK(r.dist * r.dist <= best + 1e-9);
        /* and the grid comes close to it */
        T_CHECK(best - r.dist * r.dist < 0.05);
        /* the reported shift and rotation give the distance */
        double g = turn_sq_at(&a, &b, r.shift);
        double c = a.integral - b.integral + 2 * M_PI * r.shift;
        T_NEAR(sqrt(fmax(0.0, g - c * c)), r.dist, 1e-7);
        T_NEAR(r.rotation, -c, 1e-12);
        turn_free(&a);
        turn_free(&b);
    }
}

static void
tf_metric_axioms(void)
{
    double p[2 * 30], q[2 * 30], r[2 * 30];
    int asym = 0, tri = 0, range = 0;
    for (int rep = 0; rep < 200; rep++) {
        int n = 3 + (int)(rnd() * 27), m = 3 + (int)(rnd() * 27), k = 3 + (int)(rnd() * 27);
        rand_poly(p, n);
        rand_poly(q, m);
        rand_poly(r, k);
        double ab = dist_of(p, n, q, m, false), ba = dist_of(q, m, p, n, false);
        double bc = dist_of(q, m, r, k, false), ac = dist_of(p, n, r, k, false);
        asym += fabs(ab - ba) > 1e-7;
        tri += ac > ab + bc + 1e-7;
        double mm = turn_normalise(ab);
        range += !(mm >= 0.0 && mm <= 1.0 && ab >= 0);
    }
    T_EQ(asym, 0);
    T_EQ(tri, 0);
    T_EQ(range, 0);
    T_NEAR(turn_normalise(M_PI / 4), 0.5, 1e-15);
    T_NEAR(turn_normalise(10.0), 1.0, 0);
}

/* Square against a 2:1 rectangle, checked against the brute force and a
 * hand value at the shift 0: Theta differ only where the sides do. */
static void
tf_square_rect(void)
{
    static const double sq[] = { 0, 0, 1, 0, 1, 1, 0, 1 };
    static const double re[] = { 0, 0, 2, 0, 2, 1, 0, 1 };
    double f = dist_of(sq, 4, re, 4, false), b = dist_of(sq, 4, re, 4, true);
    T_NEAR(f, b, 1e-12);
    T_CHECK(f > 0.1 && f < 1.0);
    /* the best shift of a square onto itself is any multiple of 1/4: 0 */
    T_NEAR(dist_of(sq, 4, sq, 4, false), 0.0, 1e-7);
}

static void
tf_hist_polygon(void)
{
    static const double c[] = { 1, 2, 0, 1 };
    double *xy;
    int n;
    Err e;
    T_EQ(turn_hist_polygon(&xy, &n, c, 4, &e), 0);
    T_EQ(n, 8);
    static const double want[] = { 0, -0.1, 1, -0.1, 1, 0.5, 0.875, 0.5, 0.625, 0.0,
                                   0.375, 1.0, 0.125, 0.5, 0, 0.5 };
    for (int i = 0; i < 16; i++) {
        T_NEAR(xy[i], want[i], 1e-15);
    }
    TurnFn t;
    T_EQ(turn_from_polygon(&t, xy, n, &e), 0);
    T_EQ(t.n, 8);
    turn_free(&t);
    alloc_free(xy);
    /* equal bins: the tops are collinear and dropped, leaving a rectangle */
    static const double eq[] = { 3, 3, 3 };
    T_EQ(turn_hist_polygon(&xy, &n, eq, 3, &e), 0);
    T_EQ(n, 7);
    T_EQ(turn_from_polygon(&t, xy, n, &e), 0);
    T_EQ(t.n, 4);
    turn_free(&t);
    alloc_free(xy);
    /* counts scaled by any factor give the same polygon */
    static const double c2[] = { 10, 20, 0, 10 };
    T_EQ(turn_hist_polygon(&xy, &n, c2, 4, &e), 0);
    T_NEAR(xy[11], 1.0, 1e-15);
    alloc_free(xy);
    static const double zero[] = { 0, 0, 0 };
    T_EQ(turn_hist_polygon(&xy, &n, zero, 3, &e), ERR_RANGE);
    T_CONTAINS(e.msg, "empty");
    static const double neg[] = { 1, -1 };
    T_EQ(turn_hist_polygon(&xy, &n, neg, 2, &e), ERR_RANGE);
    T_EQ(turn_hist_polygon(&xy, &n, c, 0, &e), ERR_RANGE);
    /* one bin: a rectangle; two one-bin histograms are identical */
    static const double one[] = { 5 };
    T_EQ(turn_hist_polygon(&xy, &n, one, 1, &e), 0);
    T_EQ(turn_from_polygon(&t, xy, n, &e), 0);
    T_EQ(t.n, 4);
    TurnMatch r;
    T_EQ(turn_distance(&r, &t, &t, &e), 0);
    T_NEAR(r.metric, 0.0, 1e-7);
    turn_free(&t);
    alloc_free(xy);
}

/* Histogram shapes: a peak vs the same peak (scaled), a flat one, two peaks. */
static void
tf_hist_verdicts(void)
{
    double g[32], g2[32], flat[32], bi[32];
    for (int i = 0; i < 32; i++) {
        double x = (i - 15.5) / 4.0;
        g[i] = 1000 * exp(-0.5 * x * x);
        g2[i] = 3 * g[i];
        flat[i] = 50;
        double u = (i - 7.5) / 2.0, v = (i - 23.5) / 2.0;
        bi[i] = 1000 * (exp(-0.5 * u * u) + exp(-0.5 * v * v));
    }
    double *p[4];
    int n[4];
    Err e;
    const double *src[4] = { g, g2, flat, bi };
    TurnFn t[4];
    for (int k = 0; k < 4; k++) {
        T_EQ(turn_hist_polygon(&p[k], &n[k], src[k], 32, &e), 0);
        T_EQ(turn_from_polygon(&t[k], p[k], n[k], &e), 0);
    }
    TurnMatch r;
    T_EQ(turn_distance(&r, &t[0], &t[1], &e), 0);
    T_NEAR(r.metric, 0.0, 1e-6);
    T_EQ(turn_distance(&r, &t[0], &t[2], &e), 0);
    double m_flat = r.metric;
    T_EQ(turn_distance(&r, &t[0], &t[3], &e), 0);
    double m_bi = r.metric;
    T_CHECK(m_flat > 0.05 && m_flat <= 1.0);
    T_CHECK(m_bi > 0.05 && m_bi <= 1.0);
    for (int k = 0; k < 4; k++) {
        turn_free(&t[k]);
        alloc_free(p[k]);
    }
}

void t_turn(void);
void
t_turn(void)
{
    T_RUN(tf_square);
    T_RUN(tf_errors);
    T_RUN(tf_identical_invariant);
    T_RUN(tf_fast_equals_brute);
    T_RUN(tf_grid_never_better);
    T_RUN(tf_metric_axioms);
    T_RUN(tf_square_rect);
    T_RUN(tf_hist_polygon);
    T_RUN(tf_hist_verdicts);
}
