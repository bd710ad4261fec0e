/* ui_view.c - what a window shows: slice views with the linked crosshair,
 * and images fitted into their window at its real pixel size. */
#include <math.h>
#include <string.h>

#include "../alg/oslice.h"
#include "../alg/zoom.h"
#include "../core/draw.h"
#include "../alg/rast.h"
#include "../show/plot.h"
#include "ui_int.h"

/* Physical height of a raster pixel over its width: 1 for sixel, about 1
 * for half-block cells (a cell is roughly twice as tall as wide). */
static double
ui_view_px_aspect(const Ui *ui)
{
    if (ui->gfx != UI_GFX_CELLS) {
        return 1.0;
    }
    return (ui->caps.cell_h / 2.0) / (double)ui->caps.cell_w;
}

/* Draws im into the raster r, centred and as large as fits, keeping its
 * physical aspect.  Gives where it landed: r pixel = off + img pixel * scale. */
static int
ui_view_fit(const Ui *ui, Pix *r, const Img *im, double lo, double hi, double off[2],
            double scale[2])
{
    Err e;
    double sx = im->spacing[0] > 0 ? im->spacing[0] : 1.0;
    double sy = im->spacing[1] > 0 ? im->spacing[1] : 1.0;
    double wmm = im->w * sx, hmm = im->h * sy, asp = ui_view_px_aspect(ui);
    double k = fmax(wmm / r->w, hmm / (r->h * asp));   /* mm per raster pixel, across */
    int ow = (int)fmax(1, floor(wmm / k)), oh = (int)fmax(1, floor(hmm / (k * asp)));
    ow = ow > r->w ? r->w : ow;
    oh = oh > r->h ? r->h : oh;
    Img *z = NULL;
    if (zoom_bilinear(&z, im, ow, oh, &e)) {
        return ERR_NOMEM;
    }
    Pix *p = pix_from_img(z, lo, hi, &e);
    img_free(z);
    if (!p) {
        return ERR_NOMEM;
    }
    int x0 = (r->w - ow) / 2, y0 = (r->h - oh) / 2;
    for (int y = 0; y < oh; y++) {
        for (int x = 0; x < ow; x++) {
            const uint8_t *s = p->data + ((size_t)y * (size_t)ow + (size_t)x) * (size_t)p->nc;
            uint8_t *d = r->data + ((size_t)(y + y0) * (size_t)r->w + (size_t)(x + x0)) * 3;
            for (int c = 0; c < 3; c++) {
                d[c] = s[p->nc == 3 ? c : 0];
            }
        }
    }
    pix_free(p);
    off[0] = x0;
    off[1] = y0;
    scale[0] = (double)ow / im->w;
    scale[1] = (double)oh / im->h;
    return ERR_OK;
}

/* Pixel coordinates of patient point p on slice image im. */
static void
ui_view_to_pixel(const Img *im, const double p[3], double *x, double *y)
{
    double d[3] = { p[0] - im->org[0], p[1] - im->org[1], p[2] - im->org[2] };
    double uu = im->ux[0] * im->ux[0] + im->ux[1] * im->ux[1] + im->ux[2] * im->ux[2];
    double vv = im->uy[0] * im->uy[0] + im->uy[1] * im->uy[1] + im->uy[2] * im->uy[2];
    *x = (d[0] * im->ux[0] + d[1] * im->ux[1] + d[2] * im->ux[2]) / uu;
    *y = (d[0] * im->uy[0] + d[1] * im->uy[1] + d[2] * im->uy[2]) / vv;
}

/* The slice a slice window shows now (through the crosshair). */
Img *
ui_view_slice(Ui *ui, const UiWin *w)
{
    Err e;
    Img *im = NULL;
    int va = oslice_voxel_axis(ui->vol, (OsliceAxis)w->axis);
    oslice_extract(&im, ui->vol, (OsliceAxis)w->axis, ui->cross[va], OSLICE_RADIOLOGICAL, &e);
    return im;
}

bool
ui_view_cross_px(Ui *ui, const UiWin *w, int *x, int *y)
{
    if (!ui->vol || w->kind != UIW_SLICE) {
        return false;
    }
    Img *im = ui_view_slice(ui, w);
    if (!im) {
        return false;
    }
    double ijk[3] = { (double)ui->cross[0], (double)ui->cross[1], (double)ui->cross[2] }, p[3];
    double fx, fy;
    vol_index_to_ras(ui->vol, ijk, p);
    ui_view_to_pixel(im, p, &fx, &fy);
    *x = (int)lround(fx);
    *y = (int)lround(fy);
    img_free(im);
    return true;
}

/* A plot drawn at the window's size: at its true pixels for sixel, at
 * screen pixels and then averaged down to half-block cells otherwise. */
static void
ui_view_plot(Ui *ui, UiWin *w, Pix *r)
{
    Err e;
    Plot pl;
    plot_init(&pl);
    pl.title = w->title;
    pl.xlabel = w->plot_xlabel;
    pl.ylabel = w->plot_ylabel;
    if (plot_add(&pl, w->plot_y2 ? "region 1" : NULL, w->plot_x, w->plot_y, w->plot_n,
                 (PlotStyle)w->plot_style, &e)
        || (w->plot_y2 && plot_add(&pl, "region 2", w->plot_x, w->plot_y2, w->plot_n,
                                   (PlotStyle)w->plot_style, &e))) {
        return;
    }
    int pw = ui->gfx == UI_GFX_SIXEL ? r->w : r->w * ui->caps.cell_w;
    int ph = ui->gfx == UI_GFX_SIXEL ? r->h : r->h * ui->caps.cell_h / 2;
    Pix *p = NULL;
    if (plot_render(&p, &pl, pw, ph, &e)) {
        return;
    }
    for (int y = 0; y < r->h; y++) {
        for (int x = 0; x < r->w; x++) {
            int sx = (int)((x + 0.5) * p->w / r->w), sy = (int)((y + 0.5) * p->h / r->h);
            const uint8_t *s = p->data + ((size_t)sy * (size_t)p->w + (size_t)sx) * (size_t)p->nc;
            uint8_t *d = r->data + ((size_t)y * (size_t)r->w + (size_t)x) * 3;
            for (int c = 0; c < 3; c++) {
                d[c] = s[p->nc == 3 ? c : 0];
            }
        }
    }
    pix_free(p);
}

/* Makes the window's raster and sends it to the terminal. */
void
ui_view_draw(Ui *ui, UiWin *w)
{
    static const uint8_t green[3] = { 0, 230, 90 }, yellow[3] = { 255, 220, 0 };
    static const uint8_t black[3] = { 0, 0, 0 };
    int cw, ch;
    Pix *r = ui_win_raster(ui, w, &cw, &ch);
    if (!r) {
        return;
    }
    if (w->kind == UIW_SURFACE && w->mesh) {
        /* rendered at exactly the window's pixels, framed by the volume's box */
        Err e;
        RastScene sc;
        RastMesh rm = { w->mesh, { 225, 205, 180 }, NULL };
        rast_scene_default(&sc);
        sc.meshes = &rm;
        sc.n_meshes = 1;
        sc.view.az = w->az;
        sc.view.el = w->el;
        sc.view.zoom = w->zoom > 0 ? w->zoom : 1;
        sc.view.w = r->w;
        sc.view.h = ui->gfx == UI_GFX_CELLS ? r->h : r->h;
        Img *im = NULL;
        if (rast_render(&im, &sc, NULL, &e) == ERR_OK) {
            Pix *p = pix_from_img(im, 0, 255, &e);
            if (p && p->nc == 3 && p->w == r->w && p->h == r->h) {
                memcpy(r->data, p->data, (size_t)r->w * (size_t)r->h * 3);
            }
            pix_free(p);
        }
        img_free(im);
        ui_gfx_put(ui, r, w->y + 1, w->x + 1);
        pix_free(r);
        return;
    }
    if (w->kind == UIW_PLOT) {
        ui_view_plot(ui, w, r);
        ui_gfx_put(ui, r, w->y + 1, w->x + 1);
        pix_free(r);
        return;
    }
    Img *im = NULL;
    double lo = w->lo, hi = w->hi;
    bool own = false;
    if (w->kind == UIW_SLICE && ui->vol) {
        im = ui_view_slice(ui, w);
        own = true;
        lo = ui->lo;
        hi = ui->hi;
    } else {
        im = w->img;
    }
    double off[2], sc[2];
    if (im && ui_view_fit(ui, r, im, lo, hi, off, sc) == ERR_OK) {
        w->px_w = r->w;
        w->px_h = r->h;
        w->fit_off[0] = off[0];
        w->fit_off[1] = off[1];
        w->fit_sc[0] = sc[0];
        w->fit_sc[1] = sc[1];
        if (w->kind == UIW_IMAGE && ui->wins[ui->focus] == w) {
            /* the cursor, for probes and picks */
            int rx = (int)lround(off[0] + (w->cx + 0.5) * sc[0] - 0.5);
            int ry = (int)lround(off[1] + (w->cy + 0.5) * sc[1] - 0.5);
            int arm = ui->gfx == UI_GFX_SIXEL ? 6 : 1;
            draw_line(r, rx - arm, ry, rx + arm, ry, green);
            draw_line(r, rx, ry - arm, rx, ry + arm, green);
        }
        if (w->kind == UIW_SLICE) {
            double ijk[3] = { (double)ui->cross[0], (double)ui->cross[1], (double)ui->cross[2] };
            double p[3], x, y;
            vol_index_to_ras(ui->vol, ijk, p);
            ui_view_to_pixel(im, p, &x, &y);
            int rx = (int)lround(off[0] + (x + 0.5) * sc[0] - 0.5);
            int ry = (int)lround(off[1] + (y + 0.5) * sc[1] - 0.5);
            int x0 = (int)off[0], x1 = (int)(off[0] + im->w * sc[0]) - 1;
            int y0 = (int)off[1], y1 = (int)(off[1] + im->h * sc[1]) - 1;
            int gap = ui->gfx == UI_GFX_SIXEL ? 6 : 1;
            draw_line(r, x0, ry, rx - gap, ry, green);
            draw_line(r, rx + gap, ry, x1, ry, green);
            draw_line(r, rx, y0, rx, ry - gap, green);
            draw_line(r, rx, ry + gap, rx, y1, green);
            if (ui->gfx == UI_GFX_SIXEL && r->w >= 96 && r->h >= 96) {
                int th = draw_text_height(1);
                const char *l = im->edge[IMG_EDGE_LEFT], *rt = im->edge[IMG_EDGE_RIGHT];
                const char *t = im->edge[IMG_EDGE_TOP], *b = im->edge[IMG_EDGE_BOTTOM];
                draw_text_halo(r, x0 + 2, (y0 + y1 - th) / 2, l, 1, yellow, black);
                draw_text_halo(r, x1 - 2 - draw_text_width(rt, 1), (y0 + y1 - th) / 2, rt, 1,
                               yellow, black);
                draw_text_halo(r, (x0 + x1 - draw_text_width(t, 1)) / 2, y0 + 2, t, 1, yellow,
                               black);
                draw_text_halo(r, (x0 + x1 - draw_text_width(b, 1)) / 2, y1 - 2 - th, b, 1,
                               yellow, black);
            }
        }
    }
    ui_gfx_put(ui, r, w->y + 1, w->x + 1);
    pix_free(r);
    if (own) {
        img_free(im);
    }
}
