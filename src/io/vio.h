/* vio.h - one entry point for reading and writing volumes in any format.
 *
 * Layer: io.  vio_read() picks the reader from the path: a folder is a DICOM
 * series (or a stack of PNG/PGM slices when it holds no DICOM), raw flags
 * mean raw data, otherwise the file's name and first bytes decide (NIfTI,
 * MetaImage, DICOM, PNG, PGM).  vio_write() picks the writer from the name.
 * 2-D results (Img) are written as one-slice float volumes so their values
 * and spacing survive (vio_write_img).
 */
#ifndef ANAMICA_VIO_H
#define ANAMICA_VIO_H

#include <stdbool.h>

#include "../core/err.h"
#include "../core/img.h"
#include "../core/vol.h"
#include "raw.h"

typedef struct VioOpts {
    int frame;              /* 4-D files: frame to read (-1 = first) */
    const RawSpec *raw;     /* non-NULL: read as raw with this layout */
    double slice_mm;        /* stacks of 2-D files: slice spacing (<= 0: 1 mm) */
} VioOpts;

/* o may be NULL (defaults). */
int vio_read(Vol **out, const char *path, const VioOpts *o, Err *e);

/* n >= 2 paths make a stack of 2-D slices; n == 1 is vio_read. */
int vio_read_many(Vol **out, const char *const *paths, int n, const VioOpts *o, Err *e);

/* True if the name ends in a volume format anamica writes
 * (.nii, .nii.gz, .hdr, .mha, .mhd). */
bool vio_is_volume_name(const char *path);

int vio_write(const char *path, const Vol *v, Err *e);

/* Writes a grey Img as a one-slice float32 volume (.mha/.mhd/.nii/.nii.gz)
 * with its spacing and, when known, its patient position. */
int vio_write_img(const char *path, const Img *im, Err *e);

#endif
