#include "rot.h"

#include <string.h>

int
rot_quarter(Img **out, const Img *in, int k, Err *e)
{
    *out = NULL;
    k = ((k % 4) + 4) % 4;
    int w = in->w, h = in->h, nc = in->nc;
    int ow = k % 2 ? h : w, oh = k % 2 ? w : h;
    Img *o = img_new(ow, oh, nc, e);
    if (!o) {
        return ERR_NOMEM;
    }
    /* out(x', y') = in(sx, sy) with sx = ax + bx*x' + cx*y' (likewise sy) */
    int ax, bx, cx, ay, by, cy;
    switch (k) {
    case 0:
        ax = 0, bx = 1, cx = 0, ay = 0, by = 0, cy = 1;
        break;
    case 1:
        ax = w - 1, bx = 0, cx = -1, ay = 0, by = 1, cy = 0;
        break;
    case 2:
        ax = w - 1, bx = -1, cx = 0, ay = h - 1, by = 0, cy = -1;
        break;
    default:
        ax = 0, bx = 0, cx = 1, ay = h - 1, by = -1, cy = 0;
        break;
    }
    /* tiles keep both the reads and the writes within a few cache lines */
    enum { T = 32 };
    for (int ty = 0; ty < oh; ty += T) {
        for (int tx = 0; tx < ow; tx += T) {
            int ey = ty + T < oh ? ty + T : oh, ex = tx + T < ow ? tx + T : ow;
            for (int y = ty; y < ey; y++) {
                float *d = img_px(o, tx, y);
                for (int x = tx; x < ex; x++) {
                    int sx = ax + bx * x + cx * y, sy = ay + by * x + cy * y;
                    const float *s = in->data + ((size_t)sy * (size_t)w + (size_t)sx) * nc;
                    for (int c = 0; c < nc; c++) {
                        *d++ = s[c];
                    }
                }
            }
        }
    }
    /* position: org + sx*ux + sy*uy, written in x', y' */
    o->has_pos = in->has_pos;
    for (int i = 0; i < 3; i++) {
        o->org[i] = in->org[i] + ax * in->ux[i] + ay * in->uy[i];
        o->ux[i] = bx * in->ux[i] + by * in->uy[i];
        o->uy[i] = cx * in->ux[i] + cy * in->uy[i];
    }
    o->spacing[0] = k % 2 ? in->spacing[1] : in->spacing[0];
    o->spacing[1] = k % 2 ? in->spacing[0] : in->spacing[1];
    /* which input edge ends up at each output edge (left, right, top, bottom) */
    static const int from[4][IMG_EDGE_COUNT] = {
        { IMG_EDGE_LEFT, IMG_EDGE_RIGHT, IMG_EDGE_TOP, IMG_EDGE_BOTTOM },
        { IMG_EDGE_TOP, IMG_EDGE_BOTTOM, IMG_EDGE_RIGHT, IMG_EDGE_LEFT },
        { IMG_EDGE_RIGHT, IMG_EDGE_LEFT, IMG_EDGE_BOTTOM, IMG_EDGE_TOP },
        { IMG_EDGE_BOTTOM, IMG_EDGE_TOP, IMG_EDGE_LEFT, IMG_EDGE_RIGHT },
    };
    for (int j = 0; j < IMG_EDGE_COUNT; j++) {
        memcpy(o->edge[j], in->edge[from[k][j]], sizeof o->edge[j]);
    }
    *out = o;
    return ERR_OK;
}
