#include "out_text.h"

#include <math.h>

#include "../core/alloc.h"

/* xterm-256 index nearest to a grey level. */
static int
out_text_grey(int g)
{
    if (g < 4) {
        return 16;
    }
    if (g > 246) {
        return 231;
    }
    int k = (g - 8 + 5) / 10; /* greys 232..255 are 8, 18, ..., 238 */
    return 232 + (k < 0 ? 0 : (k > 23 ? 23 : k));
}

static int
out_text_rgb(const uint8_t *c)
{
    if (c[0] == c[1] && c[1] == c[2]) {
        return out_text_grey(c[0]);
    }
    int q[3];
    for (int i = 0; i < 3; i++) {
        q[i] = (c[i] < 48) ? 0 : (c[i] < 115 ? 1 : (c[i] - 35) / 40);
        q[i] = q[i] > 5 ? 5 : q[i];
    }
    return 16 + 36 * q[0] + 6 * q[1] + q[2];
}

/* Mean colour of the pixel block [x0,x1) x [y0,y1). */
static void
out_text_block(const Pix *p, double x0, double x1, double y0, double y1, uint8_t out[3])
{
    int ix0 = (int)x0, ix1 = (int)ceil(x1), iy0 = (int)y0, iy1 = (int)ceil(y1);
    ix1 = ix1 > p->w ? p->w : ix1;
    iy1 = iy1 > p->h ? p->h : iy1;
    ix1 = ix1 <= ix0 ? ix0 + 1 : ix1;
    iy1 = iy1 <= iy0 ? iy0 + 1 : iy1;
    double s[3] = { 0, 0, 0 };
    int n = 0;
    for (int y = iy0; y < iy1 && y < p->h; y++) {
        for (int x = ix0; x < ix1 && x < p->w; x++) {
            const uint8_t *d = p->data + ((size_t)y * (size_t)p->w + (size_t)x) * (size_t)p->nc;
            for (int c = 0; c < 3; c++) {
                s[c] += d[p->nc == 3 ? c : 0];
            }
            n++;
        }
    }
    for (int c = 0; c < 3; c++) {
        out[c] = (uint8_t)(n ? lround(s[c] / n) : 0);
    }
}

int
out_text_write(FILE *fp, const Pix *p, int max_cols, int max_rows, bool color, Err *e)
{
    if (max_cols < 1 || max_rows < 1) {
        return err_set(e, ERR_RANGE, "no room on the terminal for an image");
    }
    /* pixels per cell: square pixels, and a cell is about twice as tall as wide */
    double scale_x = (double)p->w / max_cols, scale_y = (double)p->h / (max_rows * 2.0);
    double s = scale_x > scale_y ? scale_x : scale_y;
    if (s < 1.0 / 8) {
        s = 1.0 / 8;
    }
    int cols = (int)ceil(p->w / s), rows = (int)ceil(p->h / (2.0 * s));
    cols = cols > max_cols ? max_cols : (cols < 1 ? 1 : cols);
    rows = rows > max_rows ? max_rows : (rows < 1 ? 1 : rows);
    static const char ramp[] = " .:-=+*#%@";
    for (int r = 0; r < rows; r++) {
        for (int c = 0; c < cols; c++) {
            double x0 = c * s, x1 = (c + 1) * s;
            if (color) {
                uint8_t top[3], bot[3];
                double y0 = r * 2.0 * s;
                out_text_block(p, x0, x1, y0, y0 + s, top);
                out_text_block(p, x0, x1, y0 + s, y0 + 2.0 * s, bot);
                fprintf(fp, "\033[38;5;%dm\033[48;5;%dm\xe2\x96\x80", out_text_rgb(top),
                        out_text_rgb(bot));
            } else {
                uint8_t m[3];
                out_text_block(p, x0, x1, r * 2.0 * s, (r + 1) * 2.0 * s, m);
                int g = (m[0] * 299 + m[1] * 587 + m[2] * 114) / 1000;
                fputc(ramp[g * (int)(sizeof ramp - 2) / 255], fp);
            }
        }
        fputs(color ? "\033[0m\n" : "\n", fp);
    }
    return ferror(fp) ? err_set(e, ERR_IO, "cannot write to the terminal") : ERR_OK;
}
