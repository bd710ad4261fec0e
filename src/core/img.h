/* img.h - 2-D float image with pixel spacing and its place in the patient.
 *
 * Layer: core.  Every 2-D thing anamica computes -- an orthogonal, oblique or
 * curved section, a rendering, a loaded PNG -- is an Img, so 2-D operations
 * chain.  Samples are float (NaN = "outside the volume"), `nc` channels per
 * pixel (1 grey, 3 RGB), row 0 is the top row as displayed, x runs left to
 * right.  When has_pos is set, pixel (x, y) lies at org + x*ux + y*uy in
 * patient RAS+ mm, so a point picked on the image maps back into the volume.
 * edge[] holds the orientation letters shown at the left, right, top and
 * bottom edges ("" when unknown).
 * Ownership: single owner; img_free(NULL) is a no-op.
 */
#ifndef ANAMICA_IMG_H
#define ANAMICA_IMG_H

#include <stdbool.h>
#include <stddef.h>

#include "err.h"

enum { IMG_EDGE_LEFT, IMG_EDGE_RIGHT, IMG_EDGE_TOP, IMG_EDGE_BOTTOM, IMG_EDGE_COUNT };

/* Largest image side: bigger than any screen or slice, small enough that
 * w*h*nc floats never overflow size_t arithmetic. */
#define IMG_DIM_MAX 65535

typedef struct Img {
    int w, h, nc;
    float *data;            /* owned: w*h*nc floats, pixel-interleaved */
    double spacing[2];      /* mm per pixel along x and y; 0 = unknown */
    bool has_pos;
    double org[3], ux[3], uy[3];
    char edge[IMG_EDGE_COUNT][4];
} Img;

/* New zero-filled image; NULL + e when sizes are out of range or memory runs out. */
Img *img_new(int w, int h, int nc, Err *e);
/* As img_new with the samples left uninitialised, for outputs that write
 * every sample (zero-filling a 4 MiB image costs as much as zooming it). */
Img *img_new_uninit(int w, int h, int nc, Err *e);
void img_free(Img *im);

/* A deep copy (data and metadata). */
Img *img_dup(const Img *im, Err *e);

static inline float *
img_px(Img *im, int x, int y)
{
    return im->data + ((size_t)y * (size_t)im->w + (size_t)x) * (size_t)im->nc;
}

static inline float
img_get(const Img *im, int x, int y, int c)
{
    return im->data[((size_t)y * (size_t)im->w + (size_t)x) * (size_t)im->nc + (size_t)c];
}

/* Range of finite samples (both NaN if there are none). */
void img_range(const Img *im, double *lo, double *hi);

#endif
