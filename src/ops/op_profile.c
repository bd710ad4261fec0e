/* op_profile.c - `profile`: the intensity profile along a line on a 2-D image. */
#include <stdlib.h>
#include <string.h>

#include "../alg/probe.h"
#include "../core/text.h"
#include "../show/plot.h"
#include "op.h"

/* Line ends may lie beyond the image (those samples are NaN), within reason. */
#define PROFILE_COORD_MAX 1e6

static const OpField fields[] = {
    { .name = "from", .kind = OPF_POINT, .dims = 2, .unit = "pixels", .min = -PROFILE_COORD_MAX,
      .max = PROFILE_COORD_MAX, .flags = OPF_REQUIRED, .pick = OPP_PICKS_PX,
      .help = "start of the line X0,Y0 (fractions allowed; the viewer: the point placed "
              "before the last)" },
    { .name = "to", .kind = OPF_POINT, .dims = 2, .unit = "pixels", .min = -PROFILE_COORD_MAX,
      .max = PROFILE_COORD_MAX, .flags = OPF_REQUIRED, .pick = OPP_PICKS_PX,
      .help = "end of the line X1,Y1 (the viewer: the last point placed)" },
    { .name = "samples", .kind = OPF_INTEGER, .min = 2, .max = PROBE_SAMPLES_MAX,
      .rule = "one per pixel of length, plus one", .help = "samples along the line, ends "
      "included" },
    { .name = "plot-size", .kind = OPF_TEXT, .def = "480x320", .flags = OPF_CLI,
      .help = "size WxH in pixels of the plot written with -o" },
};

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    int n0, n1;
    const double *p0 = op_vec(a, "from", &n0), *p1 = op_vec(a, "to", &n1);
    if (n0 != 2 || n1 != 2) {
        return err_set(e, ERR_USAGE, "--from and --to need X,Y pixel coordinates");
    }
    ProbeProfile pr;
    int samples = op_has(a, "samples") ? (int)op_int(a, "samples") : 0;
    if (probe_profile(&pr, in->img, p0[0], p0[1], p1[0], p1[1], samples, e)) {
        return e->code;
    }
    res->x = malloc(sizeof(double) * (size_t)pr.n);
    res->y = malloc(sizeof(double) * (size_t)pr.n);
    res->json = text_printf("\"from\": [%.9g, %.9g], \"to\": [%.9g, %.9g], \"unit\": \"%s\"",
                            p0[0], p0[1], p1[0], p1[1], pr.mm ? "mm" : "pixels");
    if (!res->x || !res->y || !res->json) {
        probe_profile_free(&pr);
        return err_set(e, ERR_NOMEM, "out of memory");
    }
    memcpy(res->x, pr.t, sizeof(double) * (size_t)pr.n);
    memcpy(res->y, pr.v, sizeof(double) * (size_t)pr.n);
    res->n = pr.n;
    res->kind = OPR_PLOT;
    /* few samples: mark each one */
    res->plot_style = pr.n <= 40 ? PLOT_LINESPOINTS : PLOT_LINES;
    snprintf(res->xlabel, sizeof res->xlabel, "distance (%s)", pr.mm ? "mm" : "pixels");
    snprintf(res->ylabel, sizeof res->ylabel, "intensity");
    snprintf(res->title, sizeof res->title, "profile %g,%g - %g,%g", p0[0], p0[1], p1[0],
             p1[1]);
    op_measure(res, "length", pr.length, pr.mm ? "mm" : "pixels");
    op_measure(res, "samples", pr.n, NULL);
    probe_profile_free(&pr);
    return ERR_OK;
}

OP_DECLARE(profile) = {
    .name = "profile",
    .summary = "intensity profile along a line on a 2-D image, as numbers or a plot",
    .usage = "IN",
    .details = "Bilinear samples from (X0, Y0) to (X1, Y1) (pixel coordinates, fractions\n"
               "allowed, ends included); distance in mm when the pixel spacing is known,\n"
               "else in pixels (the output says which).  Samples outside the image are NaN\n"
               "(null in JSON).  -o PLOT.png | PLOT.six | - draws the plot; without -o or\n"
               "--json the samples are printed as text columns.",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_IMAGE,
    .res = OPR_PLOT,
    .flags = OP_OUT,
    .run = run,
    .min_pos = 1,
    .max_pos = 1,
};
