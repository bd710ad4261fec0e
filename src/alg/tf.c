/* tf.c - transfer functions (see tf.h). */
#include "tf.h"

#include <math.h>
#include <string.h>

const char *const tf_preset_names[] = {"bone", "skin", "vessels", "brain", NULL};

static const float TF_BONE_RGB[3] = {240, 230, 205};
static const float TF_SKIN_RGB[3] = {225, 180, 150};
static const float TF_VESSEL_RGB[3] = {220, 60, 50};
static const float TF_BRAIN_RGB[3] = {230, 200, 190};
static const float TF_WHITE_RGB[3] = {245, 240, 225};

/* MRI brain preset (fractions of vmax; chosen by looking at ch2, doc/vren.md) */
static const double TF_BRAIN_V[4] = { 0.28, 0.35, 0.41, 0.46 };
static const double TF_BRAIN_OP = 0.35;
static const double TF_BRAIN_GREF = 0.04, TF_BRAIN_GMAX = 0.12;

static void
tf_init(Tf *tf, TfMode mode, double lo, double hi)
{
    memset(tf, 0, sizeof *tf);
    tf->mode = mode;
    tf->grad_ref = 1.0;
    tf->lo = lo;
    tf->hi = hi;
}

static void
tf_add(Tf *tf, double value, double width, double opacity, const float rgb[3])
{
    if (tf->n < TF_TISSUES_MAX) {
        TfTissue *t = &tf->t[tf->n++];
        t->value = value;
        t->width = width;
        t->opacity = opacity;
        memcpy(t->rgb, rgb, sizeof t->rgb);
    }
}

void
tf_surface(Tf *tf, double value, double width, double opacity, const float rgb[3])
{
    double span = fabs(value) > 1 ? fabs(value) : 1;
    tf_init(tf, TF_SURFACE, value - span, value + span);
    tf_add(tf, value, width, opacity, rgb);
}

int
tf_preset(Tf *tf, const char *name, bool ct, double vmin, double vmax, Err *e)
{
    double m = (isfinite(vmax) && vmax > 0) ? vmax : 1.0;
    double lo0 = isfinite(vmin) ? vmin : 0.0;
    if (!strcmp(name, "bone")) {
        if (ct) {
            tf_init(tf, TF_SURFACE, -200, 1200);
            tf_add(tf, 300, 1.5, 1.0, TF_BONE_RGB);
        } else {
            /* MRI: the skull is dark; show the bright scalp's inner wall thinly
             * and the brain surface under it */
            tf_init(tf, TF_SURFACE, lo0, m);
            tf_add(tf, 0.35 * m, 1.5, 1.0, TF_BONE_RGB);
        }
    } else if (!strcmp(name, "skin")) {
        if (ct) {
            tf_init(tf, TF_SURFACE, -1000, 400);
            tf_add(tf, -300, 1.5, 1.0, TF_SKIN_RGB);
        } else {
            tf_init(tf, TF_SURFACE, lo0, m);
            tf_add(tf, 0.16 * m, 1.5, 1.0, TF_SKIN_RGB);
        }
    } else if (!strcmp(name, "vessels")) {
        if (ct) {
            tf_init(tf, TF_MIP, 0, 600);
            tf_add(tf, 150, 2.0, 0.0, TF_VESSEL_RGB);
            tf_add(tf, 400, 2.0, 0.6, TF_VESSEL_RGB);
        } else {
            tf_init(tf, TF_MIP, lo0, m);
            tf_add(tf, 0.3 * m, 2.0, 0.0, TF_VESSEL_RGB);
            tf_add(tf, 0.8 * m, 2.0, 0.6, TF_VESSEL_RGB);
        }
        tf->grad_ref = 0.05 * (tf->hi - tf->lo);
    } else if (!strcmp(name, "brain")) {
        if (ct) {
            tf_init(tf, TF_TRANSPARENT, -100, 150);
            tf_add(tf, 0, 1.0, 0.0, TF_BRAIN_RGB);
            tf_add(tf, 25, 1.0, 0.15, TF_BRAIN_RGB);
            tf_add(tf, 40, 1.0, 0.4, TF_WHITE_RGB);
            tf_add(tf, 60, 1.0, 0.0, TF_WHITE_RGB);
            tf->grad_ref = 10;
        } else {
            /* ch2 (T1, max 254): CSF ~30 (0.12 vmax), grey matter ~80 (0.31),
             * white matter ~110 (0.43), scalp fat 130..250 (0.5..1): the
             * grey/white boundary range shows, the scalp range is
             * transparent, and the ceiling on |g| hides the steep air-scalp
             * and scalp-skull edges that cross the boundary range */
            tf_init(tf, TF_TRANSPARENT, lo0, m);
            tf_add(tf, TF_BRAIN_V[0] * m, 1.0, 0.0, TF_BRAIN_RGB);
            tf_add(tf, TF_BRAIN_V[1] * m, 1.0, TF_BRAIN_OP, TF_BRAIN_RGB);
            tf_add(tf, TF_BRAIN_V[2] * m, 1.0, TF_BRAIN_OP, TF_WHITE_RGB);
            tf_add(tf, TF_BRAIN_V[3] * m, 1.0, 0.0, TF_WHITE_RGB);
            tf->grad_ref = TF_BRAIN_GREF * m;
            tf->grad_max = TF_BRAIN_GMAX * m;
        }
    } else {
        return err_set(e, ERR_USAGE, "unknown preset '%s' (bone, skin, vessels, brain)", name);
    }
    return ERR_OK;
}

int
tf_check(const Tf *tf, Err *e)
{
    if (tf->mode < TF_SURFACE || tf->mode > TF_MIP) {
        return err_set(e, ERR_RANGE, "transfer function: unknown mode %d", (int)tf->mode);
    }
    if (!(isfinite(tf->lo) && isfinite(tf->hi) && tf->lo < tf->hi)) {
        return err_set(e, ERR_RANGE, "transfer function: window %g..%g is empty", tf->lo, tf->hi);
    }
    if (tf->mode == TF_MIP) {
        return ERR_OK;
    }
    if (tf->n < 1 || tf->n > TF_TISSUES_MAX) {
        return err_set(e, ERR_RANGE, "transfer function: %d tissues; want 1..%d", tf->n,
                       TF_TISSUES_MAX);
    }
    if (tf->mode == TF_TRANSPARENT && !(tf->grad_ref > 0 && isfinite(tf->grad_ref))) {
        return err_set(e, ERR_RANGE, "transfer function: gradient reference %g must be > 0",
                       tf->grad_ref);
    }
    if (tf->mode == TF_TRANSPARENT && !(tf->grad_max >= 0 && isfinite(tf->grad_max))) {
        return err_set(e, ERR_RANGE, "transfer function: gradient ceiling %g must be >= 0"
                       " (0: none)", tf->grad_max);
    }
    for (int i = 0; i < tf->n; i++) {
        const TfTissue *t = &tf->t[i];
        if (!isfinite(t->value) || !(t->opacity >= 0 && t->opacity <= 1)) {
            return err_set(e, ERR_RANGE, "transfer function: tissue %d has value %g, opacity %g;"
                           " want a finite value and opacity 0..1", i + 1, t->value, t->opacity);
        }
        if (tf->mode == TF_SURFACE && !(t->width > 0 && isfinite(t->width))) {
            return err_set(e, ERR_RANGE, "transfer function: tissue %d has width %g; want > 0",
                           i + 1, t->width);
        }
        if (tf->mode == TF_TRANSPARENT && i > 0 && !(t->value > tf->t[i - 1].value)) {
            return err_set(e, ERR_RANGE, "transfer function: tissue values must increase"
                           " (%g after %g)", t->value, tf->t[i - 1].value);
        }
    }
    return ERR_OK;
}

double
tf_classify(const Tf *tf, double f, double g, float rgb[3])
{
    if (tf->mode == TF_SURFACE) {
        double keep = 1.0, best = 0.0;
        for (int i = 0; i < tf->n; i++) {
            const TfTissue *t = &tf->t[i];
            double d = fabs(t->value - f), a;
            double rg = t->width * g;
            if (rg > 0) {
                a = d <= rg ? t->opacity * (1.0 - d / rg) : 0.0;
            } else {
                a = d == 0 ? t->opacity : 0.0;
            }
            if (a > best) {
                best = a;
                memcpy(rgb, t->rgb, 3 * sizeof *rgb);
            }
            keep *= 1.0 - a;
        }
        return 1.0 - keep;
    }
    if (tf->mode == TF_TRANSPARENT) {
        int n = tf->n;
        if (n < 1 || f < tf->t[0].value || f > tf->t[n - 1].value) {
            return 0.0;
        }
        int i = 0;
        while (i + 1 < n - 1 && f > tf->t[i + 1].value) {
            i++;
        }
        const TfTissue *a = &tf->t[i], *b = &tf->t[i + 1 < n ? i + 1 : i];
        double span = b->value - a->value;
        double u = span > 0 ? (f - a->value) / span : 0.0;
        double op = a->opacity + u * (b->opacity - a->opacity);
        memcpy(rgb, u < 0.5 ? a->rgb : b->rgb, 3 * sizeof *rgb);
        double gw = g / tf->grad_ref;
        op *= gw < 1 ? gw : 1;
        if (tf->grad_max > 0) {
            double hw = 2.0 - 2.0 * g / tf->grad_max;
            op *= hw < 0 ? 0 : (hw > 1 ? 1 : hw);
        }
        return op;
    }
    return 0.0;
}

bool
tf_may_show(const Tf *tf, double vmin, double vmax, double gmax)
{
    if (tf->mode == TF_MIP) {
        return true;
    }
    if (tf->mode == TF_SURFACE) {
        for (int i = 0; i < tf->n; i++) {
            const TfTissue *t = &tf->t[i];
            double r = t->width * gmax;
            if (t->opacity > 0 && t->value >= vmin - r && t->value <= vmax + r) {
                return true;
            }
        }
        return false;
    }
    if (!(gmax > 0)) {
        return false;
    }
    /* transparent: the opacity is non-zero strictly between tissues of which
     * one is opaque, or at an opaque tissue's value */
    for (int i = 0; i < tf->n; i++) {
        const TfTissue *t = &tf->t[i];
        if (t->opacity <= 0) {
            continue;
        }
        double lo = i > 0 ? tf->t[i - 1].value : t->value;
        double hi = i + 1 < tf->n ? tf->t[i + 1].value : t->value;
        if (lo <= vmax && hi >= vmin) {
            return true;
        }
    }
    return false;
}

bool
tf_is_ct(double vmin)
{
    return isfinite(vmin) && vmin < -500;
}

int
tf_from_spec(Tf *tf, const TfSpec *s, double vmin, double vmax, Err *e)
{
    static const float rgb[3] = { 230, 210, 190 };
    double lo = isfinite(vmin) ? vmin : 0, hi = isfinite(vmax) && vmax > lo ? vmax : lo + 1;
    if (s->preset) {
        int rc = tf_preset(tf, s->preset, tf_is_ct(vmin), vmin, vmax, e);
        if (rc) {
            return rc;
        }
        if (s->mode >= 0 && (TfMode)s->mode != tf->mode) {
            tf->mode = (TfMode)s->mode;
            if (tf->mode == TF_SURFACE) {
                int best = 0;
                for (int i = 0; i < tf->n; i++) {
                    best = tf->t[i].opacity > tf->t[best].opacity ? i : best;
                }
                tf->t[0] = tf->t[best];
                tf->t[0].opacity = 1;
                tf->t[0].width = 1.5;
                tf->n = 1;
            }
        }
    } else if (s->mode == TF_SURFACE) {
        tf_surface(tf, s->has_level ? s->level : lo + 0.16 * (hi - lo), s->width > 0 ?
                   s->width : 1.5, 1.0, rgb);
        tf->lo = lo;
        tf->hi = hi;
    } else if (s->mode == TF_TRANSPARENT) {
        tf_preset(tf, "brain", tf_is_ct(vmin), vmin, vmax, e);
    } else if (s->mode == TF_MIP) {
        memset(tf, 0, sizeof *tf);
        tf->mode = TF_MIP;
        tf->grad_ref = 1;
        tf->lo = lo;
        tf->hi = hi;
    } else {
        return err_set(e, ERR_USAGE, "a mode (surface, transparent, mip) or a preset is needed");
    }
    if (s->has_level && tf->mode == TF_SURFACE) {
        tf->t[0].value = s->level;
        tf->t[0].width = s->width > 0 ? s->width : 1.5;
    }
    if (s->has_window) {
        tf->lo = s->lo;
        tf->hi = s->hi;
    }
    return ERR_OK;
}

void
tf_display_window(const Tf *tf, double *lo, double *hi)
{
    *lo = tf->mode == TF_MIP ? tf->lo : 0;
    *hi = tf->mode == TF_MIP ? tf->hi : 255;
}
