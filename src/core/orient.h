/* orient.h - anatomical orientation of a volume's axes, from its matrix.
 *
 * Layer: core.  Axis codes follow the "toward" convention of NIfTI tools
 * (nibabel, FSL): "RAS" means +i points toward the patient's Right, +j
 * Anterior, +k Superior.  DICOM/ITK "LPS" is the same convention, so an
 * identity-direction MetaImage reads as LPS.  Letters: R/L (x), A/P (y),
 * S/I (z) in anamica's RAS+ patient frame.
 */
#ifndef ANAMICA_ORIENT_H
#define ANAMICA_ORIENT_H

#include "mat.h"

/* The voxel axis that best follows each patient axis (0 = x/R-L, 1 = y/A-P,
 * 2 = z/S-I) and whether that voxel axis points toward + (R, A, S): +1, or
 * toward - : -1.  The assignment is a permutation chosen to maximise the
 * summed |direction cosine|, so near-oblique scans still map one to one. */
void orient_axis_map(const Mat4 *ijk_to_ras, int axis_of[3], int sign_of[3]);

/* Three letters plus NUL, e.g. "RAS", "LPS", "LAS". */
void orient_codes(const Mat4 *ijk_to_ras, char out[4]);

/* The letter of the direction d (RAS+ vector): the dominant component,
 * e.g. (-1, 0.1, 0) -> 'L'.  '?' for a zero vector. */
char orient_letter(const double d[3]);

/* Largest angle (degrees) between a voxel axis and its patient axis: 0 for a
 * scan aligned with the patient, > 0 for an oblique one. */
double orient_obliquity_deg(const Mat4 *ijk_to_ras);

#endif
