/* op_measure.h - what the `measure` operations share (op_measure_pts.c). */
#ifndef ANAMICA_OP_MEASURE_H
#define ANAMICA_OP_MEASURE_H

#include "op.h"

/* Bounds of the point fields: voxel indices (fractions, and positions
 * outside the volume, allowed) and patient mm. */
#define OPM_IJK_MAX 1e6
#define OPM_RAS_MAX 1e7

/* The patient-mm position of point `name`: --NAME in voxel indices (patient
 * mm with --ras), or --NAME-ras in patient mm; exactly one of them must be
 * given (ERR_USAGE otherwise). */
int opm_point(const OpArgs *a, const Vol *v, const char *name, double ras[3], Err *e);
/* Appends printf text to the owned string *s (NULL at first); ERR_NOMEM. */
int opm_cat(char **s, Err *e, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

#endif
