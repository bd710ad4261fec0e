/* op_zoom.c - `zoom`: resize a 2-D image to any size (bilinear). */
#include <stdio.h>

#include "../alg/zoom.h"
#include "op.h"

#define STR_(x) #x
#define STR(x) STR_(x)

static const OpField fields[] = {
    { .name = "size", .kind = OPF_TEXT, .flags = OPF_REQUIRED,
      .help = "the output size WxH in pixels, 1 .. " STR(IMG_DIM_MAX) " each (e.g. 1024x1024)" },
};

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    (void)pg;
    const char *s = op_str(a, "size");
    int w = 0, h = 0;
    char extra;
    if (sscanf(s, "%dx%d%c", &w, &h, &extra) != 2 || w < 1 || h < 1 || w > IMG_DIM_MAX
        || h > IMG_DIM_MAX) {
        return err_set(e, ERR_USAGE, "zoom: --size '%s' is not WxH with sides 1 .. %d",
                       s, IMG_DIM_MAX);
    }
    Img *out = NULL;
    if (zoom_bilinear(&out, in->img, w, h, e)) {
        return e->code;
    }
    res->kind = OPR_IMAGE;
    res->img = out;
    snprintf(res->title, sizeof res->title, "zoom");
    return ERR_OK;
}

OP_DECLARE(zoom) = {
    .name = "zoom",
    .summary = "resize a 2-D image to any size (bilinear)",
    .usage = "IN",
    .details = "Bilinear interpolation with pixel centres aligned and edges clamped; NaN stays\n"
               "NaN.  Spacing and position follow.",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_IMAGE,
    .res = OPR_IMAGE,
    .flags = OP_OUT | OP_OUT_REQ | OP_WINDOW | OP_REPEAT | OP_LABELS,
    .run = run,
    .min_pos = 1,
    .max_pos = 1,
};
