/* dcmparse.h - DICOM data set parser (internal to dcm.c): header facts of one file.
 *
 * Layer: io.  Parses a whole file held in memory: the Part 10 preamble and
 * group 0002 meta header (explicit VR LE), or a bare implicit-LE data set
 * starting with group 0008; then the top-level elements of the data set up to
 * Pixel Data.  Sequences (defined or undefined length, nested up to
 * DCM_DEPTH_MAX) are skipped, since every tag anamica needs is top level.
 * Every length is checked against the bytes left.  Compressed and big-endian
 * transfer syntaxes are refused with ERR_UNSUPPORTED naming the syntax.
 * Strings copied out of the file have non-printable bytes replaced by '?'.
 */
#ifndef ANAMICA_DCMPARSE_H
#define ANAMICA_DCMPARSE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "../core/err.h"

#define DCM_DEPTH_MAX 32 /* sequence nesting limit */

typedef struct DcmInfo {
    char ts[68];             /* transfer syntax UID (guessed if the meta header lacks it) */
    bool explicit_vr;
    int rows, cols;          /* 0 when absent */
    int spp;                 /* Samples per Pixel; 1 when absent */
    int bits_alloc;          /* 0 when absent */
    int bits_stored;         /* = bits_alloc when absent */
    int high_bit;            /* -1 when absent */
    int pixel_rep;           /* 0 unsigned, 1 signed */
    long frames;             /* Number of Frames; 1 when absent */
    char photometric[20];    /* "MONOCHROME2" when absent */
    double slope, inter;     /* Rescale Slope/Intercept; 1 and 0 when absent */
    bool has_ps, has_thick, has_sbs, has_ipp, has_iop, has_instance;
    double ps[2];            /* Pixel Spacing: row spacing (along j), column spacing (along i) */
    double thick;            /* Slice Thickness, > 0 */
    double sbs;              /* Spacing Between Slices, > 0 */
    double ipp[3];           /* Image Position (Patient), LPS mm */
    double iop[6];           /* Image Orientation (Patient): row then column cosines */
    long instance;           /* Instance Number */
    char series_uid[68];
    char modality[20];
    char series_desc[68];
    bool has_pixels;
    size_t pixel_off;        /* offset of the Pixel Data value in the file */
    size_t pixel_len;        /* its length (checked against the file size) */
} DcmInfo;

/* True if the first len bytes of a file look like DICOM (DICM at 128, or a
 * bare data set starting with group 0002/0008).  8 bytes are enough for the
 * bare case, 132 for Part 10. */
bool dcm_detect(const uint8_t *b, size_t len);

/* Parses b[0..len) (the whole file) into info.  ERR_FORMAT for a file that
 * is not DICOM ("PATH: not a DICOM file ...") or is malformed, ERR_UNSUPPORTED
 * for a transfer syntax anamica cannot decode.  Does not check the image
 * attributes beyond their encoding (dcm.c does). */
int dcm_parse(const uint8_t *b, size_t len, const char *path, DcmInfo *info, Err *e);

#endif
