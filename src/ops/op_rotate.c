/* op_rotate.c - `rotate`: turn a 2-D image by quarter turns, no resampling. */
#include "../alg/rot.h"
#include "../core/text.h"
#include "op.h"

static const OpField fields[] = {
    /* any whole number is meaningful (modulo 4); the bound only keeps it sane */
    { .name = "quarter-turns", .kind = OPF_INTEGER, .min = -1000, .max = 1000,
      .def = "1", .unit = "quarter turns",
      .help = "turns of 90 degrees counterclockwise as displayed (below 0: clockwise), "
              "taken modulo 4" },
};

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    (void)pg;
    int k = (int)(((op_int(a, "quarter-turns") % 4) + 4) % 4);
    Img *r = NULL;
    if (rot_quarter(&r, in->img, k, e)) {
        return e->code;
    }
    res->kind = OPR_IMAGE;
    res->img = r;
    snprintf(res->title, sizeof res->title, "rotate");
    op_measure(res, "quarter_turns", k, NULL);
    return text_catf(&res->json, e, "\"labels\": {\"left\": \"%s\", \"right\": \"%s\", "
                     "\"top\": \"%s\", \"bottom\": \"%s\"}", r->edge[IMG_EDGE_LEFT],
                     r->edge[IMG_EDGE_RIGHT], r->edge[IMG_EDGE_TOP], r->edge[IMG_EDGE_BOTTOM]);
}

OP_DECLARE(rotate) = {
    .name = "rotate",
    .summary = "turn a 2-D image by multiples of 90 degrees",
    .usage = "IN",
    .details = "Turns the image without resampling; spacing, position and the edge letters\n"
               "follow.",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_IMAGE,
    .res = OPR_IMAGE,
    .flags = OP_OUT | OP_OUT_REQ | OP_WINDOW | OP_REPEAT | OP_LABELS,
    .run = run,
    .min_pos = 1,
    .max_pos = 1,
};
