/* mat.h - 4x4 affine matrices (row-major, double) for index <-> patient maps.
 *
 * Layer: core.  A point p (column vector, homogeneous) maps to M p.  The
 * patient frame in anamica is NIfTI's RAS+, in mm: +x = toward the patient's
 * Right, +y = Anterior, +z = Superior.  DICOM's LPS is converted on read.
 */
#ifndef ANAMICA_MAT_H
#define ANAMICA_MAT_H

#include <stdbool.h>

typedef struct Mat4 {
    double m[4][4];
} Mat4;

void mat4_identity(Mat4 *out);
void mat4_mul(Mat4 *out, const Mat4 *a, const Mat4 *b);          /* out = a * b */
bool mat4_invert(Mat4 *out, const Mat4 *a);                       /* false if singular */
void mat4_apply(double out[3], const Mat4 *a, const double p[3]); /* affine point */
void mat4_apply_dir(double out[3], const Mat4 *a, const double d[3]); /* no translation */

/* Length of column c (0..2) of the 3x3 part: the voxel spacing along axis c. */
double mat4_col_norm(const Mat4 *a, int c);

/* True if every entry is finite and the 3x3 part is non-singular. */
bool mat4_is_valid_affine(const Mat4 *a);

#endif
