#include "pix.h"

#include <math.h>
#include <string.h>

#include "alloc.h"

const uint8_t PIX_OUTSIDE_RGB[3] = { 0, 0, 96 };

Pix *
pix_new(int w, int h, int nc, Err *e)
{
    if (w < 1 || h < 1 || w > IMG_DIM_MAX || h > IMG_DIM_MAX || (nc != 1 && nc != 3)) {
        err_set(e, ERR_RANGE, "raster %dx%dx%d is out of range", w, h, nc);
        return NULL;
    }
    Pix *p = alloc_zero(1, sizeof *p, "raster header", e);
    if (!p) {
        return NULL;
    }
    p->data = alloc_zero((size_t)w * (size_t)h * (size_t)nc, 1, "raster", e);
    if (!p->data) {
        alloc_free(p);
        return NULL;
    }
    p->w = w;
    p->h = h;
    p->nc = nc;
    return p;
}

void
pix_free(Pix *p)
{
    if (p) {
        alloc_free(p->data);
        alloc_free(p);
    }
}

uint8_t
pix_map(double v, double lo, double scale)
{
    double t = (v - lo) * scale;
    if (!(t > 0.0)) {
        return 0;
    }
    if (t >= 255.0) {
        return 255;
    }
    return (uint8_t)lrint(t);
}

Pix *
pix_from_img(const Img *im, double lo, double hi, Err *e)
{
    size_t n = (size_t)im->w * (size_t)im->h;
    bool any_nan = false;
    for (size_t i = 0; i < n * (size_t)im->nc && !any_nan; i++) {
        any_nan = isnan(im->data[i]);
    }
    int nc = (im->nc == 3 || any_nan) ? 3 : 1;
    Pix *p = pix_new(im->w, im->h, nc, e);
    if (!p) {
        return NULL;
    }
    double scale = (hi > lo) ? 255.0 / (hi - lo) : 1e30;
    for (size_t i = 0; i < n; i++) {
        const float *s = im->data + i * (size_t)im->nc;
        uint8_t *d = p->data + i * (size_t)nc;
        if (im->nc == 1) {
            if (isnan(s[0])) {
                memcpy(d, PIX_OUTSIDE_RGB, 3);
            } else {
                uint8_t g = pix_map(s[0], lo, scale);
                memset(d, g, (size_t)nc);
            }
        } else {
            if (isnan(s[0]) || isnan(s[1]) || isnan(s[2])) {
                memcpy(d, PIX_OUTSIDE_RGB, 3);
            } else {
                for (int c = 0; c < 3; c++) {
                    d[c] = pix_map(s[c], lo, scale);
                }
            }
        }
    }
    return p;
}
