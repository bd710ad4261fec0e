/* op_rehearse.c - `rehearse`: the surgery rehearsal, `render --rehearse`
 * under its own name (one implementation: op_render.c). */
#include "op_render.h"

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    return op_render_run(res, a, in, NULL, pg, e);
}

OP_DECLARE(rehearse) = {
    .name = "rehearse",
    .summary = "surgery rehearsal: a channel cut in steps from an entry to a target",
    .usage = "IN",
    .details = "A rectangular channel --width x --height mm oriented along entry -> target,\n"
               "deepened in --steps N from the skin to the target, one rendered frame per step\n"
               "written as PREFIX_001.png ..., or, when -o ends in .apng, as the frames of one\n"
               "animated PNG (looping, --delay MS a frame; a viewer without APNG support shows\n"
               "step 1).  --play then shows the frames in place on the terminal.  Each step's\n"
               "depth and the intensity profile along the path (mm) are printed.  The picture\n"
               "options are render's (surface for a rehearsal).",
    .fields = op_rehearse_fields,
    .n_fields = OP_REHEARSE_N_FIELDS,
    .in = OPI_VOLUME,
    .res = OPR_FRAMES,
    .flags = OP_OUT | OP_OUT_REQ | OP_THREADS,
    .run = run,
    .min_pos = 1,
    .max_pos = 1,
};
