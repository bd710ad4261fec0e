/* vren_acc.c - the step size from an accuracy target (see vren_acc.h). */
#include "vren_acc.h"

#include <math.h>
#include <string.h>

#include "../core/pix.h"

double
vren_rmse(const Img *a, const Img *b, const Tf *tf)
{
    if (!a || !b || a->w != b->w || a->h != b->h || a->nc != b->nc) {
        return NAN;
    }
    /* the levels the PNG shows (pix_map): mip through the window, a missed
     * ray (NaN) as 0 */
    double lo = 0, scale = 1;
    if (tf->mode == TF_MIP) {
        lo = tf->lo;
        scale = 255.0 / (tf->hi - tf->lo);
    }
    size_t n = (size_t)a->w * (size_t)a->h * (size_t)a->nc;
    double s = 0;
    for (size_t i = 0; i < n; i++) {
        double d = (double)pix_map(a->data[i], lo, scale) -
                   (double)pix_map(b->data[i], lo, scale);
        s += d * d;
    }
    return n ? sqrt(s / (double)n) : 0;
}

int
vren_step_for_error(VrenAcc *out, Vol *v, const VrenOpts *o, double target, Progress *pg,
                    Err *e)
{
    memset(out, 0, sizeof *out);
    if (!(target > 0) || !isfinite(target)) {
        return err_set(e, ERR_RANGE, "error target %g: want an RMSE > 0 (8-bit levels)",
                       target);
    }
    VrenOpts q = *o;
    int side = o->view.w > o->view.h ? o->view.w : o->view.h;
    int k = side / 128;
    q.preview = k < 1 ? 1 : (k > 64 ? 64 : k);
    out->rays_k = q.preview;
    double h = vren_min_spacing(v);
    q.step = out->ref_step = h / 16;
    Img *ref = NULL;
    int rc = vren_render(&ref, NULL, v, &q, pg, e);
    if (rc) {
        return rc;
    }
    for (int j = -4; j <= 6; j++) {
        q.step = h * pow(2.0, -j / 2.0);
        Img *im = NULL;
        if ((rc = vren_render(&im, NULL, v, &q, pg, e))) {
            img_free(ref);
            return rc;
        }
        double r = vren_rmse(im, ref, &o->tf);
        img_free(im);
        out->steps[out->n] = q.step;
        out->errs[out->n] = r;
        out->n++;
        out->step = q.step;
        out->rmse = r;
        if (r <= target) {
            out->met = true;
            break;
        }
    }
    img_free(ref);
    return ERR_OK;
}
