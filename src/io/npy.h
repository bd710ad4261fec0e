/* npy.h - NumPy .npy files and .npz archives (zip files of .npy members).
 *
 * Layer: io.  .npy format versions 1.0, 2.0 and 3.0: the "\x93NUMPY" magic,
 * a header length (2 bytes in 1.0, 4 in 2.0/3.0, at most 64 KiB) and a Python
 * dict literal with 'descr', 'fortran_order' and 'shape', parsed here.
 * Data types: |b1 (as uint8), |u1, |i1, i2, u2, i4, u4, f4, f8 in either byte
 * order (swapped to the host's); 64-bit integers, complex, strings, objects
 * and structured types are refused with ERR_UNSUPPORTED naming the descr.
 * Shapes of 2 or 3 axes (leading axes of size 1 are dropped).  C order: the
 * last axis varies fastest, so x = shape[-1], y = shape[-2], z = shape[-3]
 * (an array indexed [z][y][x]); a fortran_order array is transposed on
 * read so that it too shows as numpy shows it (x = the last axis).
 * NumPy keeps no geometry: the volume gets the convention of
 * 2-D files (img2d.h): ijk_to_ras = diag(-1, -1, 1), 1 mm, VOL_XFORM_NONE, so
 * the default axial view shows each [y][x] plane as stored, row 0 at the top.
 * .npz: the zip is parsed here (ZIP64 end record and extra fields included);
 * members stored (method 0) or deflated (8), the CRC-32 checked, the output
 * never more than the size the central directory promises.
 */
#ifndef ANAMICA_NPY_H
#define ANAMICA_NPY_H

#include <stdbool.h>

#include "../core/err.h"
#include "../core/vol.h"

/* True for the "\x93NUMPY" magic, or a zip whose first member's name ends
 * in ".npy". */
bool npy_probe(const char *path);

/* Reads a .npy file, or member `member` of an .npz archive ("arr_0.npy";
 * "arr_0" also matches it).  member NULL = the first .npy member of an
 * .npz; for a plain .npy file member must be NULL. */
int npy_read(Vol **out, const char *path, const char *member, Err *e);

#endif
