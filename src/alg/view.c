#include "view.h"

#include <math.h>

#include "../core/img.h"

void
view_default(View *v)
{
    v->az = 0;
    v->el = 0;
    v->roll = 0;
    v->zoom = 1;
    v->perspective = false;
    v->fov_deg = 30;
    v->w = 512;
    v->h = 512;
    v->center[0] = v->center[1] = v->center[2] = NAN;
}

static double
view_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void
view_cross(double out[3], const double a[3], const double b[3])
{
    double x = a[1] * b[2] - a[2] * b[1];
    double y = a[2] * b[0] - a[0] * b[2];
    double z = a[0] * b[1] - a[1] * b[0];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

static void
view_normalize(double v[3])
{
    double n = sqrt(view_dot(v, v));
    if (n > 0) {
        v[0] /= n;
        v[1] /= n;
        v[2] /= n;
    }
}

int
view_camera(Camera *c, const View *v, const double bbox_min[3], const double bbox_max[3],
            Err *e)
{
    if (v->w < 1 || v->h < 1 || v->w > IMG_DIM_MAX || v->h > IMG_DIM_MAX) {
        return err_set(e, ERR_RANGE, "view size %dx%d: each side must be 1..%d", v->w, v->h,
                       IMG_DIM_MAX);
    }
    if ((long)v->w * (long)v->h > VIEW_PIXELS_MAX) {
        return err_set(e, ERR_RANGE, "view size %dx%d has more than %ld pixels", v->w, v->h,
                       VIEW_PIXELS_MAX);
    }
    if (!(v->zoom > 0) || !(v->zoom <= VIEW_ZOOM_MAX)) {
        return err_set(e, ERR_RANGE, "view zoom %g: must be > 0 and <= %g", v->zoom,
                       VIEW_ZOOM_MAX);
    }
    if (v->perspective && !(v->fov_deg >= 0.1 && v->fov_deg <= 179)) {
        return err_set(e, ERR_RANGE, "view field of view %g degrees: must be 0.1..179",
                       v->fov_deg);
    }
    if (!isfinite(v->az) || !isfinite(v->el) || !isfinite(v->roll)) {
        return err_set(e, ERR_RANGE, "view angles must be finite (az %g, el %g, roll %g)",
                       v->az, v->el, v->roll);
    }
    for (int i = 0; i < 3; i++) {
        if (isinf(v->center[i])) {
            return err_set(e, ERR_RANGE, "view centre must be finite or NaN");
        }
    }
    bool box_ok = true;
    for (int i = 0; i < 3; i++) {
        if (!isfinite(bbox_min[i]) || !isfinite(bbox_max[i]) || bbox_min[i] > bbox_max[i]) {
            box_ok = false;
        }
    }
    double bc[3], radius = 1;
    if (box_ok) {
        double d2 = 0;
        for (int i = 0; i < 3; i++) {
            bc[i] = 0.5 * (bbox_min[i] + bbox_max[i]);
            double hd = 0.5 * (bbox_max[i] - bbox_min[i]);
            d2 += hd * hd;
        }
        radius = sqrt(d2);
        if (!(radius > 0) || !isfinite(radius)) {
            radius = 1;   /* a single point: a 1 mm sphere */
        }
    } else {
        for (int i = 0; i < 3; i++) {
            bc[i] = isnan(v->center[i]) ? 0 : v->center[i];
        }
    }
    c->w = v->w;
    c->h = v->h;
    c->perspective = v->perspective;
    for (int i = 0; i < 3; i++) {
        c->center[i] = isnan(v->center[i]) ? bc[i] : v->center[i];
    }
    c->radius = radius;

    /* The eye direction d (look-at point -> eye): anterior at az 0, el 0,
     * turned right-handed about S by az, lifted toward S by el. */
    const double deg = M_PI / 180.0;
    double ca = cos(v->az * deg), sa = sin(v->az * deg);
    double ce = cos(v->el * deg), se = sin(v->el * deg);
    double d[3] = { -sa * ce, ca * ce, se };
    double r[3] = { -ca, -sa, 0 };   /* screen right; independent of el */
    double u[3];
    view_cross(u, d, r);
    view_normalize(u);
    /* roll: the picture turns counter-clockwise by roll degrees */
    double cr = cos(v->roll * deg), sr = sin(v->roll * deg);
    for (int i = 0; i < 3; i++) {
        c->right[i] = cr * r[i] - sr * u[i];
        c->up[i] = sr * r[i] + cr * u[i];
        c->fwd[i] = -d[i];
    }
    view_normalize(c->right);
    view_normalize(c->up);
    view_normalize(c->fwd);

    double half = 0.5 * (v->w < v->h ? v->w : v->h);
    c->cx = 0.5 * v->w;
    c->cy = 0.5 * v->h;
    /* the farthest box corner from the look-at point bounds the depth range */
    double reach = radius;
    if (box_ok) {
        reach = 0;
        for (int k = 0; k < 8; k++) {
            double p[3], q2 = 0;
            for (int i = 0; i < 3; i++) {
                p[i] = (k >> i & 1) ? bbox_max[i] : bbox_min[i];
                q2 += (p[i] - c->center[i]) * (p[i] - c->center[i]);
            }
            reach = fmax(reach, sqrt(q2));
        }
    }
    if (v->perspective) {
        double hf = 0.5 * v->fov_deg * deg;
        /* the sphere's tangent cone has half-angle hf and its silhouette a
         * radius of f tan(hf) pixels: half the smaller side at zoom 1 */
        c->dist = radius / sin(hf);
        c->scale = v->zoom * half / tan(hf);
        c->znear = fmax(c->dist - reach, 1e-4 * c->dist);
    } else {
        c->dist = reach + 0.01 * radius + 1e-6;
        c->scale = v->zoom * half / radius;
        c->znear = c->dist - reach;
    }
    c->zfar = c->dist + reach;
    for (int i = 0; i < 3; i++) {
        c->eye[i] = c->center[i] - c->dist * c->fwd[i];
    }
    return ERR_OK;
}

void
camera_project(const Camera *c, const double p[3], double out_xyz[3])
{
    double q[3] = { p[0] - c->eye[0], p[1] - c->eye[1], p[2] - c->eye[2] };
    double x = view_dot(q, c->right), y = view_dot(q, c->up), z = view_dot(q, c->fwd);
    double s = c->scale;
    if (c->perspective) {
        if (!(z > 0)) {
            out_xyz[0] = out_xyz[1] = NAN;
            out_xyz[2] = z;
            return;
        }
        s /= z;
    }
    out_xyz[0] = c->cx + s * x;
    out_xyz[1] = c->cy - s * y;
    out_xyz[2] = z;
}

void
camera_ray(const Camera *c, double px, double py, double origin[3], double dir[3])
{
    double sx = (px - c->cx) / c->scale, sy = (c->cy - py) / c->scale;
    if (c->perspective) {
        for (int i = 0; i < 3; i++) {
            origin[i] = c->eye[i];
            dir[i] = c->fwd[i] + sx * c->right[i] + sy * c->up[i];
        }
        view_normalize(dir);
    } else {
        for (int i = 0; i < 3; i++) {
            origin[i] = c->eye[i] + sx * c->right[i] + sy * c->up[i];
            dir[i] = c->fwd[i];
        }
    }
}

void
camera_dir_to_world(const Camera *c, const double cam[3], double world[3])
{
    for (int i = 0; i < 3; i++) {
        world[i] = cam[0] * c->right[i] + cam[1] * c->up[i] - cam[2] * c->fwd[i];
    }
}

void
view_side(int k, double *az, double *el)
{
    static const double side[][2] = {
        { 0, 0 }, { 180, 0 }, { 90, 0 }, { -90, 0 }, { 0, 90 }, { 0, -90 },
    };
    k = k < 0 || k > 5 ? 0 : k;
    *az = side[k][0];
    *el = side[k][1];
}
