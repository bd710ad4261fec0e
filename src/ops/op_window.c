/* op_window.c - `window`: keep the pixels inside (or outside) an intensity
 * window, stretched to 0..255. */
#include <stdlib.h>
#include <string.h>

#include "../alg/iwin.h"
#include "../core/text.h"
#include "op.h"

static const OpField fields[] = {
    { .name = "range", .kind = OPF_RANGE, .min = -1e30, .max = 1e30, .flags = OPF_REQUIRED,
      .help = "the intensity window LO:HI, in the image's units" },
    /* a flag, so the journal writes --outside only when it is on */
    { .name = "outside", .kind = OPF_FLAG,
      .help = "keep the pixels below LO or above HI instead, their own range stretched" },
};

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    (void)pg;
    int n;
    const double *r = op_vec(a, "range", &n);
    bool outside = op_flag(a, "outside");
    size_t kept = 0;
    Img *out = NULL;
    if (iwin_apply(&out, in->img, r[0], r[1], outside, &kept, e)) {
        return err_wrap(e, "window");
    }
    res->kind = OPR_IMAGE;
    res->img = out;
    res->window[0] = 0; /* the values are 0..255 by construction */
    res->window[1] = 255;
    snprintf(res->title, sizeof res->title, "window");
    op_measure(res, "kept", (double)kept, "pixels");
    return text_catf(&res->json, e, "\"range\": [%.9g, %.9g], \"outside\": %s", r[0], r[1],
                     outside ? "true" : "false");
}

OP_DECLARE(window) = {
    .name = "window",
    .summary = "keep the pixels inside (or outside) an intensity window, normalised",
    .usage = "IN",
    .details = "Keeps the pixels whose values lie in [LO, HI] and stretches them to 0..255\n"
               "(255 * (v - LO) / (HI - LO)), so that range gets the whole contrast; with\n"
               "--outside it keeps those below LO or above HI, mapping their own range\n"
               "[min, max] to 0..255.  Pixels not kept become 'no data' (NaN, drawn in the\n"
               "outside colour), so they are not mistaken for black.  The output values are\n"
               "0..255 floats (kept in .mha/.nii outputs).  doc/calc.md",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_IMAGE,
    .res = OPR_IMAGE,
    .flags = OP_OUT | OP_OUT_REQ | OP_REPEAT | OP_LABELS,
    .run = run,
    .min_pos = 1,
    .max_pos = 1,
};
