/* op_probe.c - `probe`: the value and gradient of a 2-D image at a pixel. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../alg/probe.h"
#include "../core/text.h"
#include "op.h"

static const OpField fields[] = {
    { .name = "at", .kind = OPF_POINT, .dims = 2, .unit = "pixels", .min = 0,
      .max = IMG_DIM_MAX, .flags = OPF_REQUIRED, .pick = OPP_CROSS_PX,
      .help = "the pixel X,Y (0-based, whole numbers; the viewer: the crosshair)" },
};

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    int n;
    const double *at = op_vec(a, "at", &n);
    if (n != 2 || at[0] != floor(at[0]) || at[1] != floor(at[1])) {
        return err_set(e, ERR_USAGE, "--at '%s' is not X,Y (whole pixel numbers)",
                       op_str(a, "at") ? op_str(a, "at") : "");
    }
    int x = (int)at[0], y = (int)at[1];
    ProbePoint p;
    if (probe_point(&p, in->img, x, y, e)) {
        return e->code;
    }
    const char *per = p.mm ? "mm" : "pixel";
    res->kind = OPR_MEASURES;
    snprintf(res->title, sizeof res->title, "probe %d,%d", x, y);
    op_measure(res, "x", x, "pixels");
    op_measure(res, "y", y, "pixels");
    op_measure(res, "value", p.value, NULL);
    op_measure(res, "gx", p.gx, p.mm ? "per mm" : "per pixel");
    op_measure(res, "gy", p.gy, p.mm ? "per mm" : "per pixel");
    op_measure(res, "magnitude", p.mag, p.mm ? "per mm" : "per pixel");
    op_measure(res, "direction_deg", p.angle_deg, "degrees");
    int rc = text_catf(&res->json, e, "\"gradient\": [%.9g, %.9g], \"per\": \"%s\"", p.gx,
                       p.gy, per);
    if (p.has_pos && !rc) {
        op_measure(res, "ras_x", p.ras[0], "mm");
        op_measure(res, "ras_y", p.ras[1], "mm");
        op_measure(res, "ras_z", p.ras[2], "mm");
        rc = text_catf(&res->json, e, ", \"ras\": [%.6g, %.6g, %.6g]", p.ras[0], p.ras[1],
                       p.ras[2]);
    }
    return rc;
}

OP_DECLARE(probe) = {
    .name = "probe",
    .summary = "value and gradient of a 2-D image at a pixel",
    .usage = "IN",
    .details = "The value of pixel (X, Y) (0-based, x to the right, y down) and the gradient\n"
               "there (central differences, one-sided at the edges), per mm when the pixel\n"
               "spacing is known, else per pixel.  The direction is in degrees\n"
               "counterclockwise from the +x axis as displayed.",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_IMAGE,
    .res = OPR_MEASURES,
    .run = run,
    .min_pos = 1,
    .max_pos = 1,
};
