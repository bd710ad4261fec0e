/* oslice.h - orthogonal slices shown the right way round.
 *
 * Layer: alg.  Cuts a plane of voxels (no resampling) perpendicular to the
 * voxel axis that best follows the chosen patient axis, and orders its
 * pixels by the patient frame, not by the storage order, so that a file
 * stored left-right flipped (with a matching matrix) shows the same picture.
 * Conventions (screen x to the right, screen y down):
 *   axial     top A, bottom P; radiological: patient R on screen left (as seen
 *             from the feet), neurological: patient R on screen right;
 *   coronal   top S, bottom I; R on the left (radiological) or right;
 *   sagittal  top S, bottom I; A on the left (the face looks left), both.
 * Radiological is the default, as on scanner consoles and PACS.
 * The edge letters in the Img are computed from the true pixel directions.
 */
#ifndef ANAMICA_OSLICE_H
#define ANAMICA_OSLICE_H

#include "../core/err.h"
#include "../core/img.h"
#include "../core/vol.h"

typedef enum { OSLICE_AXIAL, OSLICE_CORONAL, OSLICE_SAGITTAL, OSLICE_COUNT } OsliceAxis;
typedef enum { OSLICE_RADIOLOGICAL, OSLICE_NEUROLOGICAL, OSLICE_CONV_COUNT } OsliceConv;

const char *oslice_axis_name(OsliceAxis a);
/* OSLICE_COUNT for an unknown name; accepts "axial", "coronal", "sagittal"
 * and the short forms "ax", "cor", "sag". */
OsliceAxis oslice_axis_from_name(const char *name);

/* The voxel axis (0, 1, 2) cut across, and the number of slices along it. */
int oslice_voxel_axis(const Vol *v, OsliceAxis a);
long oslice_count(const Vol *v, OsliceAxis a);

/* Extracts slice `index` (a voxel index along oslice_voxel_axis, 0-based)
 * as a float image of the scaled values, with pixel spacing, the patient
 * position of every pixel (has_pos) and the edge letters. */
int oslice_extract(Img **out, Vol *v, OsliceAxis a, long index, OsliceConv conv, Err *e);

#endif
