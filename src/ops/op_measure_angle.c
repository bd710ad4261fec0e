/* op_measure_angle.c - `measure angle`: the angle at one point between the
 * rays to two others.  Points as in `measure distance`: --at/--a/--b in voxel
 * indices (patient mm with --ras), or --at-ras/--a-ras/--b-ras in patient mm
 * (the viewer's last three picks: the angle is at the middle one). */
#include "../alg/meas.h"
#include "op_measure.h"

static const OpField fields[] = {
    OPM_POINT_IJK("at",
                  "the vertex: voxel indices I,J,K (fractions allowed; patient mm with --ras)"),
    OPM_POINT_IJK("a", "the end of the first ray, as --at"),
    OPM_POINT_IJK("b", "the end of the second ray, as --at"),
    { .name = "ras", .kind = OPF_FLAG, .flags = OPF_CLI,
      .help = "--at, --a and --b are patient RAS mm, not voxel indices" },
    OPM_POINT_RAS("at-ras", OPP_PICK_BEFORE, "the vertex in patient RAS mm (instead of --at)"),
    OPM_POINT_RAS("a-ras", OPP_PICK_FIRST3,
                  "the end of the first ray in patient RAS mm (instead of --a)"),
    OPM_POINT_RAS("b-ras", OPP_PICK_LAST,
                  "the end of the second ray in patient RAS mm (instead of --b)"),
};

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    (void)pg;
    double p[3][3], deg;
    int rc;
    /* the angle between rays depends on the voxel's shape too */
    if ((rc = vol_mm_check(in->vol, "measure angle", e))) {
        return rc;
    }
    if ((rc = opm_point(a, in->vol, "at", p[0], e)) || (rc = opm_point(a, in->vol, "a", p[1], e))
        || (rc = opm_point(a, in->vol, "b", p[2], e))) {
        return rc;
    }
    if (meas_angle(&deg, p[0], p[1], p[2], e)) {
        return err_wrap(e, "measure angle");
    }
    res->kind = OPR_MEASURES;
    snprintf(res->title, sizeof res->title, "angle");
    op_measure(res, "angle_deg", deg, "degrees");
    op_measure(res, "a_mm", meas_distance(p[0], p[1]), "mm");
    op_measure(res, "b_mm", meas_distance(p[0], p[2]), "mm");
    return text_catf(&res->json, e, "\"at_ras\": [%.6g, %.6g, %.6g], "
                     "\"a_ras\": [%.6g, %.6g, %.6g], \"b_ras\": [%.6g, %.6g, %.6g]", p[0][0],
                     p[0][1], p[0][2], p[1][0], p[1][1], p[1][2], p[2][0], p[2][1], p[2][2]);
}

OP_DECLARE(measure_angle) = {
    .name = "measure_angle",
    .summary = "angle in degrees at --at between the rays to --a and --b",
    .usage = "FILE",
    .details = "Voxel indices go through the file's index-to-patient matrix; the angle is\n"
               "taken in patient mm.  doc/volumetrics.md",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_VOLUME,
    .res = OPR_MEASURES,
    .flags = OP_SUBCMD,
    .run = run,
    .min_pos = 1,
    .max_pos = OP_MAX_POS,
};
