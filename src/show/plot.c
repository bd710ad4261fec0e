#include "plot.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../core/draw.h"

static const uint8_t plot_colours[][3] = {
    { 0, 90, 200 },   { 220, 80, 0 },   { 0, 150, 60 },  { 200, 0, 120 },
    { 120, 80, 200 }, { 140, 100, 40 }, { 0, 160, 170 }, { 100, 100, 100 },
};
static const uint8_t plot_black[3] = { 0, 0, 0 }, plot_white[3] = { 255, 255, 255 };
static const uint8_t plot_grid_rgb[3] = { 225, 225, 225 }, plot_text_rgb[3] = { 30, 30, 30 };

const uint8_t *
plot_palette(int i)
{
    int n = (int)(sizeof plot_colours / sizeof plot_colours[0]);
    return plot_colours[((i % n) + n) % n];
}

void
plot_init(Plot *p)
{
    memset(p, 0, sizeof *p);
    p->xmin = p->xmax = p->ymin = p->ymax = NAN;
    p->grid = true;
}

int
plot_add(Plot *p, const char *name, const double *x, const double *y, int n, PlotStyle style,
         Err *e)
{
    if (p->n >= PLOT_SERIES_MAX) {
        return err_set(e, ERR_RANGE, "plot: at most %d series", PLOT_SERIES_MAX);
    }
    if (n < 1 || !y || (unsigned)style >= PLOT_STYLE_COUNT) {
        return err_set(e, ERR_RANGE, "plot: a series needs at least one value and a known "
                       "style");
    }
    PlotSeries *s = &p->s[p->n];
    s->name = name;
    s->x = x;
    s->y = y;
    s->n = n;
    s->style = style;
    memcpy(s->rgb, plot_palette(p->n), 3);
    p->n++;
    return ERR_OK;
}

/* ---- ticks and labels ----------------------------------------------------- */

int
plot_ticks(double lo, double hi, int max_ticks, bool log, double *ticks, int cap, double *step)
{
    int n = 0;
    max_ticks = max_ticks < 2 ? 2 : max_ticks;
    if (!(hi > lo) || !isfinite(lo) || !isfinite(hi) || (log && !(lo > 0))) {
        *step = 0;
        return 0;
    }
    if (log) {
        double a = log10(lo), b = log10(hi);
        double d0 = floor(a + 1e-9), d1 = ceil(b - 1e-9);
        int decades = (int)(d1 - d0);
        int k = 1;
        while (decades / k > max_ticks) {
            k++;
        }
        *step = k;
        /* fewer than three powers of ten inside: 2 and 5 times them as well */
        static const double sub2[] = { 1, 2, 5 };
        int inside = (int)(floor(b + 1e-9) - ceil(a - 1e-9)) + 1;
        int nsub = inside < 3 && k == 1 ? 3 : 1;
        for (double d = d0; d <= d1 && n < cap; d += k) {
            for (int j = 0; j < nsub && n < cap; j++) {
                double v = sub2[j] * pow(10, d);
                if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) {
                    ticks[n++] = v;
                }
            }
        }
        return n;
    }
    double raw = (hi - lo) / max_ticks;
    double mag = pow(10, floor(log10(raw)));
    double f = raw / mag;
    double s = (f <= 1 ? 1 : (f <= 2 ? 2 : (f <= 2.5 ? 2.5 : (f <= 5 ? 5 : 10)))) * mag;
    *step = s;
    double t0 = ceil(lo / s - 1e-9);
    for (double k = t0; k * s <= hi + s * 1e-9 && n < cap; k++) {
        double v = k * s;
        ticks[n++] = fabs(v) < s * 1e-9 ? 0.0 : v;
    }
    return n;
}

void
plot_tick_label(char *buf, size_t n, double v, double step, bool log)
{
    double a = fabs(v);
    if (v == 0) {
        snprintf(buf, n, "0");
        return;
    }
    int dec = 0;
    if (!log && step > 0) {
        double d = -floor(log10(step) + 1e-9);
        /* 2.5 x 10^k needs one more decimal than 10^k */
        double m = step / pow(10, -d);
        dec = (int)(d + (fabs(m - 2.5) < 1e-6 ? 1 : 0));
        dec = dec < 0 ? 0 : dec;
    }
    if (a >= 1e6 || (a < 1e-3 && !(step >= 1e-3)) || dec > 4) {
        /* mantissa and exponent without "+" and leading zeros: 1.5e6, 2e-5 */
        int ex = (int)floor(log10(a) + 1e-9);
        double m = v / pow(10, ex);
        char mb[32];
        snprintf(mb, sizeof mb, "%.2f", m);
        char *z = mb + strlen(mb) - 1;
        while (*z == '0') {
            *z-- = '\0';
        }
        if (*z == '.') {
            *z = '\0';
        }
        snprintf(buf, n, "%se%d", mb, ex);
        return;
    }
    if (log) {
        snprintf(buf, n, "%.*f", a < 1 ? (int)ceil(-log10(a) - 1e-9) : 0, v);
        return;
    }
    snprintf(buf, n, "%.*f", dec, v);
}

/* ---- drawing helpers -------------------------------------------------------- */

typedef struct PlotArea {
    int x0, y0, w, h;       /* plot rectangle in pixels (inside the frame) */
    double xl, xh, yl, yh;  /* axis ranges (log10 of them on log axes) */
    bool xlog, ylog;
} PlotArea;

static double
plot_tx(const PlotArea *a, double v)
{
    double t = a->xlog ? (v > 0 ? log10(v) : NAN) : v;
    return a->x0 + (t - a->xl) / (a->xh - a->xl) * (a->w - 1);
}

static double
plot_ty(const PlotArea *a, double v)
{
    double t = a->ylog ? (v > 0 ? log10(v) : NAN) : v;
    return a->y0 + a->h - 1 - (t - a->yl) / (a->yh - a->yl) * (a->h - 1);
}

/* Clips the segment to the plot rectangle (Liang-Barsky) and draws it. */
static void
plot_seg(Pix *p, const PlotArea *a, double x0, double y0, double x1, double y1,
         const uint8_t rgb[3], int thick)
{
    if (!isfinite(x0) || !isfinite(y0) || !isfinite(x1) || !isfinite(y1)) {
        return;
    }
    double t0 = 0, t1 = 1, dx = x1 - x0, dy = y1 - y0;
    double pv[4] = { -dx, dx, -dy, dy };
    double qv[4] = { x0 - a->x0, a->x0 + a->w - 1 - x0, y0 - a->y0, a->y0 + a->h - 1 - y0 };
    for (int i = 0; i < 4; i++) {
        if (pv[i] == 0) {
            if (qv[i] < 0) {
                return;
            }
        } else {
            double r = qv[i] / pv[i];
            if (pv[i] < 0) {
                t0 = r > t0 ? r : t0;
            } else {
                t1 = r < t1 ? r : t1;
            }
        }
    }
    if (t0 > t1) {
        return;
    }
    int ax = (int)lround(x0 + t0 * dx), ay = (int)lround(y0 + t0 * dy);
    int bx = (int)lround(x0 + t1 * dx), by = (int)lround(y0 + t1 * dy);
    draw_line(p, ax, ay, bx, by, rgb);
    if (thick > 1) {
        /* the second stroke beside the first, across the line's direction */
        int ox = fabs(dy) > fabs(dx) ? 1 : 0, oy = 1 - ox;
        int ax2 = ax + ox, bx2 = bx + ox, ay2 = ay + oy, by2 = by + oy;
        if (ax2 < a->x0 + a->w && bx2 < a->x0 + a->w && ay2 < a->y0 + a->h
            && by2 < a->y0 + a->h) {
            draw_line(p, ax2, ay2, bx2, by2, rgb);
        }
    }
}

/* Text turned a quarter counterclockwise (reads upwards); (x, y) is the
 * bottom-left of the turned text, i.e. where the baseline starts. */
static void
plot_text_up(Pix *p, int x, int y, const char *s, int scale, const uint8_t rgb[3])
{
    for (int i = 0; s[i]; i++) {
        for (int row = 0; row < DRAW_GLYPH_H; row++) {
            for (int col = 0; col < DRAW_GLYPH_W; col++) {
                if (draw_glyph_pixel((unsigned char)s[i], col, row)) {
                    int px = x + row * scale;
                    int py = y - (i * DRAW_CELL_W + col + 1) * scale;
                    draw_rect_fill(p, px, py + 1, scale, scale, rgb);
                }
            }
        }
    }
}

static bool
plot_bins(const PlotSeries *s)
{
    return s->style == PLOT_STEPS || s->style == PLOT_BARS;
}

static double
plot_xval(const PlotSeries *s, int i)
{
    return s->x ? s->x[i] : i;
}

/* Data range of the usable values along one axis. */
static void
plot_range(const Plot *p, bool yaxis, double *lo, double *hi)
{
    bool lg = yaxis ? p->ylog : p->xlog;
    double a = INFINITY, b = -INFINITY;
    for (int k = 0; k < p->n; k++) {
        const PlotSeries *s = &p->s[k];
        int m = yaxis ? s->n : s->n + (plot_bins(s) ? 1 : 0);
        for (int i = 0; i < m; i++) {
            double v = yaxis ? s->y[i] : plot_xval(s, i);
            if (isfinite(v) && (!lg || v > 0)) {
                a = v < a ? v : a;
                b = v > b ? v : b;
            }
        }
        if (yaxis && plot_bins(s) && !lg) {
            a = a > 0 ? 0 : a; /* bars stand on zero */
            b = b < 0 ? 0 : b;
        }
    }
    *lo = a;
    *hi = b;
}

static void
plot_fix_range(double *lo, double *hi, bool lg, bool pad)
{
    if (!(*lo <= *hi)) {
        *lo = lg ? 1 : 0;
        *hi = lg ? 10 : 1;
        return;
    }
    if (*lo == *hi) {
        if (lg) {
            *lo /= 2, *hi *= 2;
        } else {
            double d = *lo == 0 ? 1 : fabs(*lo) * 0.1;
            *lo -= d, *hi += d;
        }
        return;
    }
    if (pad && !lg) {
        double d = (*hi - *lo) * 0.04;
        *hi += d;
        if (*lo != 0) {
            *lo -= d;
        }
    }
}

int
plot_render(Pix **out, const Plot *p, int w, int h, Err *e)
{
    *out = NULL;
    if (w < 120 || h < 80 || w > 16384 || h > 16384) {
        return err_set(e, ERR_RANGE, "plot: %dx%d is too small or too large (120x80 .. "
                       "16384x16384)", w, h);
    }
    int sc = (w >= 720 && h >= 480) ? 2 : 1;
    int cw = DRAW_CELL_W * sc, th = draw_text_height(sc), gap = 3 * sc, tick = 3 * sc;
    /* ranges */
    double xl, xh, yl, yh;
    plot_range(p, false, &xl, &xh);
    plot_range(p, true, &yl, &yh);
    plot_fix_range(&xl, &xh, p->xlog, false);
    plot_fix_range(&yl, &yh, p->ylog, true);
    if (!isnan(p->xmin)) {
        xl = p->xmin;
    }
    if (!isnan(p->xmax)) {
        xh = p->xmax;
    }
    if (!isnan(p->ymin)) {
        yl = p->ymin;
    }
    if (!isnan(p->ymax)) {
        yh = p->ymax;
    }
    if (!(xh > xl) || !(yh > yl) || !isfinite(xl) || !isfinite(xh) || !isfinite(yl)
        || !isfinite(yh) || (p->xlog && !(xl > 0)) || (p->ylog && !(yl > 0))) {
        return err_set(e, ERR_RANGE, "plot: axis range x %g..%g, y %g..%g is empty or not "
                       "positive on a log axis", xl, xh, yl, yh);
    }
    /* y ticks first: their labels set the left margin */
    double yt[PLOT_TICKS_MAX], xt[PLOT_TICKS_MAX], ystep, xstep;
    char lab[24];
    bool has_title = p->title && p->title[0], has_xl = p->xlabel && p->xlabel[0];
    bool has_yl = p->ylabel && p->ylabel[0];
    int top = gap + (has_title ? th + 2 * gap : 0);
    int bottom = tick + gap + th + gap + (has_xl ? th + gap : 0);
    int ph_est = h - top - bottom;
    int nyt = plot_ticks(yl, yh, ph_est / (th * 3 + 1), p->ylog, yt, PLOT_TICKS_MAX, &ystep);
    int ylw = 0;
    for (int i = 0; i < nyt; i++) {
        plot_tick_label(lab, sizeof lab, yt[i], ystep, p->ylog);
        int lw = draw_text_width(lab, sc);
        ylw = lw > ylw ? lw : ylw;
    }
    int left = gap + (has_yl ? th + gap : 0) + ylw + gap + tick;
    int right = gap + 3 * cw;
    PlotArea a = { left, top, w - left - right, h - top - bottom, xl, xh, yl, yh, p->xlog,
                   p->ylog };
    if (a.w < 40 || a.h < 30) {
        return err_set(e, ERR_RANGE, "plot: %dx%d leaves no room for the plot area", w, h);
    }
    if (p->xlog) {
        a.xl = log10(xl), a.xh = log10(xh);
    }
    if (p->ylog) {
        a.yl = log10(yl), a.yh = log10(yh);
    }
    /* x labels are up to ~7 characters: keep two cells between them */
    int nxt = plot_ticks(xl, xh, a.w / (9 * cw), p->xlog, xt, PLOT_TICKS_MAX, &xstep);
    Pix *px = pix_new(w, h, 3, e);
    if (!px) {
        return ERR_NOMEM;
    }
    memset(px->data, 255, (size_t)w * (size_t)h * 3);
    /* grid and ticks */
    for (int i = 0; i < nyt; i++) {
        int y = (int)lround(plot_ty(&a, yt[i]));
        if (p->grid) {
            draw_line(px, a.x0 + 1, y, a.x0 + a.w - 2, y, plot_grid_rgb);
        }
        draw_rect_fill(px, a.x0 - 1 - tick, y - (sc - 1) / 2, tick, sc, plot_black);
        plot_tick_label(lab, sizeof lab, yt[i], ystep, p->ylog);
        int lw = draw_text_width(lab, sc);
        int ty = y - th / 2;
        ty = ty < 0 ? 0 : (ty + th > h ? h - th : ty);
        draw_text(px, a.x0 - 1 - tick - gap - lw, ty, lab, sc, plot_text_rgb);
    }
    int last_end = -1000;
    for (int i = 0; i < nxt; i++) {
        int x = (int)lround(plot_tx(&a, xt[i]));
        if (p->grid) {
            draw_line(px, x, a.y0 + 1, x, a.y0 + a.h - 2, plot_grid_rgb);
        }
        draw_rect_fill(px, x - (sc - 1) / 2, a.y0 + a.h, sc, tick, plot_black);
        plot_tick_label(lab, sizeof lab, xt[i], xstep, p->xlog);
        int lw = draw_text_width(lab, sc);
        int lx = x - lw / 2;
        lx = lx + lw > w - 1 ? w - 1 - lw : lx;
        if (lx > last_end + cw) {
            /* a label that would touch its neighbour is left out */
            draw_text(px, lx, a.y0 + a.h + tick + gap, lab, sc, plot_text_rgb);
            last_end = lx + lw;
        }
    }
    /* series, clipped to the plot area */
    for (int k = 0; k < p->n; k++) {
        const PlotSeries *s = &p->s[k];
        int thick = sc;
        if (plot_bins(s)) {
            double base = p->ylog ? yl : (yl > 0 ? yl : (yh < 0 ? yh : 0));
            double by = plot_ty(&a, base), prev = NAN;
            for (int i = 0; i < s->n; i++) {
                double xa = plot_tx(&a, plot_xval(s, i)), xb = plot_tx(&a, plot_xval(s, i + 1));
                double yv = plot_ty(&a, s->y[i]);
                if (!isfinite(yv)) {
                    yv = by; /* no count to show: drawn at the base line */
                }
                if (s->style == PLOT_BARS && isfinite(xa) && isfinite(xb)) {
                    double top_y = yv < a.y0 ? a.y0 : yv, bot_y = by > a.y0 + a.h - 1
                                   ? a.y0 + a.h - 1 : by;
                    int ix0 = (int)lround(xa), ix1 = (int)lround(xb);
                    ix0 = ix0 < a.x0 ? a.x0 : ix0;
                    ix1 = ix1 > a.x0 + a.w ? a.x0 + a.w : ix1;
                    int bw = ix1 - ix0 - (ix1 - ix0 >= 4 ? 1 : 0);
                    uint8_t fill[3];
                    for (int c = 0; c < 3; c++) {
                        fill[c] = (uint8_t)((s->rgb[c] * 3 + 255) / 4);
                    }
                    draw_rect_fill(px, ix0, (int)lround(top_y), bw,
                                   (int)lround(bot_y - top_y) + 1, fill);
                }
                plot_seg(px, &a, xa, isfinite(prev) ? prev : by, xa, yv, s->rgb, 1);
                plot_seg(px, &a, xa, yv, xb, yv, s->rgb, thick);
                prev = yv;
            }
            if (s->n > 0) {
                double xe = plot_tx(&a, plot_xval(s, s->n));
                plot_seg(px, &a, xe, prev, xe, by, s->rgb, 1);
            }
            continue;
        }
        bool lines = s->style == PLOT_LINES || s->style == PLOT_LINESPOINTS;
        bool pts = s->style == PLOT_POINTS || s->style == PLOT_LINESPOINTS;
        double lx = NAN, ly = NAN;
        for (int i = 0; i < s->n; i++) {
            double x = plot_tx(&a, plot_xval(s, i)), y = plot_ty(&a, s->y[i]);
            if (lines && isfinite(lx) && isfinite(x) && isfinite(y)) {
                plot_seg(px, &a, lx, ly, x, y, s->rgb, thick);
            }
            if (pts && isfinite(x) && isfinite(y) && x >= a.x0 && x < a.x0 + a.w && y >= a.y0
                && y < a.y0 + a.h) {
                int r = sc + 1;
                draw_rect_fill(px, (int)lround(x) - r / 2 - (sc - 1), (int)lround(y) - r / 2
                               - (sc - 1), r + sc - 1, r + sc - 1, s->rgb);
            }
            lx = x;
            ly = y;
        }
    }
    /* frame over the data, then the words */
    draw_rect(px, a.x0 - 1, a.y0 - 1, a.w + 2, a.h + 2, plot_black);
    if (has_title) {
        int tw = draw_text_width(p->title, sc);
        int tx = a.x0 + (a.w - tw) / 2;
        tx = tx < gap ? gap : tx;
        draw_text(px, tx, gap, p->title, sc, plot_black);
    }
    if (has_xl) {
        int tw = draw_text_width(p->xlabel, sc);
        draw_text(px, a.x0 + (a.w - tw) / 2, h - gap - th, p->xlabel, sc, plot_text_rgb);
    }
    if (has_yl) {
        int tw = draw_text_width(p->ylabel, sc);
        int by = a.y0 + (a.h + tw) / 2;
        by = by > h - 1 ? h - 1 : by;
        plot_text_up(px, gap, by, p->ylabel, sc, plot_text_rgb);
    }
    int named = 0, namew = 0;
    for (int k = 0; k < p->n; k++) {
        if (p->s[k].name && p->s[k].name[0]) {
            named++;
            int lw = draw_text_width(p->s[k].name, sc);
            namew = lw > namew ? lw : namew;
        }
    }
    if (named >= 2) {
        int sw = 4 * cw, rowh = th + gap;
        int bw = gap + sw + gap + namew + gap, bh = gap + named * rowh;
        int bx = a.x0 + a.w - bw - gap, by = a.y0 + gap;
        draw_rect_fill(px, bx, by, bw, bh, plot_white);
        draw_rect(px, bx, by, bw, bh, plot_text_rgb);
        int row = 0;
        for (int k = 0; k < p->n; k++) {
            const PlotSeries *s = &p->s[k];
            if (!s->name || !s->name[0]) {
                continue;
            }
            int ry = by + gap + row * rowh;
            if (s->style == PLOT_BARS) {
                draw_rect_fill(px, bx + gap, ry, sw, th, s->rgb);
            } else {
                draw_rect_fill(px, bx + gap, ry + th / 2 - (sc - 1) / 2, sw, sc, s->rgb);
                if (s->style == PLOT_POINTS || s->style == PLOT_LINESPOINTS) {
                    draw_rect_fill(px, bx + gap + sw / 2 - sc, ry + th / 2 - sc, 2 * sc + 1,
                                   2 * sc + 1, s->rgb);
                }
            }
            draw_text(px, bx + gap + sw + gap, ry, s->name, sc, plot_text_rgb);
            row++;
        }
    }
    *out = px;
    return ERR_OK;
}
