/* op_render.h - what `render` and `rehearse` share (op_render.c, op_rehearse.c)
 * and the entry the viewer calls with the brick grid it keeps.
 *
 * Layer: ops.  A RenderJob is the parsed request, turned into VrenOpts once:
 * the transfer function from tf_from_spec (alg/tf.h, the same for the viewer
 * and the command line), the view, the cut blocks, the rehearsal plan.
 */
#ifndef ANAMICA_OP_RENDER_H
#define ANAMICA_OP_RENDER_H

#include "../alg/rehearse.h"
#include "../alg/vren.h"
#include "op.h"

typedef struct RenderJob {
    VrenOpts o;
    VrenCut cuts[VREN_CUTS_MAX]; /* the --cut blocks, then a rehearsal channel */
    int n_cuts;                  /* the --cut blocks alone */
    bool rehearse;               /* a rehearsal plan is set */
    RehearsePlan plan;
    double max_error;            /* 0: --step (or the default step) */
    bool render_op;              /* render (with --depth, --max-error), not rehearse */
} RenderJob;

/* rehearse's fields (op_render.c writes each shared field once, for both). */
#define OP_REHEARSE_N_FIELDS 24
extern const OpField op_rehearse_fields[OP_REHEARSE_N_FIELDS];

/* Checks a's values together and sets j up for vol (ERR_USAGE for a clash,
 * ERR_RANGE for a rehearsal plan the volume cannot have). */
int op_render_setup(RenderJob *j, const OpArgs *a, Vol *vol, int threads, Err *e);

/* render's and rehearse's run with the viewer's bricks (NULL: made for the
 * call and timed apart, "bricks_seconds").  A rehearsal without --show-step
 * renders every step (a FRAMES result: a frame a step, and the profile as
 * text and x, y); otherwise one IMAGE (with --depth, its depth map too). */
int op_render_run(OpResult *res, const OpArgs *a, const OpIn *in, const VrenBricks *bricks,
                  Progress *pg, Err *e);

#endif
