/* op_slice.c - `slice`: an orthogonal slice of a volume (axial, coronal, sagittal). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "../alg/oslice.h"
#include "../alg/pctl.h"
#include "../alg/zoom.h"
#include "../core/text.h"
#include "op.h"

static const OpField fields[] = {
    { .name = "axis", .kind = OPF_CHOICE, .choices = "axial|coronal|sagittal", .def = "axial",
      .help = "the plane of the slice" },
    { .name = "index", .kind = OPF_INTEGER, .min = 0, .max = 65535, .rule = "the middle slice",
      .help = "voxel index along the cut axis" },
    { .name = "neurological", .kind = OPF_FLAG,
      .help = "the patient's right on the right (default radiological: on the left)" },
    { .name = "radiological", .kind = OPF_FLAG, .flags = OPF_CLI,
      .help = "the patient's right on the left, as if facing the patient (the default)" },
    { .name = "zoom", .kind = OPF_NUMBER, .min = 0, .max = 64, .def = "1", .step = 0.5,
      .flags = OPF_POSITIVE, .help = "magnify by this factor (bilinear), e.g. small slices" },
    { .name = "native", .kind = OPF_FLAG,
      .help = "one pixel per voxel even when voxels are not square (default: square pixels)" },
};

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    Vol *vol = in->vol;
    OsliceAxis ax = (OsliceAxis)op_choice(a, "axis");
    OsliceConv conv = op_flag(a, "neurological") && !op_flag(a, "radiological")
                          ? OSLICE_NEUROLOGICAL : OSLICE_RADIOLOGICAL;
    long count = oslice_count(vol, ax);
    long index = op_has(a, "index") ? (long)op_int(a, "index") : count / 2;
    Img *im = NULL, *tmp = NULL;
    if (oslice_extract(&im, vol, ax, index, conv, e)) {
        return e->code;
    }
    /* why the volume's percentiles: every slice of a scan drawn alike */
    double lo, hi;
    if (pctl_vol(vol, 0.5, 99.5, &lo, &hi, e)) {
        img_free(im);
        return e->code;
    }
    if (!(hi > lo)) {
        hi = (isfinite(lo) ? lo : (lo = 0)) + 1.0;   /* a constant volume: all black */
    }
    if (!op_flag(a, "native")) {
        if (zoom_square_pixels(&tmp, im, e)) {
            img_free(im);
            return e->code;
        }
        img_free(im);
        im = tmp;
    }
    double zoom = op_num(a, "zoom");
    if (zoom != 1.0) {
        long w = lround(im->w * zoom), h = lround(im->h * zoom);
        if (w < 1 || h < 1 || w > IMG_DIM_MAX || h > IMG_DIM_MAX) {
            img_free(im);
            return err_set(e, ERR_USAGE, "--zoom %g makes a %ldx%ld image", zoom, w, h);
        }
        if (zoom_bilinear(&tmp, im, (int)w, (int)h, e)) {
            img_free(im);
            return e->code;
        }
        img_free(im);
        im = tmp;
    }
    const char *axn = oslice_axis_name(ax);
    const char *cvn = conv == OSLICE_RADIOLOGICAL ? "radiological" : "neurological";
    if (text_catf(&res->json, e, "\"axis\": \"%s\", \"index\": %ld, \"count\": %ld, "
                  "\"convention\": \"%s\", \"labels\": {\"left\": \"%s\", \"right\": \"%s\", "
                  "\"top\": \"%s\", \"bottom\": \"%s\"}, \"origin\": [%.9g, %.9g, %.9g], "
                  "\"ux\": [%.9g, %.9g, %.9g], \"uy\": [%.9g, %.9g, %.9g]", axn, index, count,
                  cvn, im->edge[IMG_EDGE_LEFT], im->edge[IMG_EDGE_RIGHT],
                  im->edge[IMG_EDGE_TOP], im->edge[IMG_EDGE_BOTTOM], im->org[0], im->org[1],
                  im->org[2], im->ux[0], im->ux[1], im->ux[2], im->uy[0], im->uy[1],
                  im->uy[2])) {
        img_free(im);
        return e->code;
    }
    res->kind = OPR_IMAGE;
    res->img = im;
    res->window[0] = lo;
    res->window[1] = hi;
    snprintf(res->title, sizeof res->title, "%s %ld", axn, index);
    return ERR_OK;
}

OP_DECLARE(slice) = {
    .name = "slice",
    .summary = "an orthogonal slice (axial, coronal, sagittal) as PNG or sixel",
    .usage = "FILE",
    .details = "Shown in the radiological convention by default: axial and coronal slices have\n"
               "the patient's right on the left of the image (as if facing the patient);\n"
               "--neurological puts it on the right.  Sagittal slices have anterior on the\n"
               "left.  Orientation letters are drawn at the edges (--no-labels leaves them\n"
               "out) and printed with --json.  The display window is by default the 0.5 and\n"
               "99.5 percentiles of the whole volume.  -o OUT.mha / OUT.nii keeps the float\n"
               "values and the spacing (no window).",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_VOLUME,
    .res = OPR_IMAGE,
    .flags = OP_OUT | OP_OUT_REQ | OP_WINDOW | OP_LABELS,
    .run = run,
    .min_pos = 1,
    .max_pos = OP_MAX_POS,   /* why: a stack of 2-D files is one volume */
};
