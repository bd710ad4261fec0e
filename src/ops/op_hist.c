/* op_hist.c - `hist`: the histogram of a 2-D image or of a rectangle of it. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../alg/hist.h"
#include "../alg/roi.h"
#include "../core/alloc.h"
#include "../core/text.h"
#include "../show/plot.h"
#include "op.h"

static const OpField fields[] = {
    { .name = "bins", .kind = OPF_INTEGER, .min = 1, .max = HIST_BINS_MAX, .def = "64",
      .help = "number of bins" },
    { .name = "range", .kind = OPF_RANGE, .min = -1e30, .max = 1e30,
      .rule = "min .. max of the pixels", .help = "the binned range LO:HI" },
    { .name = "region", .kind = OPF_ROI, .unit = "pixels", .pick = OPP_PICKS_PX,
      .rule = "the whole image",
      .help = "only the pixels of this region: rect:X0,Y0,X1,Y1, circle:X,Y,R, poly:X,Y,..., "
              "bspline:X,Y,... (the viewer: from the points placed)" },
    /* the spelling before the ROI kind, kept for scripts */
    { .name = "rect", .kind = OPF_TEXT, .unit = "pixels", .flags = OPF_CLI,
      .help = "only the pixels of the rectangle X0,Y0,X1,Y1 (corners included)" },
    { .name = "log", .kind = OPF_FLAG, .help = "logarithmic count axis on the plot" },
    { .name = "plot-size", .kind = OPF_TEXT, .def = "480x320", .flags = OPF_CLI,
      .help = "size WxH in pixels of the plot written with -o" },
};

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    const Img *im = in->img;
    uint8_t *mask = NULL;
    Roi *roi = NULL;
    const char *what = op_has(a, "region") ? "region" : "rect", *spec = op_str(a, what);
    if (op_has(a, "region") && op_has(a, "rect")) {
        return err_set(e, ERR_USAGE, "hist: give one region (--region and --rect both given)");
    }
    if (spec) {
        /* --region: "SHAPE:NUMBERS", the shapes in RoiKind's order */
        int nv;
        const double *v = op_vec(a, "region", &nv);
        RoiKind kind = v ? (RoiKind)(int)v[0] : ROI_RECT;
        size_t cnt;
        int rc = roi_parse(&roi, kind, v ? strchr(spec, ':') + 1 : spec, e);
        if (!rc) {
            rc = roi_mask(&mask, &cnt, roi, im->w, im->h, e);
            roi_free(roi);
        }
        if (!rc && cnt == 0) {
            alloc_free(mask);
            rc = err_set(e, ERR_RANGE, "--%s %s lies outside the %dx%d image", what, spec, im->w,
                         im->h);
        }
        if (rc) {
            return rc;
        }
    }
    double lo = NAN, hi = NAN;
    int nr;
    const double *r = op_vec(a, "range", &nr);
    if (nr == 2) {
        lo = r[0];
        hi = r[1];
    }
    Hist h;
    memset(&h, 0, sizeof h);
    int bins = (int)op_int(a, "bins");
    int rc = hist_img(&h, im, mask, bins, lo, hi, e);
    alloc_free(mask);
    if (rc) {
        return rc;
    }
    res->x = malloc(sizeof(double) * ((size_t)bins + 1));
    res->y = malloc(sizeof(double) * (size_t)bins);
    char extra[96];
    snprintf(extra, sizeof extra, "\"range\": [%.9g, %.9g]", h.lo, h.hi);
    res->json = strdup(extra);
    if (!res->x || !res->y || !res->json) {
        hist_free(&h);
        return err_set(e, ERR_NOMEM, "out of memory");
    }
    for (int i = 0; i <= bins; i++) {
        res->x[i] = hist_bin_edge(&h, i);
    }
    for (int i = 0; i < bins; i++) {
        res->y[i] = (double)h.count[i];
    }
    res->n = bins;
    res->kind = OPR_PLOT;
    /* many bins: an outline reads better than bars a pixel wide */
    res->plot_style = bins <= 128 ? PLOT_BARS : PLOT_STEPS;
    snprintf(res->xlabel, sizeof res->xlabel, "intensity");
    snprintf(res->ylabel, sizeof res->ylabel, "pixels");
    snprintf(res->title, sizeof res->title, "histogram, %llu pixels, mean %.4g",
             (unsigned long long)h.n, h.mean);
    res->text = text_printf("histogram: %llu pixels, mean %.6g, sd %.6g, min %.6g, max %.6g",
                            (unsigned long long)h.n, h.mean, h.sd, h.min, h.max);
    op_measure(res, "bins", h.bins, NULL);
    op_measure(res, "pixels", (double)h.n, NULL);
    op_measure(res, "in_range", (double)h.n_in, NULL);
    op_measure(res, "below", (double)h.n_below, NULL);
    op_measure(res, "above", (double)h.n_above, NULL);
    op_measure(res, "nan", (double)h.n_nan, NULL);
    op_measure(res, "inf", (double)h.n_inf, NULL);
    op_measure(res, "mean", h.mean, NULL);
    op_measure(res, "sd", h.sd, NULL);
    op_measure(res, "min", h.min, NULL);
    op_measure(res, "max", h.max, NULL);
    hist_free(&h);
    return res->text ? ERR_OK : err_set(e, ERR_NOMEM, "out of memory");
}

OP_DECLARE(hist) = {
    .name = "hist",
    .summary = "histogram of a 2-D image or a region of it, as numbers or a plot",
    .usage = "IN",
    .details = "Values equal to HI count in the last bin; NaN and Inf are counted apart.\n"
               "-o PLOT.png | PLOT.six | - draws the plot; without -o or --json the bins\n"
               "are printed as text columns.",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_IMAGE,
    .res = OPR_PLOT,
    .flags = OP_OUT,
    .run = run,
    .min_pos = 1,
    .max_pos = 1,
};
