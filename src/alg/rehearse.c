/* rehearse.c - surgery rehearsal channels and path profile (see rehearse.h). */
#include "rehearse.h"

#include <math.h>
#include <string.h>

#include "../core/alloc.h"
#include "../core/mat.h"

#define REHEARSE_DEG (180.0 / 3.14159265358979323846)

int
rehearse_plan(RehearsePlan *p, const Vol *v, const double entry[3], const double target[3],
              double rect_w, double rect_h, int steps, Err *e)
{
    memset(p, 0, sizeof *p);
    double len = 0;
    for (int a = 0; a < 3; a++) {
        if (!isfinite(entry[a]) || !isfinite(target[a])) {
            return err_set(e, ERR_RANGE, "rehearsal: entry and target must be finite");
        }
        p->entry[a] = entry[a];
        p->target[a] = target[a];
        p->dir[a] = target[a] - entry[a];
        len += p->dir[a] * p->dir[a];
    }
    len = sqrt(len);
    if (!(len > 1e-6)) {
        return err_set(e, ERR_RANGE, "rehearsal: entry and target are the same point");
    }
    if (!isfinite(len)) {
        /* the squares overflowed: no unit direction, no depth per step */
        return err_set(e, ERR_RANGE, "rehearsal: entry and target are too far apart");
    }
    if (!(rect_w > 0 && rect_h > 0 && isfinite(rect_w) && isfinite(rect_h))) {
        return err_set(e, ERR_RANGE, "rehearsal: cut size %g x %g mm; want both > 0", rect_w,
                       rect_h);
    }
    if (steps < 1 || steps > 1000) {
        return err_set(e, ERR_RANGE, "rehearsal: %d steps; want 1..1000", steps);
    }
    Mat4 inv;
    if (!mat4_invert(&inv, &v->ijk_to_ras)) {
        return err_set(e, ERR_RANGE, "rehearsal: the volume's matrix is singular");
    }
    double ijk[3];
    mat4_apply(ijk, &inv, target);
    for (int a = 0; a < 3; a++) {
        if (!(ijk[a] >= -0.5 && ijk[a] <= (double)v->dim[a] - 0.5)) {
            return err_set(e, ERR_RANGE, "rehearsal: target (%g, %g, %g) mm is outside the"
                           " volume", target[0], target[1], target[2]);
        }
    }
    for (int a = 0; a < 3; a++) {
        p->dir[a] /= len;
    }
    p->length = len;
    p->rect_w = rect_w;
    p->rect_h = rect_h;
    p->steps = steps;
    return ERR_OK;
}

double
rehearse_depth(const RehearsePlan *p, int s)
{
    return p->length * (double)s / (double)p->steps;
}

void
rehearse_view(View *v, const RehearsePlan *p)
{
    /* the eye direction (toward the viewer) is -dir: d = (-sin az cos el,
     * cos az cos el, sin el) (view.h) */
    const double *u = p->dir;
    double el = asin(-u[2] < -1 ? -1 : (-u[2] > 1 ? 1 : -u[2]));
    v->el = el * REHEARSE_DEG;
    v->az = (fabs(u[0]) + fabs(u[1]) > 1e-12) ? atan2(u[0], -u[1]) * REHEARSE_DEG : 0.0;
    v->roll = 0;
}

/* Cross-section axes perpendicular to dir. */
static void
rehearse_axes(const RehearsePlan *p, double a[3], double b[3])
{
    const double *u = p->dir;
    double h[3] = { 0, 0, 1 };
    if (fabs(u[2]) > 0.9) {
        h[0] = 0;
        h[1] = 1;
        h[2] = 0;
    }
    /* a = h x u, b = u x a */
    a[0] = h[1] * u[2] - h[2] * u[1];
    a[1] = h[2] * u[0] - h[0] * u[2];
    a[2] = h[0] * u[1] - h[1] * u[0];
    double l = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    for (int k = 0; k < 3; k++) {
        a[k] /= l;
    }
    b[0] = u[1] * a[2] - u[2] * a[1];
    b[1] = u[2] * a[0] - u[0] * a[2];
    b[2] = u[0] * a[1] - u[1] * a[0];
}

int
rehearse_cut(VrenCut *c, const RehearsePlan *p, int s, Err *e)
{
    double a[3], b[3];
    rehearse_axes(p, a, b);
    /* from far outside (back by 10 m) to the step's depth */
    double back = 1e4, depth = rehearse_depth(p, s);
    double half_len = 0.5 * (depth + back);
    double mid = 0.5 * (depth - back);
    double centre[3], axes[3][3];
    for (int k = 0; k < 3; k++) {
        centre[k] = p->entry[k] + mid * p->dir[k];
        axes[0][k] = a[k];
        axes[1][k] = b[k];
        axes[2][k] = p->dir[k];
    }
    double half[3] = { 0.5 * p->rect_w, 0.5 * p->rect_h, half_len };
    return vren_cut_box(c, centre, (const double(*)[3])axes, half, e);
}

int
rehearse_profile(double **dist, double **val, int *n, Vol *v, const RehearsePlan *p,
                 double step_mm, Err *e)
{
    *dist = NULL;
    *val = NULL;
    *n = 0;
    if (!(step_mm > 0) || p->length / step_mm > 1e7) {
        return err_set(e, ERR_RANGE, "rehearsal: profile step %g mm is out of range", step_mm);
    }
    const float *vals = vol_values(v, e);
    if (!vals) {
        return e->code ? e->code : ERR_NOMEM;
    }
    Mat4 inv;
    if (!mat4_invert(&inv, &v->ijk_to_ras)) {
        return err_set(e, ERR_RANGE, "rehearsal: the volume's matrix is singular");
    }
    int m = (int)floor(p->length / step_mm + 1e-9) + 1;
    double *d = alloc_array((size_t)m, sizeof *d, "rehearsal profile", e);
    double *f = alloc_array((size_t)m, sizeof *f, "rehearsal profile", e);
    if (!d || !f) {
        alloc_free(d);
        alloc_free(f);
        return ERR_NOMEM;
    }
    for (int i = 0; i < m; i++) {
        double t = i * step_mm, q[3], ijk[3];
        for (int k = 0; k < 3; k++) {
            q[k] = p->entry[k] + t * p->dir[k];
        }
        mat4_apply(ijk, &inv, q);
        bool in = true;
        for (int k = 0; k < 3; k++) {
            in = in && ijk[k] >= -0.5 && ijk[k] <= (double)v->dim[k] - 0.5;
        }
        d[i] = t;
        f[i] = in ? vren_value_at(v, vals, ijk) : NAN;
    }
    *dist = d;
    *val = f;
    *n = m;
    return ERR_OK;
}
