#include "iwin.h"

#include <math.h>
#include <string.h>

int
iwin_apply(Img **out, const Img *in, double lo, double hi, bool outside, size_t *kept,
           Err *e)
{
    *out = NULL;
    if (!isfinite(lo) || !isfinite(hi)) {
        return err_set(e, ERR_RANGE, "window bounds must be finite numbers, not %g:%g", lo, hi);
    }
    if (!(lo < hi)) {
        return err_set(e, ERR_RANGE, "window %g:%g is empty: lo must be below hi", lo, hi);
    }
    size_t n = (size_t)in->w * (size_t)in->h * (size_t)in->nc, cnt = 0;
    const float *s = in->data;
    double a = INFINITY, b = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        double v = s[i];
        bool in_win = v >= lo && v <= hi;
        if (isfinite(v) && in_win != outside) {
            cnt++;
            a = v < a ? v : a;
            b = v > b ? v : b;
        }
    }
    if (cnt == 0) {
        double ra, rb;
        img_range(in, &ra, &rb);
        return err_set(e, ERR_RANGE, "no pixel lies %s the window %g:%g (the image's values "
                       "span %g:%g)", outside ? "outside" : "inside", lo, hi, ra, rb);
    }
    Img *o = img_dup(in, e);
    if (!o) {
        return ERR_NOMEM;
    }
    /* outside: the kept values' own range; inside: the window */
    double base = outside ? a : lo, span = outside ? b - a : hi - lo;
    double scale = span > 0 ? 255.0 / span : 0.0;
    float *d = o->data;
    for (size_t i = 0; i < n; i++) {
        double v = s[i];
        bool in_win = v >= lo && v <= hi;
        if (isfinite(v) && in_win != outside) {
            d[i] = span > 0 ? (float)((v - base) * scale) : 255.0f;
        } else {
            d[i] = NAN;
        }
    }
    if (kept) {
        *kept = cnt;
    }
    *out = o;
    return ERR_OK;
}

bool
iwin_preset(const char *name, double *lo, double *hi)
{
    static const struct {
        const char *name;
        double lo, hi;
    } presets[] = {
        { "bone", -450, 1050 }, { "soft", -160, 240 }, { "brain", 0, 80 }, { "lung", -1350, 150 },
    };
    for (size_t i = 0; i < sizeof presets / sizeof presets[0]; i++) {
        if (strcmp(presets[i].name, name) == 0) {
            *lo = presets[i].lo;
            *hi = presets[i].hi;
            return true;
        }
    }
    return false;
}
