/* op_measure_area.c - `measure area`: the area inside the closed cubic
 * B-spline through points placed on one image (doc/volumetrics.md). */
#include <math.h>
#include <stdlib.h>

#include "../alg/meas.h"
#include "../alg/roi.h"
#include "../core/alloc.h"
#include "op_measure.h"

static const OpField fields[] = {
    { .name = "bspline", .kind = OPF_POINTS, .dims = 2, .unit = "pixels", .min = -OPM_IJK_MAX,
      .max = OPM_IJK_MAX, .flags = OPF_REQUIRED, .pick = OPP_PICKS_PX,
      .help = "the spline's points: pixels of IN as displayed (as for `anamica roi`; a volume "
              "input: of the slice --axis --index)" },
};

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    (void)pg;
    int n;
    const double *xy = op_vec(a, "bspline", &n);
    const Img *im = in->img;
    bool known = im->spacing[0] > 0 && im->spacing[1] > 0;
    double sx = known ? im->spacing[0] : 1.0, sy = known ? im->spacing[1] : 1.0;
    double px2, mm2;
    n /= 2;
    if (meas_area(&px2, &mm2, xy, n, sx, sy, e)) {
        return err_wrap(e, "measure area");
    }
    /* the pixels a `roi --shape bspline` mask of the same points holds */
    Roi *roi = NULL;
    uint8_t *mask = NULL;
    size_t count = 0;
    int rc = roi_new(&roi, ROI_BSPLINE, xy, n, e);
    if (!rc) {
        rc = roi_mask(&mask, &count, roi, im->w, im->h, e);
    }
    roi_free(roi);
    alloc_free(mask);
    if (rc) {
        return err_wrap(e, "measure area");
    }
    res->kind = OPR_MEASURES;
    snprintf(res->title, sizeof res->title, "area");
    op_measure(res, "points", n, NULL);
    op_measure(res, "area_px2", px2, "px2");
    op_measure(res, "area_mm2", known ? mm2 : NAN, "mm2");
    op_measure(res, "mask_pixels", (double)count, NULL);
    op_measure(res, "mask_mm2", known ? (double)count * sx * sy : NAN, "mm2");
    if (known) {
        return text_catf(&res->json, e, "\"spacing_mm\": [%.6g, %.6g]", sx, sy);
    }
    return text_catf(&res->json, e, "\"spacing_mm\": null");
}

OP_DECLARE(measure_area) = {
    .name = "measure_area",
    .summary = "area in mm2 of the closed B-spline through points placed on one image",
    .usage = "IN",
    .details = "The closed interpolating cubic B-spline through the points, its area integrated\n"
               "exactly by Green's formula, in mm2 from the pixel spacing (null when the\n"
               "spacing is unknown); also the pixel count of the ROI mask.  A curve that\n"
               "crosses itself is an error.  doc/volumetrics.md",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_IMAGE,
    .res = OPR_MEASURES,
    .flags = OP_SUBCMD,
    .run = run,
    .min_pos = 1,
    .max_pos = 1,
};
