/* op_compare.c - `compare`: two ROIs' histogram shapes, by the turning-function
 * metric (0 = the same shape); the result is both histograms, overlaid. */
#include <stdlib.h>
#include <string.h>

#include "../alg/cmproi.h"
#include "../alg/roi.h"
#include "../core/alloc.h"
#include "../show/plot.h"
#include "op.h"

#define COMPARE_BINS_MAX 4096

#define SHAPE(nm, s, h) { .name = nm, .kind = OPF_TEXT, .unit = "pixels", .flags = OPF_CLI, \
                          .help = "ROI " s " as " h }

static const OpField fields[] = {
    { .name = "roi1", .kind = OPF_ROI, .unit = "pixels", .pick = OPP_PICKS_PX,
      .help = "the first region: rect:X0,Y0,X1,Y1, circle:X,Y,R, poly:X,Y,..., "
              "bspline:X,Y,... (the viewer: the rectangle on the 4th- and 3rd-last points "
              "placed)" },
    { .name = "roi2", .kind = OPF_ROI, .unit = "pixels", .pick = OPP_PICKS_PX,
      .help = "the second region (the viewer: the rectangle on the last two points placed)" },
    SHAPE("rect1", "1", "a rectangle X0,Y0,X1,Y1"),
    SHAPE("rect2", "2", "a rectangle X0,Y0,X1,Y1"),
    SHAPE("circle1", "1", "a circle X,Y,R"),
    SHAPE("circle2", "2", "a circle X,Y,R"),
    SHAPE("poly1", "1", "a polygon X,Y;X,Y;..."),
    SHAPE("poly2", "2", "a polygon X,Y;X,Y;..."),
    SHAPE("bspline1", "1", "a closed B-spline through X,Y;X,Y;..."),
    SHAPE("bspline2", "2", "a closed B-spline through X,Y;X,Y;..."),
    { .name = "bins", .kind = OPF_INTEGER, .min = 1, .max = COMPARE_BINS_MAX,
      .rule = "sqrt of the smaller ROI's pixel count, within 4..32",
      .help = "histogram bins over the common range of both ROIs (integer data: bins of a "
              "whole number of values)" },
    { .name = "index2", .kind = OPF_INTEGER, .min = 0, .max = 65535, .flags = OPF_CLI,
      .rule = "--index", .help = "the slice of IN2 (or of IN1 when no IN2 is given) for ROI 2" },
    { .name = "plot-size", .kind = OPF_TEXT, .def = "800x500", .flags = OPF_CLI,
      .help = "size WxH in pixels of the plot written with -o" },
};

/* The ROI of side s (0, 1) from --roiN or one of --rectN, --polyN ...;
 * ERR_USAGE when none or two are given. */
static int
side_roi(Roi **out, RoiKind *kind, const OpArgs *a, int s, Err *e)
{
    static const char *const shape[ROI_KIND_COUNT] = { "rect", "poly", "circle", "bspline" };
    char name[16];
    const char *spec = NULL;
    int given = 0;
    snprintf(name, sizeof name, "roi%d", s + 1);
    int n;
    const double *v = op_vec(a, name, &n);
    if (v && n > 0) {
        const char *t = op_str(a, name);
        *kind = (RoiKind)(int)v[0]; /* the ROI kind's shapes are in RoiKind's order */
        spec = strchr(t, ':') + 1;
        given++;
    }
    for (int k = 0; k < ROI_KIND_COUNT; k++) {
        snprintf(name, sizeof name, "%s%d", shape[k], s + 1);
        if (op_has(a, name)) {
            *kind = (RoiKind)k;
            spec = op_str(a, name);
            given++;
        }
    }
    if (given == 0) {
        return err_set(e, ERR_USAGE, "give both ROIs (--roi1 KIND:SPEC and --roi2 KIND:SPEC)");
    }
    if (given > 1) {
        return err_set(e, ERR_USAGE, "ROI %d is given twice (--roi%d or one of --rect%d, "
                       "--circle%d, --poly%d, --bspline%d)", s + 1, s + 1, s + 1, s + 1, s + 1,
                       s + 1);
    }
    int rc = roi_parse(out, *kind, spec, e);
    if (rc) {
        err_wrap(e, "compare: roi %d", s + 1);
    }
    return rc;
}

/* Both histograms, each divided by its peak (the shapes compared). */
static int
plot_series(OpResult *res, const CmpRoi *c, Err *e)
{
    res->x = malloc(sizeof(double) * ((size_t)c->bins + 1));
    res->y = malloc(sizeof(double) * (size_t)c->bins);
    res->y2 = malloc(sizeof(double) * (size_t)c->bins);
    if (!res->x || !res->y || !res->y2) {
        return err_set(e, ERR_NOMEM, "out of memory");
    }
    for (int i = 0; i <= c->bins; i++) {
        res->x[i] = hist_bin_edge(&c->h[0], i);
    }
    for (int s = 0; s < 2; s++) {
        double *y = s ? res->y2 : res->y, peak = 0;
        for (int i = 0; i < c->bins; i++) {
            peak = (double)c->h[s].count[i] > peak ? (double)c->h[s].count[i] : peak;
        }
        for (int i = 0; i < c->bins; i++) {
            y[i] = peak > 0 ? (double)c->h[s].count[i] / peak : 0;
        }
    }
    res->n = c->bins;
    res->plot_style = PLOT_STEPS;
    return ERR_OK;
}

/* The extra JSON members: similar, the range, each ROI with its raw counts. */
static char *
compare_json(const CmpRoi *c, const RoiKind kind[2])
{
    size_t len = 512 + (size_t)c->bins * 2 * 22;
    char *s = malloc(len);
    if (!s) {
        return NULL;
    }
    size_t n = (size_t)snprintf(s, len, "\"similar\": %s, \"range\": [%.9g, %.9g]",
                                c->match.metric < TURN_SIMILAR ? "true" : "false", c->lo, c->hi);
    for (int k = 0; k < 2 && n < len; k++) {
        n += (size_t)snprintf(s + n, len - n, ", \"roi%d\": {\"kind\": \"%s\", \"pixels\": %llu, "
                              "\"mean\": %.9g, \"sd\": %.9g, \"vertices\": %d, \"counts\": [",
                              k + 1, roi_kind_name(kind[k]), (unsigned long long)c->h[k].n,
                              c->h[k].mean, c->h[k].sd, c->tf[k].n);
        for (int i = 0; i < c->bins && n < len; i++) {
            n += (size_t)snprintf(s + n, len - n, "%s%llu", i ? ", " : "",
                                  (unsigned long long)c->h[k].count[i]);
        }
        if (n < len) {
            n += (size_t)snprintf(s + n, len - n, "]}");
        }
    }
    return s;
}

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    /* the caller loads IN2 (or IN1's slice --index2) as imgs[0]; without it
     * both ROIs lie on the one image */
    const Img *im[2] = { in->img, in->n_imgs > 0 ? in->imgs[0] : in->img };
    if (in->n_imgs == 0 && (a->n_pos > 1 || op_given(a, "index2"))) {
        return err_set(e, ERR_UNSUPPORTED, "compare: the second image (IN2 or --index2) "
                       "was not loaded");
    }
    Roi *roi[2] = { NULL, NULL };
    RoiKind kind[2] = { ROI_RECT, ROI_RECT };
    uint8_t *mask[2] = { NULL, NULL };
    int rc = ERR_OK;
    for (int s = 0; s < 2 && !rc; s++) {
        rc = side_roi(&roi[s], &kind[s], a, s, e);
    }
    for (int s = 0; s < 2 && !rc; s++) {
        size_t cnt;
        if ((rc = roi_mask(&mask[s], &cnt, roi[s], im[s]->w, im[s]->h, e))) {
            err_wrap(e, "compare: roi %d", s + 1);
        }
    }
    CmpRoi c;
    bool done = false;
    if (!rc) {
        rc = cmproi_run(&c, im[0], mask[0], im[1], mask[1],
                        op_has(a, "bins") ? (int)op_int(a, "bins") : 0, e);
        done = rc == ERR_OK;
    }
    if (!rc) {
        rc = plot_series(res, &c, e);
    }
    if (!rc) {
        const TurnMatch *m = &c.match;
        bool similar = m->metric < TURN_SIMILAR;
        char t[256];
        snprintf(t, sizeof t, "metric %.4f: %s (below %.1f is similar); distance %.4g rad, "
                 "%llu and %llu pixels, %d bins over %g..%g", m->metric,
                 similar ? "similar" : "different", TURN_SIMILAR, m->dist,
                 (unsigned long long)c.h[0].n, (unsigned long long)c.h[1].n, c.bins, c.lo, c.hi);
        res->text = strdup(t);
        res->json = compare_json(&c, kind);
        if (!res->text || !res->json) {
            rc = err_set(e, ERR_NOMEM, "out of memory");
        }
        res->kind = OPR_PLOT;
        snprintf(res->title, sizeof res->title, "turning-function metric %.3f: %s", m->metric,
                 similar ? "similar" : "different");
        snprintf(res->xlabel, sizeof res->xlabel, "intensity");
        snprintf(res->ylabel, sizeof res->ylabel, "count / peak");
        op_measure(res, "metric", m->metric, NULL);
        op_measure(res, "threshold", TURN_SIMILAR, NULL);
        op_measure(res, "distance_rad", m->dist, "rad");
        op_measure(res, "shift", m->shift, NULL);
        op_measure(res, "rotation_rad", m->rotation, "rad");
        op_measure(res, "bins", c.bins, NULL);
        op_measure(res, "roi1_pixels", (double)c.h[0].n, NULL);
        op_measure(res, "roi2_pixels", (double)c.h[1].n, NULL);
    }
    if (done) {
        cmproi_free(&c);
    }
    for (int s = 0; s < 2; s++) {
        roi_free(roi[s]);
        alloc_free(mask[s]);
    }
    return rc;
}

OP_DECLARE(compare) = {
    .name = "compare",
    .summary = "compare two ROIs' histogram shapes (turning-function metric, 0..1)",
    .usage = "IN1 [IN2]",
    .details = "Characterisation: compares the intensity histograms of two ROIs, in one image\n"
               "or in two, by the shapes of their histogram polygons: the turning-function\n"
               "metric of Arkin et al. 1991, normalised to [0, 1] (0 = the same shape).  Below\n"
               "0.5 the ROIs are called similar, as in the 1993 ANAMICA system.  -o PLOT.png\n"
               "draws both histograms (peak-normalised).  How a histogram becomes a polygon:\n"
               "doc/volumetrics.md.",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_IMAGE,
    .res = OPR_PLOT,
    .flags = OP_OUT | OP_IN2,
    .run = run,
    .min_pos = 1,
    .max_pos = 2,
};
