/* contour.h - the contours file of `measure volume` (doc/volumetrics.md):
 *
 *   { "axis": "z",
 *     "contours": [ { "slice": 40, "points": [[x, y], [x, y], ...] }, ... ] }
 *
 * "axis" (optional, default "z") is the voxel axis the slices are taken along
 * ("x", "y" or "z", i.e. index i, j or k); "slice" is the index along it, and
 * the points are voxel indices along the two other axes in order (axis z: i, j;
 * axis y: i, k; axis x: j, k), fractions allowed.  Other keys are ignored.
 *
 * Layer: io (core only).  Never prints: every fault is ERR_FORMAT naming the
 * file and line.  Limits: CONTOUR_MAX_FILE bytes, CONTOUR_MAX contours,
 * CONTOUR_MAX_ONE points per contour, CONTOUR_MAX_POINTS in all, values nested
 * at most CONTOUR_MAX_DEPTH deep.  Thread safety: none needed (no state).
 */
#ifndef ANAMICA_CONTOUR_H
#define ANAMICA_CONTOUR_H

#include <stddef.h>

#include "../core/err.h"

#define CONTOUR_MAX_FILE (64u << 20)
#define CONTOUR_MAX 4096            /* = MEAS_MAX_CONTOURS */
#define CONTOUR_MAX_ONE 65536       /* = BSPLINE_MAX_POINTS */
#define CONTOUR_MAX_POINTS 4000000
#define CONTOUR_MAX_DEPTH 32

typedef struct ContourSlice {
    int slice;          /* index along the axis (not checked against a volume) */
    const double *xy;   /* 2n numbers x0, y0, x1, y1, ... (into Contours.pts) */
    int n;
} ContourSlice;

typedef struct Contours {
    int axis;           /* 0, 1, 2: x, y, z */
    int n;              /* >= 1 after a successful read */
    ContourSlice *c;    /* n (owned) */
    double *pts;        /* every point (owned) */
    size_t n_pts;
} Contours;

/* Parses len bytes of buf (name: the file named in messages) into ct.  On
 * an error ct is left empty (contour_free is still safe). */
int contour_parse(Contours *ct, const char *buf, size_t len, const char *name, Err *e);
/* Reads and parses the file at path (gzip allowed, as rfile_slurp). */
int contour_read(Contours *ct, const char *path, Err *e);
void contour_free(Contours *ct);

#endif
