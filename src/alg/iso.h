/* iso.h - isosurfaces: topologically correct marching cubes.
 *
 * Layer: alg.  iso_extract() builds the surface {value = level} of a volume
 * as an indexed triangle mesh in patient mm (Mesh, src/core/mesh.h):
 *   - a sample is inside when value >= level, everywhere (corner signs, the
 *     face and interior decisions and the crossing positions all use this
 *     one rule), so samples equal to the level never open holes; crossings
 *     are kept strictly inside their edge (1/512 of it from either end),
 *     so no two vertices coincide;
 *   - every edge crossing is computed once and shared (no cracks); faces
 *     are decided by the asymptotic decider, the interior of each cell by
 *     the exact topology of the trilinear interpolant (iso_tables.h), so the
 *     mesh is a closed, oriented 2-manifold wherever the surface does not
 *     leave the box, with no duplicate and no degenerate triangles;
 *   - triangles are counter-clockwise seen from outside (normals point from
 *     inside to outside, i.e. down the gradient); vertex normals are the
 *     trilinearly interpolated central-difference gradient, mapped through
 *     the index-to-patient matrix (a mirroring matrix flips the winding);
 *   - parallel over z-slabs (par_run), two passes: count, then write into
 *     an exactly sized mesh (peak memory: the output plus small per-thread
 *     buffers); cancellable through Progress (2 units per cell layer).
 * doc/iso.md has the method, the proofs and the measurements.
 */
#ifndef ANAMICA_ISO_H
#define ANAMICA_ISO_H

#include <stddef.h>

#include "../core/err.h"
#include "../core/mesh.h"
#include "../core/progress.h"
#include "../core/vol.h"

typedef struct IsoOpts {
    double level;
    size_t box0[3], box1[3];  /* inclusive voxel index box; box1 = 0,0,0 means the whole volume */
    int step;                 /* 1 = full, 2, 3... preview (every step-th sample) */
    int threads;              /* 0 = all cores */
} IsoOpts;

/* level 0, whole volume, step 1, all cores. */
void iso_opts_default(IsoOpts *o);

/* The default isovalue when none is given ("from the histogram"): a quarter
 * of the way from the 30th to the 99th percentile of the values, between the
 * background and the bright tissue (a skin-like value on CT and MR).  The
 * viewer and the command line both take it from here, so they agree. */
#define ISO_LEVEL_RULE "a quarter of the way from the 30th to the 99th percentile"
int iso_level_auto(Vol *v, double *level, Err *e);

/* out inited by the caller (mesh_init); on error it is left empty.  A level
 * outside the values gives an empty mesh (not an error); so does a box with
 * fewer than 2 samples along an axis.  Errors: ERR_RANGE (level not finite,
 * box outside the volume, step < 1, spacing not positive, matrix singular),
 * ERR_NOMEM, ERR_CANCELLED. */
int iso_extract(Mesh *out, Vol *v, const IsoOpts *o, Progress *pg, Err *e);

/* Where the crossing of an edge lies, as the fraction from its inside end:
 * g_in >= 0 > g_out, clamped to [ISO_T_MIN, 1 - ISO_T_MIN]. */
#define ISO_T_MIN (1.0 / 512.0)
static inline double
iso_cross_t(double g_in, double g_out)
{
    double t = g_in / (g_in - g_out);
    t = t > ISO_T_MIN ? t : ISO_T_MIN;       /* NaN lands here too */
    return t < 1.0 - ISO_T_MIN ? t : 1.0 - ISO_T_MIN;
}

#endif
