#include "phantom.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char *const phantom_names[PHANTOM_COUNT] = {
    "sphere", "torus", "shepp-logan", "ramp",
};

/* 3-D Shepp-Logan: intensity, semi-axes (a, b, c), centre (x, y, z) in
 * units of the half-width, rotation about z in degrees (Kak & Slaney's
 * geometry with Toft's "modified" intensities for visible contrast). */
static const double phantom_sl[10][8] = {
    { 1.0, 0.6900, 0.920, 0.810, 0.00, 0.0000, 0.00, 0 },
    { -0.8, 0.6624, 0.874, 0.780, 0.00, -0.0184, 0.00, 0 },
    { -0.2, 0.1100, 0.310, 0.220, 0.22, 0.0000, 0.00, -18 },
    { -0.2, 0.1600, 0.410, 0.280, -0.22, 0.0000, 0.00, 18 },
    { 0.1, 0.2100, 0.250, 0.410, 0.00, 0.3500, -0.15, 0 },
    { 0.1, 0.0460, 0.046, 0.050, 0.00, 0.1000, 0.25, 0 },
    { 0.1, 0.0460, 0.046, 0.050, 0.00, -0.1000, 0.25, 0 },
    { 0.1, 0.0460, 0.023, 0.050, -0.08, -0.6050, 0.00, 0 },
    { 0.1, 0.0230, 0.023, 0.020, 0.00, -0.6060, 0.00, 0 },
    { 0.1, 0.0230, 0.046, 0.020, 0.06, -0.6050, 0.00, 0 },
};

const char *
phantom_name(PhantomKind k)
{
    return (k >= 0 && k < PHANTOM_COUNT) ? phantom_names[k] : "unknown";
}

PhantomKind
phantom_from_name(const char *name)
{
    for (int k = 0; k < PHANTOM_COUNT; k++) {
        if (name && strcmp(name, phantom_names[k]) == 0) {
            return (PhantomKind)k;
        }
    }
    return PHANTOM_COUNT;
}

double
phantom_eval(PhantomKind k, int n, double s, const double p[3])
{
    double half = 0.5 * n * s;
    switch (k) {
    case PHANTOM_SPHERE:
        return 0.35 * n * s - sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    case PHANTOM_TORUS: {
        double R = 0.28 * n * s, r = 0.1 * n * s;
        double q = sqrt(p[0] * p[0] + p[1] * p[1]) - R;
        return r - sqrt(q * q + p[2] * p[2]);
    }
    case PHANTOM_SHEPP_LOGAN: {
        double x = p[0] / half, y = p[1] / half, z = p[2] / half, v = 0.0;
        for (int i = 0; i < 10; i++) {
            const double *el = phantom_sl[i];
            double th = el[7] * M_PI / 180.0, c = cos(th), sn = sin(th);
            double dx = x - el[4], dy = y - el[5], dz = z - el[6];
            double u = c * dx + sn * dy, w = -sn * dx + c * dy;
            double q = (u * u) / (el[1] * el[1]) + (w * w) / (el[2] * el[2])
                     + (dz * dz) / (el[3] * el[3]);
            if (q <= 1.0) {
                v += el[0];
            }
        }
        return v;
    }
    case PHANTOM_RAMP:
        return p[0] + 2.0 * p[1] + 3.0 * p[2];
    default:
        return NAN;
    }
}

int
phantom_make(Vol **out, PhantomKind k, int n, double s, PhantomInfo *info, Err *e)
{
    *out = NULL;
    if (k < 0 || k >= PHANTOM_COUNT) {
        return err_set(e, ERR_USAGE, "unknown phantom (sphere, torus, shepp-logan, ramp)");
    }
    if (n < 2 || n > 1024) {
        return err_set(e, ERR_RANGE, "phantom size %d is out of range (2..1024)", n);
    }
    if (!(s > 0) || !isfinite(s)) {
        return err_set(e, ERR_RANGE, "phantom spacing must be a positive number of mm");
    }
    size_t d[3] = { (size_t)n, (size_t)n, (size_t)n };
    Vol *v = vol_new(VOL_F32, d, phantom_name(k), e);
    if (!v) {
        return ERR_NOMEM;
    }
    Mat4 m;
    mat4_identity(&m);
    double c = 0.5 * (n - 1) * s;
    for (int i = 0; i < 3; i++) {
        m.m[i][i] = s;
        m.m[i][3] = -c;
    }
    vol_geometry_set(v, &m, VOL_XFORM_NONE);
    float *f = v->data;
    for (int z = 0; z < n; z++) {
        for (int y = 0; y < n; y++) {
            for (int x = 0; x < n; x++) {
                double p[3] = { x * s - c, y * s - c, z * s - c };
                *f++ = (float)phantom_eval(k, n, s, p);
            }
        }
    }
    snprintf(v->descrip, sizeof v->descrip, "anamica phantom %s n=%d spacing=%g", phantom_name(k),
             n, s);
    snprintf(v->format, sizeof v->format, "phantom");
    if (info) {
        memset(info, 0, sizeof *info);
        if (k == PHANTOM_SPHERE) {
            double R = 0.35 * n * s;
            info->radius_mm[0] = R;
            info->area_mm2 = 4.0 * M_PI * R * R;
            info->volume_mm3 = 4.0 / 3.0 * M_PI * R * R * R;
        } else if (k == PHANTOM_TORUS) {
            double R = 0.28 * n * s, r = 0.1 * n * s;
            info->radius_mm[0] = R;
            info->radius_mm[1] = r;
            info->area_mm2 = 4.0 * M_PI * M_PI * R * r;
            info->volume_mm3 = 2.0 * M_PI * M_PI * R * r * r;
        }
    }
    *out = v;
    return ERR_OK;
}
