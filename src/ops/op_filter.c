/* op_filter.c - `filter`: the 2-D smoothing, sharpening and edge filters. */
#include "../alg/filt.h"
#include "op.h"

static const OpField fields[] = {
    { .name = "op", .kind = OPF_CHOICE, .flags = OPF_REQUIRED,
      .choices = "gaussian|lowpass|invgauss|highpass|sobel|laplacian",
      .help = "gaussian smoothing, box mean, unsharp mask, in - box mean, Sobel edges, "
              "Laplacian" },
    { .name = "sigma", .kind = OPF_NUMBER, .unit = "pixels", .min = 0, .max = FILT_SIGMA_MAX,
      .rule = "1; 2 with --op invgauss", .step = 0.5, .when = "op=gaussian|invgauss",
      .help = "Gaussian width (0: a copy)" },
    { .name = "size", .kind = OPF_INTEGER, .unit = "pixels", .min = 1, .max = FILT_SIZE_MAX,
      .def = "3", .flags = OPF_ODD, .step = 2, .when = "op=lowpass|highpass",
      .help = "box size" },
    { .name = "amount", .kind = OPF_NUMBER, .min = 0, .max = 100, .def = "1", .step = 0.1,
      .when = "op=invgauss", .help = "how much of the detail is added back" },
    { .name = "component", .kind = OPF_CHOICE, .choices = "mag|x|y", .def = "mag",
      .when = "op=sobel", .help = "gradient magnitude, or one component" },
    { .name = "neighbours", .kind = OPF_CHOICE, .choices = "4|8", .def = "4",
      .alias = "neighbors", .when = "op=laplacian", .help = "4 (5-point stencil) or 8" },
};

enum { F_GAUSS, F_LOW, F_INVG, F_HIGH, F_SOBEL, F_LAP };

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    int op = op_choice(a, "op");
    double sigma = op_has(a, "sigma") ? op_num(a, "sigma") : op == F_INVG ? 2.0 : 1.0;
    int size = (int)op_int(a, "size");
    int th = in->threads;
    Img *r = NULL;
    int rc;
    switch (op) {
    case F_GAUSS:
        rc = filt_gauss(&r, in->img, sigma, th, e);
        break;
    case F_LOW:
        rc = filt_lowpass(&r, in->img, size, th, e);
        break;
    case F_INVG:
        rc = filt_invgauss(&r, in->img, sigma, op_num(a, "amount"), th, e);
        break;
    case F_HIGH:
        rc = filt_highpass(&r, in->img, size, th, e);
        break;
    case F_SOBEL:
        rc = filt_sobel(&r, in->img, (FiltSobel)op_choice(a, "component"), th, e);
        break;
    default:
        rc = filt_laplace(&r, in->img, op_choice(a, "neighbours") == 1 ? 8 : 4, th, e);
        break;
    }
    if (rc) {
        return rc;
    }
    res->kind = OPR_IMAGE;
    res->img = r;
    snprintf(res->title, sizeof res->title, "%s", op_str(a, "op"));
    op_measure(res, "simd", filt_simd_active(), NULL);
    return ERR_OK;
}

OP_DECLARE(filter) = {
    .name = "filter",
    .summary = "2-D filters: gaussian, lowpass, invgauss, highpass, sobel, laplacian",
    .usage = "IN",
    .details = "Floats throughout; border rule: replicate (samples outside the image take the\n"
               "nearest edge pixel's value); NaN spreads.  doc/filters.md",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_IMAGE,
    .res = OPR_IMAGE,
    .flags = OP_OUT | OP_OUT_REQ | OP_WINDOW | OP_REPEAT | OP_THREADS | OP_LABELS,
    .run = run,
    .min_pos = 1,
    .max_pos = 1,
};
