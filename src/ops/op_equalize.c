/* op_equalize.c - `equalize`: histogram equalisation of an image or of an
 * intensity range of it. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../alg/histeq.h"
#include "../core/text.h"
#include "op.h"

#define STR_(x) #x
#define STR(x) STR_(x)
#define EQ_LIMIT 1e30 /* any value a float image may hold */

static const OpField fields[] = {
    /* TEXT, not RANGE: LO == HI is allowed here (nothing to spread: a copy),
     * which the RANGE kind refuses; run() checks it instead */
    { .name = "range", .kind = OPF_TEXT, .rule = "the image's min .. max",
      .help = "the intensities LO:HI to equalise (LO <= HI, each within -1e30 .. 1e30)" },
};

static bool
num(const char *s, size_t len, double *x)
{
    char buf[64], *end;
    if (len == 0 || len >= sizeof buf) {
        return false;
    }
    memcpy(buf, s, len);
    buf[len] = '\0';
    errno = 0;
    *x = strtod(buf, &end);
    return *end == '\0' && errno != ERANGE && isfinite(*x);
}

/* "LO:HI" with LO <= HI, both within EQ_LIMIT; ERR_USAGE naming --range. */
static int
parse_range(const char *s, double *lo, double *hi, Err *e)
{
    const char *c = s[0] ? strchr(s + 1, ':') : NULL; /* "-5:3": the sign is not the colon */
    if (!c || !num(s, (size_t)(c - s), lo) || !num(c + 1, strlen(c + 1), hi)) {
        return err_set(e, ERR_USAGE, "equalize: --range '%s' is not LO:HI", s);
    }
    if (*lo > *hi) {
        return err_set(e, ERR_USAGE, "equalize: --range '%s' has LO > HI", s);
    }
    if (fabs(*lo) > EQ_LIMIT || fabs(*hi) > EQ_LIMIT) {
        return err_set(e, ERR_USAGE, "equalize: --range '%s' is out of range: %g .. %g", s,
                       -EQ_LIMIT, EQ_LIMIT);
    }
    return ERR_OK;
}

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    (void)pg;
    const char *rs = op_str(a, "range");
    double lo, hi;
    Img *out = NULL;
    int rc;
    if (rs) {
        if ((rc = parse_range(rs, &lo, &hi, e)) != ERR_OK) {
            return rc;
        }
        rc = histeq_range(&out, in->img, lo, hi, e);
    } else {
        img_range(in->img, &lo, &hi);
        rc = histeq_img(&out, in->img, e);
    }
    if (rc) {
        return rc;
    }
    lo = isfinite(lo) ? lo : 0; /* an image with no finite pixel */
    hi = isfinite(hi) ? hi : 0;
    res->kind = OPR_IMAGE;
    res->img = out;
    /* the display window: the equalised range, so the spread is what is seen */
    res->window[0] = lo;
    res->window[1] = hi > lo ? hi : lo + 1;
    snprintf(res->title, sizeof res->title, "equalize");
    op_measure(res, "bins", HISTEQ_BINS, NULL);
    return text_catf(&res->json, e, "\"range\": [%.9g, %.9g]", lo, hi);
}

OP_DECLARE(equalize) = {
    .name = "equalize",
    .summary = "histogram equalisation of a 2-D image or of an intensity range",
    .usage = "IN",
    .details = "The pixels inside the range are spread over that same range through their\n"
               "cumulative histogram (" STR(HISTEQ_BINS) " bins); pixels outside it, NaN and\n"
               "Inf are kept as they are.  A constant image or a range holding no pixel comes\n"
               "back unchanged.  The display window is the range.",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_IMAGE,
    .res = OPR_IMAGE,
    .flags = OP_OUT | OP_OUT_REQ | OP_WINDOW | OP_REPEAT | OP_LABELS,
    .run = run,
    .min_pos = 1,
    .max_pos = 1,
};
