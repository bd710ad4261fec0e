/* dcm.h - DICOM Part 10 reader: single files and series in a folder.
 *
 * Layer: io.  Uncompressed transfer syntaxes: Explicit VR Little Endian
 * (1.2.840.10008.1.2.1), Implicit VR Little Endian (1.2.840.10008.1.2), and
 * files without a meta header that start with a group 0008 element (told
 * implicit or explicit by the VR bytes).  Compressed syntaxes (JPEG, JPEG-LS,
 * JPEG 2000, RLE, deflate) and Explicit VR Big Endian are refused with
 * ERR_UNSUPPORTED naming the syntax and its UID.  Sequences are skipped (all
 * tags used are top level), so Enhanced multi-frame geometry, which lives in
 * functional group sequences, is not read.
 *
 * Samples: greyscale only (Samples per Pixel 1, MONOCHROME1/2); Bits
 * Allocated 8/16/32 with Pixel Representation give the type (uint8 ...
 * int32); unused high bits (Bits Stored < Bits Allocated) are masked, or
 * sign-extended when signed.  Raw samples stay native; Rescale
 * Slope/Intercept go to v->slope/v->inter.  MONOCHROME1 (low = white) is
 * turned into MONOCHROME2 through the scaling, not the samples:
 * slope' = -slope, inter' = slope * (rawmin + rawmax) + inter over the Bits
 * Stored range, so an 8-bit raw r shows as 255 - r.
 *
 * Geometry: DICOM's LPS is converted to anamica's RAS.  With row cosine r
 * (direction of increasing i), column cosine c (increasing j), normal
 * n = r x c, Image Position P of slice k = 0 and Pixel Spacing
 * "dy\dx" (row spacing first):
 *     ijk_to_ras = diag(-1,-1,1) * [ r*dx | c*dy | n*dz | P ]
 * Without Image Orientation the axial default 1\0\0\0\1\0 is used; without
 * Pixel Spacing 1 mm; xform is VOL_XFORM_DICOM only when both Image
 * Orientation and Image Position exist (else VOL_XFORM_NONE).  A single
 * file's dz is Spacing Between Slices, else Slice Thickness, else 1 mm; the
 * frames of a multi-frame file become the k slices (n_frames stays 1).
 *
 * A series (dcm_read_series): every regular, non-hidden file of the folder
 * is probed; non-DICOM files and DICOM files without Pixel Data (DICOMDIR,
 * reports) are skipped, any other error in a Part 10 file fails the read.
 * The largest group by Series Instance UID is taken; its slices must agree
 * on Rows/Columns, bits, sign and orientation (else ERR_FORMAT naming the
 * file that differs).  Slices are sorted by Image Position projected on n,
 * so k increases along n; dz is the median gap between neighbours (uneven
 * gaps still load, with that median), and two slices at one position are an
 * error naming both files.  Without positions, slices are sorted by
 * Instance Number and dz is the single-file rule for the first slice.  If
 * the slices differ in slope/intercept the volume is float32 holding the
 * rescaled values (slope 1, inter 0).  format: "DICOM" or "DICOM series
 * (N files)"; descrip: "Modality: Series Description".
 */
#ifndef ANAMICA_DCM_H
#define ANAMICA_DCM_H

#include <stdbool.h>

#include "../core/err.h"
#include "../core/vol.h"

/* True if the file has the DICM magic at offset 128 (or starts like a bare
 * data set of group 0002/0008).  Reads at most 132 bytes. */
bool dcm_probe(const char *path);

/* Reads one file (all its frames).  *out is NULL on failure. */
int dcm_read_file(Vol **out, const char *path, Err *e);

/* Reads the largest series in folder dir.  *out is NULL on failure. */
int dcm_read_series(Vol **out, const char *dir, Err *e);

#endif
