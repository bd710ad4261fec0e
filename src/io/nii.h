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

/* True if the file looks like NIfTI-1: by name (.nii, .nii.gz, .hdr, .hdr.gz,
 * .img, .img.gz) or by sizeof_hdr = 348 (either byte order) at offset 0. */
bool nii_probe(const char *path);

/* Reads frame `frame` (0-based; -1 means 0) into a new volume (*out = NULL on
 * failure).  path may name a .nii(.gz), a .hdr(.gz) or an .img(.gz); for a pair
 * the other file is found beside it.  Sets v->n_frames, v->frame, v->format and
 * v->descrip.  A slope of 0 or non-finite means no scaling.  A singular or
 * non-finite sform/qform falls back to the next method.  Errors: ERR_FORMAT
 * (malformed, truncated, corrupt gzip), ERR_UNSUPPORTED (NIfTI-2, complex/RGB/
 * 64-bit integer types, more than 4 dimensions), ERR_RANGE (frame out of
 * range), ERR_NOMEM (too big), ERR_IO (missing file). */
int nii_read(Vol **out, const char *path, int frame, Err *e);

/* Writes v in host byte order; the layout follows the name: .hdr/.img (+ .gz)
 * write a pair, anything else a single file (gzip when it ends in .gz).  The
 * samples are written bit-exact in their native type; slope and inter are
 * stored as float32 (NIfTI-1 has no wider field).  A volume with
 * xform VOL_XFORM_NONE gets qform_code = sform_code = 0 and pixdim only. */
int nii_write(const char *path, const Vol *v, Err *e);

/* As nii_write, big-endian when big_endian (for round-trip tests). */
int nii_write_ex(const char *path, const Vol *v, bool big_endian, Err *e);

#endif
