/* img2d.h - 2-D image files (PNG, PGM) as one-slice volumes, and volumes
 * built from a stack of 2-D slices.
 *
 * Layer: io.  PNG through libpng: 8- and 16-bit grey (kept as uint8 /
 * uint16), palette (expanded; a grey palette stays grey), RGB/RGBA (turned
 * into luminance, Rec. 601 weights, since volumes are scalar).  PGM: P5 with
 * maxval < 256 (uint8) or < 65536 (uint16, big-endian as the format says),
 * and P2 (ASCII).  A 2-D file has no patient orientation, so it gets the
 * one DICOM's default axial image has: +i toward the patient's Left, +j
 * Posterior (ijk_to_ras = diag(-sx, -sy, sz)), which the default
 * (radiological) axial display shows exactly as stored: row 0 at the top.
 * A stack: files sorted in natural order ("s2" before "s10"), all the same
 * size and kind, slice spacing given by the caller (mm, default 1).
 */
#ifndef ANAMICA_IMG2D_H
#define ANAMICA_IMG2D_H

#include <stdbool.h>

#include "../core/err.h"
#include "../core/vol.h"

bool img2d_probe(const char *path);   /* PNG or PGM magic */
int img2d_read(Vol **out, const char *path, Err *e);

/* Natural-order comparison of two file names (digits compared as numbers). */
int img2d_natural_cmp(const char *a, const char *b);

/* Builds a volume from n 2-D files (sorted here in natural order) or, when
 * n == 1 and paths[0] is a folder, from every PNG/PGM in it. */
int img2d_stack_read(Vol **out, const char *const *paths, int n, double slice_mm, Err *e);

#endif
