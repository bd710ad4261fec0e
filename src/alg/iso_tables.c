/* iso_tables.c - derives the marching-cubes case tables (see iso_tables.h).
 *
 * For every configuration, every decision of its ambiguous faces and every
 * interior decision, the builder
 *   1. joins the cell's corners into regions: along cube edges with equal
 *      signs, across ambiguous faces as decided, and through the interior;
 *   2. cuts each face into contour segments (two crossings: one segment;
 *      four: the decided pair), oriented with the outside on the left seen
 *      from outside the cell, and chains them into closed contours;
 *   3. groups the contours by the pair (inside region, outside region) they
 *      separate: inside a ball every surface piece separates it, the pieces
 *      and regions form a tree, so one pair is one piece;
 *   4. triangulates each piece: a disk by the shortest triangulation whose
 *      chords join vertices on no common face (such a chord belongs to this
 *      cell alone, so no edge can be shared by three triangles across
 *      cells), else a fan around an extra vertex; a tube by the shortest
 *      band between its two contours with the same rule.
 */
#include "iso_tables.h"

#include <math.h>
#include <pthread.h>
#include <string.h>

const uint8_t iso_face_corner[6][4] = {
    { 0, 2, 6, 4 }, { 1, 3, 7, 5 }, { 0, 1, 5, 4 }, { 2, 3, 7, 6 }, { 0, 1, 3, 2 }, { 4, 5, 7, 6 },
};

const uint8_t iso_edge_corner[12][2] = {
    { 0, 1 }, { 2, 3 }, { 4, 5 }, { 6, 7 }, { 0, 2 }, { 1, 3 },
    { 4, 6 }, { 5, 7 }, { 0, 4 }, { 1, 5 }, { 2, 6 }, { 3, 7 },
};

/* Capacities; the build fails (ok = false) rather than overflow. */
enum { ISO_ENT_CAP = 10496, ISO_IMASK_CAP = 1024, ISO_TRI_CAP = 3 * 16 * ISO_ENT_CAP,
       ISO_EXT_CAP = 4096 };

static IsoEnt iso_ent_pool[ISO_ENT_CAP];
static uint8_t iso_imask_pool[ISO_IMASK_CAP];
static uint8_t iso_tri_pool[ISO_TRI_CAP];
static float iso_ext_pool[ISO_EXT_CAP * 12];
static IsoTables iso_tab;
static pthread_once_t iso_once = PTHREAD_ONCE_INIT;

/* ---- the interior test (runtime) ------------------------------------- */

/* Sweeps z over the cell: on the z-range where z-edges i, j (a diagonal
 * of the slice square) are inside and k, l outside, the slice's bilinear
 * saddle joins i-j when q = e_i e_j - e_k e_l >= 0 and k-l when q < 0.
 * Returns false when the range is empty; else q's max and min on it. */
static bool
iso_sweep(const double g[8], int i, int j, int k, int l, double *qmax, double *qmin)
{
    double lo = 0.0, hi = 1.0;
    const int pe[2] = { i, j }, ne[2] = { k, l };
    for (int n = 0; n < 2; n++) {
        double a = g[pe[n]], b = g[pe[n] + 4];
        if (a < 0 && b < 0) {
            return false;
        }
        if (a >= 0 && b < 0) {
            hi = fmin(hi, a / (a - b));
        } else if (a < 0 && b >= 0) {
            lo = fmax(lo, a / (a - b));
        }
        a = g[ne[n]];
        b = g[ne[n] + 4];
        if (a >= 0 && b >= 0) {
            return false;
        }
        if (a < 0 && b >= 0) {
            hi = fmin(hi, a / (a - b));
        } else if (a >= 0 && b < 0) {
            lo = fmax(lo, a / (a - b));
        }
    }
    if (!(lo <= hi)) {
        return false;
    }
    double ts[3] = { lo, hi, -1.0 };
    double di = g[i + 4] - g[i], dj = g[j + 4] - g[j], dk = g[k + 4] - g[k];
    double dl = g[l + 4] - g[l];
    double A = di * dj - dk * dl;
    double B = g[i] * dj + g[j] * di - g[k] * dl - g[l] * dk;
    if (A != 0) {
        double tv = -B / (2 * A);
        if (tv > lo && tv < hi) {
            ts[2] = tv;
        }
    }
    *qmax = -INFINITY;
    *qmin = INFINITY;
    for (int n = 0; n < 3; n++) {
        double t = ts[n];
        if (t < 0) {
            continue;
        }
        /* a (1 - t) + b t is exact at t = 0 and 1: the face decider's values */
        double ei = g[i] * (1 - t) + g[i + 4] * t, ej = g[j] * (1 - t) + g[j + 4] * t;
        double ek = g[k] * (1 - t) + g[k + 4] * t, el = g[l] * (1 - t) + g[l + 4] * t;
        double q = ei * ej - ek * el;
        *qmax = fmax(*qmax, q);
        *qmin = fmin(*qmin, q);
    }
    return true;
}

int
iso_interior_bits(const double g[8], int mask)
{
    int ib = 0;
    double qmax, qmin;
    /* z-edges sit at corners 0..3 (bottom) and 4..7 (top); the slice square
     * runs 0, 1, 3, 2, so its diagonals are 0-3 (A) and 1-2 (B) */
    if ((mask & (ISO_IN_PA | ISO_IN_NB)) && iso_sweep(g, 0, 3, 1, 2, &qmax, &qmin)) {
        if (qmax >= 0) {
            ib |= ISO_IN_PA;
        }
        if (qmin < 0) {
            ib |= ISO_IN_NB;
        }
    }
    if ((mask & (ISO_IN_PB | ISO_IN_NA)) && iso_sweep(g, 1, 2, 0, 3, &qmax, &qmin)) {
        if (qmax >= 0) {
            ib |= ISO_IN_PB;
        }
        if (qmin < 0) {
            ib |= ISO_IN_NA;
        }
    }
    return ib & mask;
}

/* ---- the builder (first use) ------------------------------------------ */

static int
iso_uf_find(int *p, int a)
{
    while (p[a] != a) {
        p[a] = p[p[a]];
        a = p[a];
    }
    return a;
}

static void
iso_uf_join(int *p, int a, int b)
{
    a = iso_uf_find(p, a);
    b = iso_uf_find(p, b);
    if (a != b) {
        p[a < b ? b : a] = a < b ? a : b;
    }
}

static int
iso_edge_of(int a, int b)
{
    if (a > b) {
        int t = a;
        a = b;
        b = t;
    }
    switch (a ^ b) {
    case 1: return (a >> 1) & 3;
    case 2: return 4 + ((a & 1) | ((a >> 1) & 2));
    default: return 8 + (a & 3);
    }
}

/* Faces an edge slot lies on, as a 6-bit mask. */
static int
iso_edge_faces(int e)
{
    int lo = iso_edge_corner[e][0];
    int dx = lo & 1, dy = lo >> 1 & 1, dz = lo >> 2 & 1;
    if (e < 4) {
        return 1 << (2 + dy) | 1 << (4 + dz);
    }
    if (e < 8) {
        return 1 << dx | 1 << (4 + dz);
    }
    return 1 << dx | 1 << (2 + dy);
}

static void
iso_corner_pos(int c, double p[3])
{
    p[0] = c & 1;
    p[1] = c >> 1 & 1;
    p[2] = c >> 2 & 1;
}

static void
iso_edge_mid(int e, double p[3])
{
    double a[3], b[3];
    iso_corner_pos(iso_edge_corner[e][0], a);
    iso_corner_pos(iso_edge_corner[e][1], b);
    for (int i = 0; i < 3; i++) {
        p[i] = 0.5 * (a[i] + b[i]);
    }
}

/* Extra vertices of the case being built (weights over edge slots). */
static float iso_cur_ext[ISO_EXTRA_MAX][12];

static void
iso_slot_pos(int s, double p[3])
{
    if (s < 12) {
        iso_edge_mid(s, p);
        return;
    }
    p[0] = p[1] = p[2] = 0;
    for (int e = 0; e < 12; e++) {
        double q[3];
        iso_edge_mid(e, q);
        for (int i = 0; i < 3; i++) {
            p[i] += iso_cur_ext[s - 12][e] * q[i];
        }
    }
}

static double
iso_dist(int e1, int e2)
{
    double a[3], b[3];
    iso_slot_pos(e1, a);
    iso_slot_pos(e2, b);
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

/* A chord or rung is safe when its ends lie on no common face (an extra
 * vertex lies inside the cell: always safe). */
static bool
iso_safe(int e1, int e2)
{
    return e1 >= 12 || e2 >= 12 || (iso_edge_faces(e1) & iso_edge_faces(e2)) == 0;
}

/* The corner regions of a case: boundary joins, then interior joins. */
static void
iso_regions(int cfg, int fb6, int ib, int *uf, bool interior)
{
    for (int c = 0; c < 8; c++) {
        uf[c] = c;
    }
    for (int e = 0; e < 12; e++) {
        int a = iso_edge_corner[e][0], b = iso_edge_corner[e][1];
        if ((cfg >> a & 1) == (cfg >> b & 1)) {
            iso_uf_join(uf, a, b);
        }
    }
    for (int f = 0; f < 6; f++) {
        const uint8_t *q = iso_face_corner[f];
        int s0 = cfg >> q[0] & 1, s1 = cfg >> q[1] & 1;
        int s2 = cfg >> q[2] & 1, s3 = cfg >> q[3] & 1;
        if (s0 == s2 && s1 == s3 && s0 != s1) {
            int joined_in = fb6 >> f & 1;
            /* the pair with sign == joined_in is the joined diagonal */
            if (s0 == joined_in) {
                iso_uf_join(uf, q[0], q[2]);
            } else {
                iso_uf_join(uf, q[1], q[3]);
            }
        }
    }
    if (!interior) {
        return;
    }
    /* z-edge p runs from corner p to p + 4; pick a corner of the sign wanted */
    static const int pairs[4][3] = {
        { ISO_IN_PA, 0, 3 }, { ISO_IN_PB, 1, 2 }, { ISO_IN_NA, 0, 3 }, { ISO_IN_NB, 1, 2 },
    };
    for (int n = 0; n < 4; n++) {
        if (!(ib & pairs[n][0])) {
            continue;
        }
        int want = n < 2 ? 1 : 0, ca = -1, cb = -1;
        for (int h = 0; h < 2; h++) {
            int a = pairs[n][1] + 4 * h, b = pairs[n][2] + 4 * h;
            if ((cfg >> a & 1) == want) {
                ca = a;
            }
            if ((cfg >> b & 1) == want) {
                cb = b;
            }
        }
        if (ca >= 0 && cb >= 0) {
            iso_uf_join(uf, ca, cb);
        }
    }
}

/* Which interior bits could change the regions of (cfg, fb6). */
static int
iso_relevant(int cfg, int fb6)
{
    int uf[8];
    iso_regions(cfg, fb6, 0, uf, false);
    int m = 0;
    static const int pairs[4][5] = {
        { ISO_IN_PA, 0, 3, 1, 2 }, { ISO_IN_PB, 1, 2, 0, 3 },
        { ISO_IN_NA, 0, 3, 1, 2 }, { ISO_IN_NB, 1, 2, 0, 3 },
    };
    for (int n = 0; n < 4; n++) {
        int want = n < 2 ? 1 : 0;
        int ca = -1, cb = -1;
        bool other_k = false, other_l = false;
        for (int h = 0; h < 2; h++) {
            if ((cfg >> (pairs[n][1] + 4 * h) & 1) == want) {
                ca = pairs[n][1] + 4 * h;
            }
            if ((cfg >> (pairs[n][2] + 4 * h) & 1) == want) {
                cb = pairs[n][2] + 4 * h;
            }
            other_k |= (cfg >> (pairs[n][3] + 4 * h) & 1) != want;
            other_l |= (cfg >> (pairs[n][4] + 4 * h) & 1) != want;
        }
        if (ca >= 0 && cb >= 0 && other_k && other_l &&
            iso_uf_find(uf, ca) != iso_uf_find(uf, cb)) {
            m |= pairs[n][0];
        }
    }
    return m;
}

void
iso_case_regions(int cfg, int fb, int ib, int *n_in, int *n_out)
{
    const IsoTables *t = iso_tables();
    int fb6 = 0;
    for (int i = 0; i < t->cfg[cfg].namb; i++) {
        if (fb >> i & 1) {
            fb6 |= 1 << t->cfg[cfg].face[i];
        }
    }
    int uf[8];
    iso_regions(cfg, fb6, ib, uf, true);
    *n_in = *n_out = 0;
    for (int c = 0; c < 8; c++) {
        if (iso_uf_find(uf, c) == c) {
            if (cfg >> c & 1) {
                (*n_in)++;
            } else {
                (*n_out)++;
            }
        }
    }
}

/* Output of one case build. */
typedef struct IsoBuild {
    uint8_t tri[64 * 3];
    int ntri;
    int next;
    int groups, tubes, fallback;
} IsoBuild;

static void
iso_emit(IsoBuild *b, int s0, int s1, int s2)
{
    if (b->ntri < 64) {
        b->tri[3 * b->ntri] = (uint8_t)s0;
        b->tri[3 * b->ntri + 1] = (uint8_t)s1;
        b->tri[3 * b->ntri + 2] = (uint8_t)s2;
    }
    b->ntri++;
}

/* A fan of polygon p around a new vertex at the mean of its vertices. */
static void
iso_fan(IsoBuild *b, const int *p, int n)
{
    if (b->next >= ISO_EXTRA_MAX) {
        b->fallback++;
        return;
    }
    int x = b->next++;
    memset(iso_cur_ext[x], 0, sizeof iso_cur_ext[x]);
    for (int i = 0; i < n; i++) {
        iso_cur_ext[x][p[i]] += 1.0f / (float)n;
    }
    for (int i = 0; i < n; i++) {
        iso_emit(b, p[i], p[(i + 1) % n], 12 + x);
    }
}

/* Shortest triangulation of polygon p with safe chords only. */
static void
iso_disk(IsoBuild *b, const int *p, int n)
{
    if (n == 3) {
        iso_emit(b, p[0], p[1], p[2]);
        return;
    }
    double cost[12][12];
    int split[12][12];
    for (int len = 1; len < n; len++) {
        for (int i = 0; i + len < n; i++) {
            int j = i + len;
            cost[i][j] = INFINITY;
            split[i][j] = -1;
            if (len == 1) {
                cost[i][j] = 0;
                continue;
            }
            bool boundary = (i == 0 && j == n - 1);
            if (!boundary && !iso_safe(p[i], p[j])) {
                continue;
            }
            double w = boundary ? 0 : iso_dist(p[i], p[j]);
            for (int k = i + 1; k < j; k++) {
                double c = cost[i][k] + cost[k][j] + w;
                if (c < cost[i][j]) {
                    cost[i][j] = c;
                    split[i][j] = k;
                }
            }
        }
    }
    if (!isfinite(cost[0][n - 1])) {
        iso_fan(b, p, n);
        return;
    }
    int stack[24][2], sp = 0;
    stack[sp][0] = 0;
    stack[sp++][1] = n - 1;
    while (sp > 0) {
        sp--;
        int i = stack[sp][0], j = stack[sp][1];
        if (j - i < 2) {
            continue;
        }
        int k = split[i][j];
        iso_emit(b, p[i], p[k], p[j]);
        stack[sp][0] = i;
        stack[sp++][1] = k;
        stack[sp][0] = k;
        stack[sp++][1] = j;
    }
}

/* A tube between contours a (n) and c (m): a band that walks a forward and
 * c backward (both carry the surface's boundary orientation).  Rung (i, j)
 * joins a[r + i] and c[s - j]; the path runs from (0, 0) to (n, m), leaves
 * the start along a and enters the end along c, and avoids (0, j > 0),
 * (i < n, m) and (n, 0), which are the start's rungs again, so every rung
 * is used once.  Every rung must be safe (see iso_disk). */
static bool
iso_tube(IsoBuild *b, const int *a, int n, const int *c, int m)
{
    double best = INFINITY;
    int best_r = -1, best_s = -1;
    uint8_t best_path[32], path[32];
    for (int r = 0; r < n; r++) {
        for (int s = 0; s < m; s++) {
            double cost[13][13];
            uint8_t from[13][13];
            for (int i = 0; i <= n; i++) {
                for (int j = 0; j <= m; j++) {
                    cost[i][j] = INFINITY;
                    from[i][j] = 0;
                    bool banned = (i == 0 && j > 0) || (i < n && j == m) || (i == n && j == 0);
                    int ai = a[(r + i) % n], cj = c[((s - j) % m + m) % m];
                    if (banned || !iso_safe(ai, cj)) {
                        continue;
                    }
                    double w = iso_dist(ai, cj);
                    if (i == 0 && j == 0) {
                        cost[i][j] = w;
                        continue;
                    }
                    if (i > 0 && cost[i - 1][j] + w < cost[i][j]) {
                        cost[i][j] = cost[i - 1][j] + w;
                        from[i][j] = 0;
                    }
                    if (j > 0 && cost[i][j - 1] + w < cost[i][j]) {
                        cost[i][j] = cost[i][j - 1] + w;
                        from[i][j] = 1;
                    }
                }
            }
            /* (n, m) is the start rung again: its cost counted once */
            if (cost[n][m] < best) {
                best = cost[n][m];
                best_r = r;
                best_s = s;
                int i = n, j = m, k = n + m;
                while (k > 0) {
                    path[--k] = from[i][j];
                    if (from[i][j] == 0) {
                        i--;
                    } else {
                        j--;
                    }
                }
                memcpy(best_path, path, (size_t)(n + m));
            }
        }
    }
    if (best_r < 0) {
        return false;
    }
    int i = 0, j = 0;
    for (int k = 0; k < n + m; k++) {
        int ai = a[(best_r + i) % n], cj = c[((best_s - j) % m + m) % m];
        if (best_path[k] == 0) {
            iso_emit(b, ai, a[(best_r + i + 1) % n], cj);
            i++;
        } else {
            iso_emit(b, c[((best_s - j - 1) % m + m) % m], cj, ai);
            j++;
        }
    }
    return true;
}

/* A tube through a ring of three extra vertices, when no band of safe
 * rungs exists: ring vertex k sits halfway between the centroid of both
 * contours and the mean of the k-th third of contour a; a band joins a to
 * the ring and another the ring to c. */
static bool
iso_ring_tube(IsoBuild *b, const int *a, int n, const int *c, int m)
{
    if (b->next + 3 > ISO_EXTRA_MAX) {
        return false;
    }
    int ring[3], rev[3];
    for (int k = 0; k < 3; k++) {
        int x = b->next++;
        float *w = iso_cur_ext[x];
        memset(w, 0, 12 * sizeof(float));
        for (int i = 0; i < n; i++) {
            w[a[i]] += 0.5f / (float)(n + m);
        }
        for (int j = 0; j < m; j++) {
            w[c[j]] += 0.5f / (float)(n + m);
        }
        int i0 = k * n / 3, i1 = (k + 1) * n / 3;
        for (int i = i0; i < i1; i++) {
            w[a[i]] += 0.5f / (float)(i1 - i0);
        }
        ring[k] = 12 + x;
    }
    rev[0] = ring[2];
    rev[1] = ring[1];
    rev[2] = ring[0];
    return iso_tube(b, a, n, rev, 3) && iso_tube(b, ring, 3, c, m);
}

/* Builds the triangles of one case (fb6: decided faces as a 6-bit mask). */
static void
iso_build_case(IsoBuild *b, int cfg, int fb6, int ib)
{
    memset(b, 0, sizeof *b);
    int uf[8];
    iso_regions(cfg, fb6, ib, uf, true);
    int next[12];
    for (int e = 0; e < 12; e++) {
        next[e] = -1;
    }
    for (int f = 0; f < 6; f++) {
        const uint8_t *q = iso_face_corner[f];
        int s[4], cut[4], nc = 0;
        for (int k = 0; k < 4; k++) {
            s[k] = cfg >> q[k] & 1;
        }
        for (int k = 0; k < 4; k++) {
            if (s[k] != s[(k + 1) % 4]) {
                cut[nc++] = k;
            }
        }
        /* segments as (edge-in-face index u, v, reference corner k, its sign) */
        int seg[2][2], ref[2], nseg = 0;
        if (nc == 2) {
            seg[0][0] = cut[0];
            seg[0][1] = cut[1];
            /* the corner after cut[0] lies between the two cuts on one side */
            ref[0] = (cut[0] + 1) % 4;
            nseg = 1;
        } else if (nc == 4) {
            int joined_in = fb6 >> f & 1;
            /* cut off the corners of the diagonal that is not joined */
            for (int k = 0; k < 4; k++) {
                if (s[k] != joined_in) {
                    seg[nseg][0] = (k + 3) % 4;
                    seg[nseg][1] = k;
                    ref[nseg++] = k;
                }
            }
        }
        double nf[3] = { 0, 0, 0 };
        nf[f / 2] = (f & 1) ? 1.0 : -1.0;
        for (int n = 0; n < nseg; n++) {
            int eu = iso_edge_of(q[seg[n][0]], q[(seg[n][0] + 1) % 4]);
            int ev = iso_edge_of(q[seg[n][1]], q[(seg[n][1] + 1) % 4]);
            double pu[3], pv[3], pr[3], d1[3], d2[3];
            iso_edge_mid(eu, pu);
            iso_edge_mid(ev, pv);
            iso_corner_pos(q[ref[n]], pr);
            for (int i = 0; i < 3; i++) {
                d1[i] = pv[i] - pu[i];
                d2[i] = pr[i] - pu[i];
            }
            double cr = (d1[1] * d2[2] - d1[2] * d2[1]) * nf[0] +
                        (d1[2] * d2[0] - d1[0] * d2[2]) * nf[1] +
                        (d1[0] * d2[1] - d1[1] * d2[0]) * nf[2];
            /* outside on the left seen from outside: cr > 0 for an outside ref */
            bool ref_out = !(cfg >> q[ref[n]] & 1);
            if ((cr > 0) != ref_out) {
                int t = eu;
                eu = ev;
                ev = t;
            }
            if (next[eu] >= 0) {
                b->fallback++;
            }
            next[eu] = ev;
        }
    }
    /* chain into contours */
    int cont[6][12], clen[6], ncont = 0;
    bool seen[12] = { false };
    for (int e = 0; e < 12; e++) {
        if (next[e] < 0 || seen[e]) {
            continue;
        }
        int len = 0, x = e;
        while (x >= 0 && !seen[x] && len < 12) {
            seen[x] = true;
            cont[ncont][len++] = x;
            x = next[x];
        }
        if (x != e) {
            b->fallback++;
        }
        clen[ncont++] = len;
    }
    /* group by the regions each contour separates */
    int key[6];
    for (int k = 0; k < ncont; k++) {
        int e = cont[k][0];
        int a = iso_edge_corner[e][0], c = iso_edge_corner[e][1];
        int in = (cfg >> a & 1) ? a : c, out = (cfg >> a & 1) ? c : a;
        key[k] = iso_uf_find(uf, in) * 8 + iso_uf_find(uf, out);
    }
    bool done[6] = { false };
    for (int k = 0; k < ncont; k++) {
        if (done[k]) {
            continue;
        }
        int mem[6], nm = 0;
        for (int l = k; l < ncont; l++) {
            if (!done[l] && key[l] == key[k]) {
                mem[nm++] = l;
                done[l] = true;
            }
        }
        b->groups++;
        if (nm == 1) {
            iso_disk(b, cont[mem[0]], clen[mem[0]]);
        } else if (nm == 2 &&
                   (iso_tube(b, cont[mem[0]], clen[mem[0]], cont[mem[1]], clen[mem[1]]) ||
                    iso_ring_tube(b, cont[mem[0]], clen[mem[0]], cont[mem[1]], clen[mem[1]]))) {
            b->tubes++;
        } else {
            /* not met for trilinear cells (tests); disks keep it closed */
            b->fallback++;
            for (int l = 0; l < nm; l++) {
                iso_disk(b, cont[mem[l]], clen[mem[l]]);
            }
        }
    }
}

static bool
iso_store(IsoEnt *en, const IsoBuild *b)
{
    IsoTables *t = &iso_tab;
    if (b->ntri > 64 || t->n_tri + b->ntri > ISO_TRI_CAP / 3 ||
        t->n_ext + b->next > ISO_EXT_CAP) {
        return false;
    }
    en->tri = (uint32_t)t->n_tri;
    en->ntri = (uint8_t)b->ntri;
    en->nextra = (uint8_t)b->next;
    en->ext = (uint16_t)t->n_ext;
    en->groups = (uint8_t)b->groups;
    en->tubes = (uint8_t)b->tubes;
    en->fallback = (uint8_t)b->fallback;
    memcpy(t->tri + 3 * t->n_tri, b->tri, 3 * (size_t)b->ntri);
    t->n_tri += b->ntri;
    for (int x = 0; x < b->next; x++) {
        memcpy(t->ext + 12 * (t->n_ext + x), iso_cur_ext[x], 12 * sizeof(float));
    }
    t->n_ext += b->next;
    t->n_fallback += b->fallback;
    t->n_built++;
    return true;
}

static void
iso_build_all(void)
{
    IsoTables *t = &iso_tab;
    t->ent = iso_ent_pool;
    t->imask = iso_imask_pool;
    t->tri = iso_tri_pool;
    t->ext = iso_ext_pool;
    t->ok = true;
    int ne = 0, ni = 0;
    static IsoBuild b;
    for (int cfg = 0; cfg < 256; cfg++) {
        IsoCfg *c = &t->cfg[cfg];
        c->namb = 0;
        for (int f = 0; f < 6; f++) {
            const uint8_t *q = iso_face_corner[f];
            int s0 = cfg >> q[0] & 1, s1 = cfg >> q[1] & 1;
            if (s0 == (cfg >> q[2] & 1) && s1 == (cfg >> q[3] & 1) && s0 != s1) {
                c->face[c->namb++] = (uint8_t)f;
            }
        }
        int nfb = 1 << c->namb;
        c->base = (uint16_t)ne;
        c->ibase = (uint16_t)ni;
        bool any_interior = false;
        if (ni + nfb > ISO_IMASK_CAP || ne + 16 * nfb > ISO_ENT_CAP) {
            t->ok = false;
            return;
        }
        for (int fb = 0; fb < nfb; fb++) {
            int fb6 = 0;
            for (int i = 0; i < c->namb; i++) {
                if (fb >> i & 1) {
                    fb6 |= 1 << c->face[i];
                }
            }
            int m = (cfg == 0 || cfg == 255) ? 0 : iso_relevant(cfg, fb6);
            t->imask[ni + fb] = (uint8_t)m;
            any_interior |= m != 0;
        }
        c->simple = c->namb == 0 && !any_interior;
        int nent = c->simple ? 1 : 16 * nfb;
        for (int k = 0; k < nent; k++) {
            int fb = k >> 4, ib = k & 15;
            int m = t->imask[ni + fb];
            IsoEnt *en = &t->ent[ne + k];
            if ((ib & m) != ib) {
                /* bits that cannot matter: never produced by iso_key */
                *en = t->ent[ne + (fb << 4 | (ib & m))];
                continue;
            }
            int fb6 = 0;
            for (int i = 0; i < c->namb; i++) {
                if (fb >> i & 1) {
                    fb6 |= 1 << c->face[i];
                }
            }
            iso_build_case(&b, cfg, fb6, ib);
            if (!iso_store(en, &b)) {
                t->ok = false;
                return;
            }
        }
        ne += nent;
        ni += nfb;
    }
    t->n_ent = ne;
}

const IsoTables *
iso_tables(void)
{
    pthread_once(&iso_once, iso_build_all);
    return &iso_tab;
}
