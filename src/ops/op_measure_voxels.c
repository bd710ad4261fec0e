/* op_measure_voxels.c - `measure voxels`: the volume of every voxel with a
 * value in a range. */
#include "../alg/meas.h"
#include "op_measure.h"

static const OpField fields[] = {
    { .name = "threshold", .kind = OPF_RANGE, .min = -1e30, .max = 1e30,
      .flags = OPF_REQUIRED, .help = "the voxels with LO <= value <= HI" },
};

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    (void)pg;
    int n;
    const double *thr = op_vec(a, "threshold", &n);
    size_t count;
    double mm3;
    int rc = vol_mm_check(in->vol, "measure voxels", e);
    if (rc) {
        return rc;
    }
    if (meas_voxel_volume(&count, &mm3, in->vol, thr[0], thr[1], e)) {
        return err_wrap(e, "measure voxels");
    }
    res->kind = OPR_MEASURES;
    snprintf(res->title, sizeof res->title, "voxels");
    op_measure(res, "voxels", (double)count, NULL);
    op_measure(res, "volume_mm3", mm3, "mm3");
    return text_catf(&res->json, e, "\"threshold\": [%.10g, %.10g]", thr[0], thr[1]);
}

OP_DECLARE(measure_voxels) = {
    .name = "measure_voxels",
    .summary = "volume in mm3 of the voxels with a value in LO..HI",
    .usage = "FILE",
    .details = "The count of voxels with LO <= value <= HI times the voxel volume (|det| of\n"
               "the voxel axes).  doc/volumetrics.md",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_VOLUME,
    .res = OPR_MEASURES,
    .flags = OP_SUBCMD,
    .run = run,
    .min_pos = 1,
    .max_pos = OP_MAX_POS,
};
