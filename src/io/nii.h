/* nii.h - NIfTI-1 reader and writer (.nii, .nii.gz, .hdr/.img pairs).
 *
 * Layer: io.  Reads every datatype anamica stores (uint8, int8, int16,
 * uint16, int32, uint32, float32, float64), either byte order (detected from
 * sizeof_hdr), header extensions (vox_offset > 352), scl_slope/scl_inter,
 * and the orientation: sform when sform_code > 0, else qform (with qfac)
 * when qform_code > 0, else pixdim only.  4-D files: one frame is read
 * (frame 0 by default); n_frames tells how many there are.
 * Writes .nii, .nii.gz and .hdr (+ .img beside it) with the volume's native
 * type and scaling, qform and sform both set from ijk_to_ras, atomically.
 */
#ifndef ANAMICA_NII_H
#define ANAMICA_NII_H

#include <stdbool.h>

#include "../core/err.h"
#include "../core/vol.h"

/* True if the file looks like NIfTI-1 (by name or by its 348-byte header). */
bool nii_probe(const char *path);

/* Reads frame `frame` (0-based; -1 means 0) into a new volume. */
int nii_read(Vol **out, const char *path, int frame, Err *e);

/* Writes v; the format follows the name (.nii, .nii.gz, .hdr, .img). */
int nii_write(const char *path, const Vol *v, Err *e);

/* As nii_write, big-endian when big_endian (for round-trip tests). */
int nii_write_ex(const char *path, const Vol *v, bool big_endian, Err *e);

#endif
