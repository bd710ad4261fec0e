/* op_measure.h - what the `measure` operations share (op_measure_pts.c). */
#ifndef ANAMICA_OP_MEASURE_H
#define ANAMICA_OP_MEASURE_H

#include "../core/text.h"
#include "op.h"

/* Bounds of the point fields: voxel indices (fractions, and positions
 * outside the volume, allowed) and patient mm. */
#define OPM_IJK_MAX 1e6
#define OPM_RAS_MAX 1e7

/* The two fields of a point that opm_point reads: --NAME in voxel indices
 * (patient mm with --ras; the command line's) and --NAME-ras in patient mm
 * (what the viewer fills from its picks, `pick`). */
#define OPM_POINT_IJK(nm, hlp)                                                                  \
    { .name = nm, .kind = OPF_POINT, .dims = 3, .unit = "voxels", .min = -OPM_IJK_MAX,         \
      .max = OPM_IJK_MAX, .flags = OPF_CLI, .help = hlp }
#define OPM_POINT_RAS(nm, pk, hlp)                                                              \
    { .name = nm, .kind = OPF_POINT, .dims = 3, .unit = "mm", .min = -OPM_RAS_MAX,             \
      .max = OPM_RAS_MAX, .pick = pk, .help = hlp }

/* The patient-mm position of point `name`: --NAME in voxel indices (patient
 * mm with --ras), or --NAME-ras in patient mm; exactly one of them must be
 * given (ERR_USAGE otherwise). */
int opm_point(const OpArgs *a, const Vol *v, const char *name, double ras[3], Err *e);

#endif
