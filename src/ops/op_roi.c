/* op_roi.c - `roi`: keep the pixels inside (or outside) a region of interest.
 *
 * One spelling for the viewer and the command line: --region SHAPE:NUMBERS
 * (the ROI kind: what the viewer fills from the points placed and what the
 * journal writes).  Today's --rect, --poly, --circle and --bspline stay as
 * command-line spellings of the same region; exactly one of the five is
 * given. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../alg/pctl.h"
#include "../alg/roi.h"
#include "../core/text.h"
#include "op.h"

/* The option of each RoiKind (ROI_RECT, ROI_POLY, ROI_CIRCLE, ROI_BSPLINE),
 * also the SHAPE prefix of --region. */
static const char *const kind_opt[ROI_KIND_COUNT] = { "rect", "poly", "circle", "bspline" };

static const OpField fields[] = {
    { .name = "region", .kind = OPF_ROI, .pick = OPP_PICKS_PX,
      .rule = "one of --region, --rect, --poly, --circle, --bspline",
      .help = "the region in pixels (x right, y down, 0,0 the centre of the top-left pixel): "
              "rect:X0,Y0,X1,Y1, circle:X,Y,R, poly:X,Y,X,Y,... or bspline:X,Y,X,Y,..." },
    { .name = "shape", .kind = OPF_CHOICE, .choices = "rect|circle|poly|bspline", .def = "rect",
      .help = "the kind of region the viewer draws from the points placed; given with "
              "--region, the two must agree" },
    { .name = "rect", .kind = OPF_TEXT, .flags = OPF_CLI,
      .help = "X0,Y0,X1,Y1: the pixels with X0 <= x <= X1 and Y0 <= y <= Y1" },
    { .name = "poly", .kind = OPF_TEXT, .flags = OPF_CLI,
      .help = "'X,Y;X,Y;...': inside the polygon by the even-odd rule (may cross itself)" },
    { .name = "circle", .kind = OPF_TEXT, .flags = OPF_CLI,
      .help = "X,Y,R: the pixels within R of X,Y" },
    { .name = "bspline", .kind = OPF_TEXT, .flags = OPF_CLI,
      .help = "'X,Y;X,Y;...': inside the closed cubic B-spline through the points (it must "
              "not cross itself)" },
    { .name = "outside", .kind = OPF_FLAG, .help = "keep the pixels outside the region" },
    { .name = "crop", .kind = OPF_FLAG, .help = "crop to the bounding box of the region's pixels" },
};

/* The ROI the arguments give; ERR_USAGE naming the option. */
static int
roi_of(Roi **roi, RoiKind *kind, const OpArgs *a, Err *e)
{
    const char *given[2] = { NULL, NULL };
    int n_given = 0;
    RoiKind k = ROI_RECT;
    for (int i = 0; i < ROI_KIND_COUNT; i++) {
        if (op_has(a, kind_opt[i])) {
            given[n_given++ < 2 ? n_given - 1 : 1] = kind_opt[i];
            k = (RoiKind)i;
        }
    }
    int nv = 0;
    const double *v = op_vec(a, "region", &nv);
    if (v) {
        given[n_given++ < 2 ? n_given - 1 : 1] = "region";
    }
    if (n_given == 0) {
        return err_set(e, ERR_USAGE, "roi: no ROI given (--region, --rect, --poly, --circle or "
                       "--bspline)");
    }
    if (n_given > 1) {
        return err_set(e, ERR_USAGE, "roi: give one ROI (--%s and --%s both given)", given[0],
                       given[1]);
    }
    if (!v) {
        *kind = k;
        return roi_parse(roi, k, op_str(a, kind_opt[k]), e);
    }
    /* --region: v[0] is the shape (in kind_opt order), then its numbers */
    k = (RoiKind)(int)v[0];
    *kind = k;
    const char *shape = op_str(a, "shape");
    if (op_given(a, "shape") && strcmp(shape, kind_opt[k]) != 0) {
        return err_set(e, ERR_USAGE, "roi: --shape %s but --region is a %s", shape, kind_opt[k]);
    }
    /* the ROI kind checked the count of numbers for the shape */
    int m = nv - 1;
    return roi_new(roi, k, v + 1, m / 2, e);
}

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    (void)pg;
    Roi *roi = NULL;
    RoiKind kind = ROI_RECT;
    int rc = roi_of(&roi, &kind, a, e);
    if (rc) {
        return rc;
    }
    /* the display window of the whole input, so the region looks as it did there */
    double lo, hi;
    if ((rc = pctl_img(in->img, 0.5, 99.5, &lo, &hi, e)) != ERR_OK) {
        roi_free(roi);
        return rc;
    }
    if (isnan(lo)) {
        lo = 0;
        hi = 1;
    } else if (!(hi > lo)) {
        hi = lo + 1.0;
    }
    bool outside = op_flag(a, "outside"), crop = op_flag(a, "crop");
    int box[4];
    size_t count;
    Img *out = NULL;
    if (roi_apply(&out, in->img, roi, outside, crop, box, &count, e)) {
        roi_free(roi);
        return err_wrap(e, "roi");
    }
    bool self = roi_self_intersects(roi);
    roi_free(roi);
    res->kind = OPR_IMAGE;
    res->img = out;
    res->window[0] = lo;
    res->window[1] = hi;
    snprintf(res->title, sizeof res->title, "roi");
    op_measure(res, "pixels", (double)count, NULL);
    return text_catf(&res->json, e, "\"box\": [%d, %d, %d, %d], \"kind\": \"%s\", "
                     "\"outside\": %s, \"crop\": %s, \"self_intersecting\": %s", box[0], box[1],
                     box[2], box[3], roi_kind_name(kind), outside ? "true" : "false",
                     crop ? "true" : "false", self ? "true" : "false");
}

OP_DECLARE(roi) = {
    .name = "roi",
    .summary = "keep the pixels inside (or outside) a rectangle, polygon, circle or B-spline",
    .usage = "IN",
    .details = "The pixels not kept become 'no data' (NaN, drawn in the outside colour).  A\n"
               "pixel is in the region when its centre is.  Quote point lists: ';' separates\n"
               "commands in the shell.  The display window is the input's 0.5 and 99.5\n"
               "percentiles, so the region looks as in the whole image.  doc/calc.md",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_IMAGE,
    .res = OPR_IMAGE,
    .flags = OP_OUT | OP_OUT_REQ | OP_WINDOW | OP_REPEAT | OP_LABELS,
    .run = run,
    .min_pos = 1,
    .max_pos = 1,
};
