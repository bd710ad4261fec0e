#include "zoom.h"

#include <math.h>

int
zoom_bilinear(Img **out, const Img *in, int w, int h, Err *e)
{
    *out = NULL;
    Img *o = img_new(w, h, in->nc, e);
    if (!o) {
        return ERR_NOMEM;
    }
    /* Centre-aligned mapping: output pixel centre (x + 0.5) sits at input
     * coordinate (x + 0.5) * in_w / w - 0.5. */
    double fx = (double)in->w / w, fy = (double)in->h / h;
    int nc = in->nc;
    for (int y = 0; y < h; y++) {
        double sy = (y + 0.5) * fy - 0.5;
        sy = sy < 0 ? 0 : (sy > in->h - 1 ? in->h - 1 : sy);
        int y0 = (int)sy, y1 = y0 + 1 < in->h ? y0 + 1 : y0;
        double ty = sy - y0;
        for (int x = 0; x < w; x++) {
            double sx = (x + 0.5) * fx - 0.5;
            sx = sx < 0 ? 0 : (sx > in->w - 1 ? in->w - 1 : sx);
            int x0 = (int)sx, x1 = x0 + 1 < in->w ? x0 + 1 : x0;
            double tx = sx - x0;
            float *d = img_px(o, x, y);
            for (int c = 0; c < nc; c++) {
                double a = img_get(in, x0, y0, c), b = img_get(in, x1, y0, c);
                double cc = img_get(in, x0, y1, c), dd = img_get(in, x1, y1, c);
                double top = a + (b - a) * tx, bot = cc + (dd - cc) * tx;
                /* 0 * NaN is NaN, so a NaN neighbour spreads as intended */
                d[c] = (float)(top + (bot - top) * ty);
            }
        }
    }
    o->spacing[0] = in->spacing[0] * fx;
    o->spacing[1] = in->spacing[1] * fy;
    o->has_pos = in->has_pos;
    for (int i = 0; i < 3; i++) {
        o->ux[i] = in->ux[i] * fx;
        o->uy[i] = in->uy[i] * fy;
        /* position of output pixel (0,0)'s centre */
        o->org[i] = in->org[i] + in->ux[i] * (0.5 * fx - 0.5) + in->uy[i] * (0.5 * fy - 0.5);
    }
    for (int k = 0; k < IMG_EDGE_COUNT; k++) {
        for (int c = 0; c < 4; c++) {
            o->edge[k][c] = in->edge[k][c];
        }
    }
    *out = o;
    return ERR_OK;
}

int
zoom_square_pixels(Img **out, const Img *in, Err *e)
{
    double sx = in->spacing[0], sy = in->spacing[1];
    if (!(sx > 0) || !(sy > 0) || fabs(sx - sy) <= 0.005 * (sx < sy ? sx : sy)) {
        *out = img_dup(in, e);
        return *out ? ERR_OK : ERR_NOMEM;
    }
    double s = sx < sy ? sx : sy;
    long w = lround(in->w * sx / s), h = lround(in->h * sy / s);
    if (w > IMG_DIM_MAX || h > IMG_DIM_MAX) {
        return err_set(e, ERR_RANGE, "square-pixel image would be %ldx%ld pixels", w, h);
    }
    return zoom_bilinear(out, in, (int)(w < 1 ? 1 : w), (int)(h < 1 ? 1 : h), e);
}
