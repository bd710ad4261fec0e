#include "orient.h"

#include <math.h>

static const char orient_pos[3] = { 'R', 'A', 'S' };
static const char orient_neg[3] = { 'L', 'P', 'I' };

/* Unit direction cosine of voxel axis c along patient axis w. */
static double
orient_cos(const Mat4 *m, int w, int c)
{
    double n = mat4_col_norm(m, c);
    return n > 0.0 ? m->m[w][c] / n : 0.0;
}

void
orient_axis_map(const Mat4 *m, int axis_of[3], int sign_of[3])
{
    static const int perms[6][3] = {
        { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 }, { 2, 1, 0 },
    };
    int best = 0;
    double best_score = -1.0;
    for (int p = 0; p < 6; p++) {
        double s = 0.0;
        for (int w = 0; w < 3; w++) {
            s += fabs(orient_cos(m, w, perms[p][w]));
        }
        if (s > best_score + 1e-12) {
            best_score = s;
            best = p;
        }
    }
    for (int w = 0; w < 3; w++) {
        axis_of[w] = perms[best][w];
        sign_of[w] = orient_cos(m, w, axis_of[w]) < 0.0 ? -1 : 1;
    }
}

void
orient_codes(const Mat4 *m, char out[4])
{
    int axis_of[3], sign_of[3];
    orient_axis_map(m, axis_of, sign_of);
    for (int w = 0; w < 3; w++) {
        out[axis_of[w]] = sign_of[w] > 0 ? orient_pos[w] : orient_neg[w];
    }
    out[3] = '\0';
}

char
orient_letter(const double d[3])
{
    int w = 0;
    for (int i = 1; i < 3; i++) {
        if (fabs(d[i]) > fabs(d[w])) {
            w = i;
        }
    }
    if (d[w] == 0.0) {
        return '?';
    }
    return d[w] > 0.0 ? orient_pos[w] : orient_neg[w];
}

double
orient_obliquity_deg(const Mat4 *m)
{
    int axis_of[3], sign_of[3];
    orient_axis_map(m, axis_of, sign_of);
    double worst = 0.0;
    for (int w = 0; w < 3; w++) {
        double c = fabs(orient_cos(m, w, axis_of[w]));
        double a = acos(c > 1.0 ? 1.0 : c) * 180.0 / M_PI;
        worst = a > worst ? a : worst;
    }
    return worst;
}
