#include "probe.h"

#include <math.h>
#include <string.h>

#include "../core/alloc.h"

static bool
probe_has_mm(const Img *im)
{
    return im->spacing[0] > 0 && im->spacing[1] > 0;
}

int
probe_point(ProbePoint *out, const Img *im, int x, int y, Err *e)
{
    memset(out, 0, sizeof *out);
    if (im->nc != 1) {
        return err_set(e, ERR_UNSUPPORTED, "probe: the image has %d channels; probes take grey "
                       "images", im->nc);
    }
    if (x < 0 || y < 0 || x >= im->w || y >= im->h) {
        return err_set(e, ERR_RANGE, "probe: pixel %d,%d is outside the %dx%d image", x, y,
                       im->w, im->h);
    }
    out->value = img_get(im, x, y, 0);
    int xl = x > 0 ? x - 1 : x, xr = x + 1 < im->w ? x + 1 : x;
    int yu = y > 0 ? y - 1 : y, yd = y + 1 < im->h ? y + 1 : y;
    out->mm = probe_has_mm(im);
    double sx = out->mm ? im->spacing[0] : 1.0, sy = out->mm ? im->spacing[1] : 1.0;
    out->gx = xr > xl ? (img_get(im, xr, y, 0) - img_get(im, xl, y, 0)) / ((xr - xl) * sx) : 0;
    out->gy = yd > yu ? (img_get(im, x, yd, 0) - img_get(im, x, yu, 0)) / ((yd - yu) * sy) : 0;
    out->mag = sqrt(out->gx * out->gx + out->gy * out->gy);
    out->angle_deg = atan2(-out->gy, out->gx) * (180.0 / M_PI);
    out->has_pos = im->has_pos;
    for (int i = 0; i < 3; i++) {
        out->ras[i] = im->org[i] + x * im->ux[i] + y * im->uy[i];
    }
    return ERR_OK;
}

double
probe_bilinear(const Img *im, double x, double y)
{
    /* a little slack so that end points computed in floating point still hit */
    const double eps = 1e-9;
    if (!(x >= -eps && y >= -eps && x <= im->w - 1 + eps && y <= im->h - 1 + eps)) {
        return NAN;
    }
    x = x < 0 ? 0 : (x > im->w - 1 ? im->w - 1 : x);
    y = y < 0 ? 0 : (y > im->h - 1 ? im->h - 1 : y);
    int x0 = (int)x, y0 = (int)y;
    int x1 = x0 + 1 < im->w ? x0 + 1 : x0, y1 = y0 + 1 < im->h ? y0 + 1 : y0;
    double tx = x - x0, ty = y - y0;
    double a = img_get(im, x0, y0, 0), b = img_get(im, x1, y0, 0);
    double c = img_get(im, x0, y1, 0), d = img_get(im, x1, y1, 0);
    /* a weight of exactly 0 must not let a NaN neighbour in */
    double top = tx == 0 ? a : (tx == 1 ? b : a + (b - a) * tx);
    double bot = tx == 0 ? c : (tx == 1 ? d : c + (d - c) * tx);
    return ty == 0 ? top : (ty == 1 ? bot : top + (bot - top) * ty);
}

void
probe_profile_free(ProbeProfile *p)
{
    if (p) {
        alloc_free(p->t);
        memset(p, 0, sizeof *p);
    }
}

int
probe_profile(ProbeProfile *out, const Img *im, double x0, double y0, double x1, double y1,
              int n, Err *e)
{
    memset(out, 0, sizeof *out);
    if (im->nc != 1) {
        return err_set(e, ERR_UNSUPPORTED, "profile: the image has %d channels; profiles take "
                       "grey images", im->nc);
    }
    if (!isfinite(x0) || !isfinite(y0) || !isfinite(x1) || !isfinite(y1)
        || fabs(x0) > 1e7 || fabs(y0) > 1e7 || fabs(x1) > 1e7 || fabs(y1) > 1e7) {
        return err_set(e, ERR_RANGE, "profile: end points must be finite pixel coordinates");
    }
    double dxp = x1 - x0, dyp = y1 - y0, lpx = sqrt(dxp * dxp + dyp * dyp);
    if (n == 0) {
        double m = ceil(lpx) + 1;
        n = m < 2 ? 2 : (m > PROBE_SAMPLES_MAX ? PROBE_SAMPLES_MAX : (int)m);
    }
    if (n < 1 || n > PROBE_SAMPLES_MAX || (n == 1 && lpx > 0)) {
        return err_set(e, ERR_RANGE, "profile: %d samples; a line needs 2 .. %d", n,
                       PROBE_SAMPLES_MAX);
    }
    double *buf = alloc_array((size_t)n * 4, sizeof *buf, "profile", e);
    if (!buf) {
        return ERR_NOMEM;
    }
    out->n = n;
    out->t = buf;
    out->x = buf + n;
    out->y = buf + 2 * (size_t)n;
    out->v = buf + 3 * (size_t)n;
    out->mm = probe_has_mm(im);
    double sx = out->mm ? im->spacing[0] : 1, sy = out->mm ? im->spacing[1] : 1;
    out->length = sqrt(dxp * sx * dxp * sx + dyp * sy * dyp * sy);
    for (int i = 0; i < n; i++) {
        double f = n > 1 ? (double)i / (n - 1) : 0;
        out->x[i] = i == n - 1 ? x1 : x0 + f * dxp;
        out->y[i] = i == n - 1 ? y1 : y0 + f * dyp;
        out->t[i] = f * out->length;
        out->v[i] = probe_bilinear(im, out->x[i], out->y[i]);
    }
    return ERR_OK;
}
