#include "mat.h"

#include <math.h>
#include <string.h>

void
mat4_identity(Mat4 *out)
{
    memset(out, 0, sizeof *out);
    for (int i = 0; i < 4; i++) {
        out->m[i][i] = 1.0;
    }
}

void
mat4_mul(Mat4 *out, const Mat4 *a, const Mat4 *b)
{
    Mat4 r;
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++) {
                s += a->m[i][k] * b->m[k][j];
            }
            r.m[i][j] = s;
        }
    }
    *out = r;
}

bool
mat4_invert(Mat4 *out, const Mat4 *a)
{
    /* Gauss-Jordan with partial pivoting on [A | I]. */
    double w[4][8];
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            w[i][j] = a->m[i][j];
            w[i][j + 4] = (i == j) ? 1.0 : 0.0;
        }
    }
    for (int c = 0; c < 4; c++) {
        int piv = c;
        for (int r = c + 1; r < 4; r++) {
            if (fabs(w[r][c]) > fabs(w[piv][c])) {
                piv = r;
            }
        }
        if (fabs(w[piv][c]) < 1e-300) {
            return false;
        }
        if (piv != c) {
            for (int j = 0; j < 8; j++) {
                double t = w[c][j];
                w[c][j] = w[piv][j];
                w[piv][j] = t;
            }
        }
        double d = w[c][c];
        for (int j = 0; j < 8; j++) {
            w[c][j] /= d;
        }
        for (int r = 0; r < 4; r++) {
            if (r != c && w[r][c] != 0.0) {
                double f = w[r][c];
                for (int j = 0; j < 8; j++) {
                    w[r][j] -= f * w[c][j];
                }
            }
        }
    }
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            out->m[i][j] = w[i][j + 4];
        }
    }
    return true;
}

void
mat4_apply(double out[3], const Mat4 *a, const double p[3])
{
    double r[3];
    for (int i = 0; i < 3; i++) {
        r[i] = a->m[i][0] * p[0] + a->m[i][1] * p[1] + a->m[i][2] * p[2] + a->m[i][3];
    }
    memcpy(out, r, sizeof r);
}

void
mat4_apply_dir(double out[3], const Mat4 *a, const double d[3])
{
    double r[3];
    for (int i = 0; i < 3; i++) {
        r[i] = a->m[i][0] * d[0] + a->m[i][1] * d[1] + a->m[i][2] * d[2];
    }
    memcpy(out, r, sizeof r);
}

double
mat4_col_norm(const Mat4 *a, int c)
{
    return sqrt(a->m[0][c] * a->m[0][c] + a->m[1][c] * a->m[1][c] + a->m[2][c] * a->m[2][c]);
}

bool
mat4_is_valid_affine(const Mat4 *a)
{
    for (int i = 0; i < 4; i++) {
        for (int j = 0; j < 4; j++) {
            if (!isfinite(a->m[i][j])) {
                return false;
            }
        }
    }
    const double (*m)[4] = a->m;
    double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
               - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
               + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    return fabs(det) > 1e-12;
}
