/* dcm.h - DICOM Part 10 reader: single files and series in a folder.
 *
 * Layer: io.  Uncompressed transfer syntaxes: Explicit VR Little Endian
 * (1.2.840.10008.1.2.1), Implicit VR Little Endian (1.2.840.10008.1.2), and
 * files without a meta header that start with implicit-LE group 0008.
 * Compressed syntaxes (JPEG, JPEG-LS, JPEG 2000, RLE, deflate) and Explicit
 * VR Big Endian are refused with an error that names the syntax.
 * A series: every DICOM file in the folder with the most common Series
 * Instance UID and the same Rows/Columns, sorted by Image Position (Patient)
 * projected on the slice normal (cross product of the Image Orientation
 * rows); slice spacing from the positions (Slice Thickness if only one).
 * Pixel Representation, Bits Allocated 8/16, Rescale Slope/Intercept
 * (applied through the volume's slope/inter), Pixel Spacing.  Orientation is
 * converted from DICOM's LPS to anamica's RAS.
 */
#ifndef ANAMICA_DCM_H
#define ANAMICA_DCM_H

#include <stdbool.h>

#include "../core/err.h"
#include "../core/vol.h"

/* True if the file has the DICM magic at offset 128 (or starts like a raw
 * implicit-LE data set). */
bool dcm_probe(const char *path);

int dcm_read_file(Vol **out, const char *path, Err *e);
int dcm_read_series(Vol **out, const char *dir, Err *e);

#endif
