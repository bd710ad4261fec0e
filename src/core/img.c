#include "img.h"

#include <math.h>
#include <string.h>

#include "alloc.h"

static Img *
img_alloc(int w, int h, int nc, bool zero, Err *e)
{
    if (w < 1 || h < 1 || w > IMG_DIM_MAX || h > IMG_DIM_MAX) {
        err_set(e, ERR_RANGE, "image size %dx%d is out of range (1..%d)", w, h, IMG_DIM_MAX);
        return NULL;
    }
    if (nc != 1 && nc != 3) {
        err_set(e, ERR_RANGE, "image with %d channels: only 1 (grey) and 3 (RGB) exist", nc);
        return NULL;
    }
    Img *im = alloc_zero(1, sizeof *im, "image header", e);
    if (!im) {
        return NULL;
    }
    size_t n = (size_t)w * (size_t)h * (size_t)nc;
    im->data = zero ? alloc_zero(n, sizeof(float), "image", e)
                    : alloc_array(n, sizeof(float), "image", e);
    if (!im->data) {
        alloc_free(im);
        return NULL;
    }
    im->w = w;
    im->h = h;
    im->nc = nc;
    return im;
}

Img *
img_new(int w, int h, int nc, Err *e)
{
    return img_alloc(w, h, nc, true, e);
}

Img *
img_new_uninit(int w, int h, int nc, Err *e)
{
    return img_alloc(w, h, nc, false, e);
}

void
img_free(Img *im)
{
    if (im) {
        alloc_free(im->data);
        alloc_free(im);
    }
}

Img *
img_dup(const Img *im, Err *e)
{
    Img *c = img_new_uninit(im->w, im->h, im->nc, e);
    if (c) {
        float *data = c->data;
        *c = *im;
        c->data = data;
        memcpy(c->data, im->data, (size_t)im->w * (size_t)im->h * (size_t)im->nc * sizeof(float));
    }
    return c;
}

void
img_range(const Img *im, double *lo, double *hi)
{
    double a = INFINITY, b = -INFINITY;
    size_t n = (size_t)im->w * (size_t)im->h * (size_t)im->nc;
    for (size_t i = 0; i < n; i++) {
        double x = im->data[i];
        if (isfinite(x)) {
            a = x < a ? x : a;
            b = x > b ? x : b;
        }
    }
    if (a > b) {
        a = b = NAN;
    }
    *lo = a;
    *hi = b;
}
