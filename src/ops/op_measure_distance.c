/* op_measure_distance.c - `measure distance`: mm between two points of a
 * volume.  Each point is given in a named coordinate system, so a journal
 * line replays to the same measure: --from/--to in voxel indices (patient
 * mm with --ras), or --from-ras/--to-ras in patient mm (the viewer's picks). */
#include "../alg/meas.h"
#include "op_measure.h"

static const OpField fields[] = {
    OPM_POINT_IJK("from",
                  "first point: voxel indices I,J,K (fractions allowed; patient mm with --ras)"),
    OPM_POINT_IJK("to", "second point, as --from"),
    { .name = "ras", .kind = OPF_FLAG, .flags = OPF_CLI,
      .help = "--from and --to are patient RAS mm, not voxel indices" },
    OPM_POINT_RAS("from-ras", OPP_PICK_BEFORE, "first point in patient RAS mm (instead of --from)"),
    OPM_POINT_RAS("to-ras", OPP_PICK_LAST, "second point in patient RAS mm (instead of --to)"),
};

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    (void)pg;
    double p[2][3];
    int rc;
    if ((rc = vol_mm_check(in->vol, "measure distance", e))) {
        return rc; /* no length from a stand-in 1 mm voxel */
    }
    if ((rc = opm_point(a, in->vol, "from", p[0], e))
        || (rc = opm_point(a, in->vol, "to", p[1], e))) {
        return rc;
    }
    res->kind = OPR_MEASURES;
    snprintf(res->title, sizeof res->title, "distance");
    op_measure(res, "distance_mm", meas_distance(p[0], p[1]), "mm");
    return text_catf(&res->json, e, "\"from_ras\": [%.6g, %.6g, %.6g], "
                     "\"to_ras\": [%.6g, %.6g, %.6g]", p[0][0], p[0][1], p[0][2], p[1][0],
                     p[1][1], p[1][2]);
}

OP_DECLARE(measure_distance) = {
    .name = "measure_distance",
    .summary = "distance in mm between two points",
    .usage = "FILE",
    .details = "Voxel indices go through the file's index-to-patient matrix; the distance is\n"
               "|p - q| in patient mm.  doc/volumetrics.md",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_VOLUME,
    .res = OPR_MEASURES,
    .flags = OP_SUBCMD,
    .run = run,
    .min_pos = 1,
    .max_pos = OP_MAX_POS,
};
