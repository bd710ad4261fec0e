#include "roi.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/alloc.h"

/* Most outline samples a B-spline ROI may have (memory and time bound). */
#define ROI_OUTLINE_MAX (1 << 22)

static const char *const roi_kind_names[ROI_KIND_COUNT] = {
    "rectangle", "polygon", "circle", "b-spline",
};

const char *
roi_kind_name(RoiKind k)
{
    return k < ROI_KIND_COUNT ? roi_kind_names[k] : "?";
}

void
roi_free(Roi *r)
{
    if (r) {
        alloc_free(r->poly);
        bspline_free(r->spline);
        alloc_free(r);
    }
}

static int
roi_poly_init(Roi *r, const double *v, int n, Err *e)
{
    BSpline *s;
    int rc;
    if (r->kind == ROI_POLY) {
        r->poly = alloc_array((size_t)(n > 0 ? n : 1), 2 * sizeof(double), "polygon", e);
        if (!r->poly) {
            return ERR_NOMEM;
        }
        return bspline_points_clean(r->poly, &r->n_poly, v, n, "a polygon", e);
    }
    if ((rc = bspline_fit(&s, v, n, e)) != ERR_OK) {
        return rc;
    }
    r->spline = s;
    int per = bspline_samples_for_step(s, 0.25);
    if ((long)per * s->n > ROI_OUTLINE_MAX) {
        per = ROI_OUTLINE_MAX / s->n;
        per = per < 1 ? 1 : per;
    }
    if (bspline_sample(s, per, &r->poly, &r->n_poly, e)) {
        return ERR_NOMEM;
    }
    int ea, eb;
    if (bspline_poly_self_intersects(r->poly, r->n_poly, &ea, &eb)) {
        return err_set(e, ERR_RANGE, "the b-spline through the points crosses itself (between "
                       "points %d-%d and %d-%d); an roi needs a simple closed curve: give the "
                       "points in order around the region", ea / per + 1,
                       (ea / per + 1) % s->n + 1, eb / per + 1, (eb / per + 1) % s->n + 1);
    }
    return ERR_OK;
}

int
roi_new(Roi **out, RoiKind kind, const double *v, int n, Err *e)
{
    *out = NULL;
    if (kind >= ROI_KIND_COUNT) {
        return err_set(e, ERR_RANGE, "unknown roi kind %d", (int)kind);
    }
    int nv = kind == ROI_RECT ? 4 : (kind == ROI_CIRCLE ? 3 : 2 * n);
    if ((kind == ROI_POLY || kind == ROI_BSPLINE) && (n < 0 || n > ROI_MAX_POINTS)) {
        return err_set(e, ERR_RANGE, "a %s takes 3 to %d points, got %d", roi_kind_name(kind),
                       ROI_MAX_POINTS, n);
    }
    for (int i = 0; i < nv; i++) {
        if (!isfinite(v[i])) {
            return err_set(e, ERR_RANGE, "the %s's coordinate %d is not a finite number",
                           roi_kind_name(kind), i + 1);
        }
    }
    Roi *r = alloc_zero(1, sizeof *r, "roi", e);
    if (!r) {
        return ERR_NOMEM;
    }
    r->kind = kind;
    if (kind == ROI_RECT) {
        r->v[0] = fmin(v[0], v[2]);
        r->v[1] = fmin(v[1], v[3]);
        r->v[2] = fmax(v[0], v[2]);
        r->v[3] = fmax(v[1], v[3]);
    } else if (kind == ROI_CIRCLE) {
        if (!(v[2] > 0)) {
            alloc_free(r);
            return err_set(e, ERR_RANGE, "the circle's radius must be > 0, not %g", v[2]);
        }
        memcpy(r->v, v, 3 * sizeof(double));
    } else {
        int rc = roi_poly_init(r, v, n, e);
        if (rc) {
            roi_free(r);
            return rc;
        }
    }
    *out = r;
    return ERR_OK;
}

/* Reads numbers separated by ',' (and ';' between points) into a fresh array. */
static int
roi_numbers(double **out, int *count, const char *spec, const char *what, Err *e)
{
    *out = NULL;
    *count = 0;
    size_t len = strlen(spec), cap = 1;
    for (size_t i = 0; i < len; i++) {
        cap += spec[i] == ',' || spec[i] == ';';
    }
    if (cap > 2 * (size_t)ROI_MAX_POINTS + 4) {
        return err_set(e, ERR_RANGE, "%s: more than %d points", what, ROI_MAX_POINTS);
    }
    double *v = alloc_array(cap, sizeof *v, "roi numbers", e);
    if (!v) {
        return ERR_NOMEM;
    }
    const char *p = spec;
    int k = 0;
    for (;;) {
        while (*p == ' ') {
            p++;
        }
        char *end;
        errno = 0;
        double x = strtod(p, &end);
        if (end == p || errno == ERANGE || !isfinite(x)) {
            alloc_free(v);
            return err_set(e, ERR_USAGE, "%s: expected a number at character %d of '%s'", what,
                           (int)(p - spec) + 1, spec);
        }
        v[k++] = x;
        p = end;
        while (*p == ' ') {
            p++;
        }
        if (*p == '\0') {
            break;
        }
        if ((*p != ',' && *p != ';') || (size_t)k >= cap) {
            alloc_free(v);
            return err_set(e, ERR_USAGE, "%s: expected ',' or ';' at character %d of '%s'", what,
                           (int)(p - spec) + 1, spec);
        }
        /* ';' must end a point: an even count so far */
        if (*p == ';' && k % 2 != 0) {
            alloc_free(v);
            return err_set(e, ERR_USAGE, "%s: a point is X,Y; found ';' after %d number(s) at "
                           "character %d of '%s'", what, k, (int)(p - spec) + 1, spec);
        }
        p++;
    }
    *out = v;
    *count = k;
    return ERR_OK;
}

int
roi_parse(Roi **out, RoiKind kind, const char *spec, Err *e)
{
    *out = NULL;
    const char *what = kind == ROI_RECT ? "--rect" : kind == ROI_CIRCLE ? "--circle"
                     : kind == ROI_POLY ? "--poly" : "--bspline";
    double *v;
    int k;
    int rc = roi_numbers(&v, &k, spec ? spec : "", what, e);
    if (rc) {
        return rc;
    }
    if (kind == ROI_RECT && k != 4) {
        rc = err_set(e, ERR_USAGE, "--rect takes X0,Y0,X1,Y1 (4 numbers), got %d", k);
    } else if (kind == ROI_CIRCLE && k != 3) {
        rc = err_set(e, ERR_USAGE, "--circle takes X,Y,R (3 numbers), got %d", k);
    } else if ((kind == ROI_POLY || kind == ROI_BSPLINE) && k % 2) {
        rc = err_set(e, ERR_USAGE, "%s takes points X,Y;X,Y;...: %d numbers is not whole "
                     "points", what, k);
    } else {
        rc = roi_new(out, kind, v, k / 2, e);
    }
    alloc_free(v);
    return rc;
}

bool
roi_self_intersects(const Roi *r)
{
    return r->kind == ROI_POLY && bspline_poly_self_intersects(r->poly, r->n_poly, NULL, NULL);
}

static int
roi_dcmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Even-odd fill of the pixel centres (x, y integer) with the top-left rule. */
static int
roi_fill_poly(uint8_t *m, const double *xy, int n, int w, int h, Err *e)
{
    double *cr = alloc_array((size_t)n, sizeof *cr, "polygon crossings", e);
    if (!cr) {
        return ERR_NOMEM;
    }
    double ylo = INFINITY, yhi = -INFINITY;
    for (int k = 0; k < n; k++) {
        ylo = fmin(ylo, xy[2 * k + 1]);
        yhi = fmax(yhi, xy[2 * k + 1]);
    }
    int j0 = (int)fmax(0.0, ceil(ylo)), j1 = (int)fmin(h - 1.0, floor(yhi));
    for (int j = j0; j <= j1; j++) {
        int nc = 0;
        for (int k = 0; k < n; k++) {
            const double *a = xy + 2 * k, *b = xy + 2 * ((k + 1) % n);
            double ya = a[1], yb = b[1];
            /* half-open in y: the top end counts, the bottom does not */
            if ((ya <= j && j < yb) || (yb <= j && j < ya)) {
                cr[nc++] = a[0] + (j - ya) * (b[0] - a[0]) / (yb - ya);
            }
        }
        if (nc > 1) {
            qsort(cr, (size_t)nc, sizeof *cr, roi_dcmp);
        }
        uint8_t *row = m + (size_t)j * (size_t)w;
        for (int k = 0; k + 1 < nc; k += 2) {
            /* centres with xa <= x < xb */
            double xa = ceil(cr[k]), xb = ceil(cr[k + 1]) - 1;
            if (xa < 0) {
                xa = 0;
            }
            if (xb > w - 1) {
                xb = w - 1;
            }
            for (int i = (int)xa; i <= (int)xb; i++) {
                row[i] ^= 1; /* overlapping spans cannot occur, xor keeps even-odd anyway */
            }
        }
    }
    alloc_free(cr);
    return ERR_OK;
}

int
roi_mask(uint8_t **mask, size_t *count, const Roi *r, int w, int h, Err *e)
{
    *mask = NULL;
    *count = 0;
    uint8_t *m = alloc_zero((size_t)w * (size_t)h, 1, "roi mask", e);
    if (!m) {
        return ERR_NOMEM;
    }
    if (r->kind == ROI_RECT) {
        double x0 = fmax(0.0, ceil(r->v[0])), x1 = fmin(w - 1.0, floor(r->v[2]));
        double y0 = fmax(0.0, ceil(r->v[1])), y1 = fmin(h - 1.0, floor(r->v[3]));
        for (int j = (int)y0; x0 <= x1 && j <= (int)y1 && y0 <= y1; j++) {
            memset(m + (size_t)j * (size_t)w + (size_t)x0, 1, (size_t)(x1 - x0) + 1);
        }
    } else if (r->kind == ROI_CIRCLE) {
        double cx = r->v[0], cy = r->v[1], rr = r->v[2] * r->v[2];
        double y0 = fmax(0.0, floor(cy - r->v[2])), y1 = fmin(h - 1.0, ceil(cy + r->v[2]));
        double x0 = fmax(0.0, floor(cx - r->v[2])), x1 = fmin(w - 1.0, ceil(cx + r->v[2]));
        for (int j = (int)y0; j <= (int)y1 && y0 <= y1; j++) {
            for (int i = (int)x0; i <= (int)x1 && x0 <= x1; i++) {
                double dx = i - cx, dy = j - cy;
                if (dx * dx + dy * dy <= rr) {
                    m[(size_t)j * (size_t)w + (size_t)i] = 1;
                }
            }
        }
    } else if (roi_fill_poly(m, r->poly, r->n_poly, w, h, e)) {
        alloc_free(m);
        return ERR_NOMEM;
    }
    size_t c = 0;
    for (size_t i = 0; i < (size_t)w * (size_t)h; i++) {
        c += m[i];
    }
    *mask = m;
    *count = c;
    return ERR_OK;
}

int
roi_apply(Img **out, const Img *in, const Roi *r, bool outside, bool crop, int box[4],
          size_t *count, Err *e)
{
    *out = NULL;
    uint8_t *m;
    size_t cnt;
    int rc = roi_mask(&m, &cnt, r, in->w, in->h, e);
    if (rc) {
        return rc;
    }
    if (cnt == 0) {
        alloc_free(m);
        return err_set(e, ERR_RANGE, "no pixel centre of the %dx%d image lies inside the %s "
                       "(coordinates are pixels: x 0..%d, y 0..%d)", in->w, in->h,
                       roi_kind_name(r->kind), in->w - 1, in->h - 1);
    }
    int bx0 = in->w, by0 = in->h, bx1 = -1, by1 = -1;
    for (int j = 0; j < in->h; j++) {
        const uint8_t *row = m + (size_t)j * (size_t)in->w;
        for (int i = 0; i < in->w; i++) {
            if (row[i]) {
                bx0 = i < bx0 ? i : bx0;
                bx1 = i > bx1 ? i : bx1;
                by0 = j < by0 ? j : by0;
                by1 = j > by1 ? j : by1;
            }
        }
    }
    int ox = crop ? bx0 : 0, oy = crop ? by0 : 0;
    int ow = crop ? bx1 - bx0 + 1 : in->w, oh = crop ? by1 - by0 + 1 : in->h;
    Img *o = img_new(ow, oh, in->nc, e);
    if (!o) {
        alloc_free(m);
        return ERR_NOMEM;
    }
    float *data = o->data;
    *o = *in;
    o->data = data;
    o->w = ow;
    o->h = oh;
    for (int k = 0; k < 3; k++) {
        o->org[k] = in->org[k] + ox * in->ux[k] + oy * in->uy[k];
    }
    int nc = in->nc;
    for (int j = 0; j < oh; j++) {
        for (int i = 0; i < ow; i++) {
            int x = i + ox, y = j + oy;
            bool keep = m[(size_t)y * (size_t)in->w + (size_t)x] != outside;
            const float *s = in->data + ((size_t)y * (size_t)in->w + (size_t)x) * (size_t)nc;
            float *d = img_px(o, i, j);
            for (int c = 0; c < nc; c++) {
                d[c] = keep ? s[c] : NAN;
            }
        }
    }
    alloc_free(m);
    if (box) {
        box[0] = bx0;
        box[1] = by0;
        box[2] = bx1;
        box[3] = by1;
    }
    if (count) {
        *count = cnt;
    }
    *out = o;
    return ERR_OK;
}
