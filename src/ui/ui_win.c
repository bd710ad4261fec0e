/* ui_win.c - result windows: adding, closing, tiling, and the raster that
 * fills a window's content area at its true pixel size. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/alloc.h"
#include "../core/mesh.h"
#include "../job/sched.h"
#include "../ops/op.h"
#include "ui.h"

UiWin *
ui_win_add(Ui *ui, UiWinKind kind, const char *title)
{
    if (ui->n_wins >= UI_MAX_WINS) {
        snprintf(ui->status, sizeof ui->status, "too many windows: close one (x) first");
        return NULL;
    }
    UiWin *w = calloc(1, sizeof *w);
    if (!w) {
        snprintf(ui->status, sizeof ui->status, "out of memory");
        return NULL;
    }
    w->kind = kind;
    snprintf(w->title, sizeof w->title, "%s", title);
    w->dirty = true;
    w->axis = -1;
    w->wid = ++ui->next_wid;
    ui->wins[ui->n_wins++] = w;
    ui->focus = ui->n_wins - 1;
    ui->relayout = true;
    return w;
}

void
ui_win_focus(Ui *ui, const UiWin *w)
{
    for (int i = 0; i < ui->n_wins; i++) {
        if (ui->wins[i] == w) {
            ui->focus = i;
        }
    }
}

void
ui_win_close(Ui *ui, int idx)
{
    if (idx < 0 || idx >= ui->n_wins) {
        return;
    }
    if (ui->wins[idx]->ren_job && ui->sched) {
        sched_cancel_id(ui->sched, ui->wins[idx]->ren_job); /* nobody wants its picture */
    }
    img_free(ui->wins[idx]->img);
    free(ui->wins[idx]->plot_x);
    free(ui->wins[idx]->plot_y);
    free(ui->wins[idx]->plot_y2);
    free(ui->wins[idx]->plan);
    if (ui->wins[idx]->rargs) {
        op_args_free(ui->wins[idx]->rargs);
        free(ui->wins[idx]->rargs);
    }
    if (ui->wins[idx]->mesh) {
        mesh_done(ui->wins[idx]->mesh);
        free(ui->wins[idx]->mesh);
    }
    free(ui->wins[idx]);
    memmove(ui->wins + idx, ui->wins + idx + 1,
            (size_t)(ui->n_wins - idx - 1) * sizeof ui->wins[0]);
    ui->n_wins--;
    if (ui->focus >= ui->n_wins) {
        ui->focus = ui->n_wins - 1;
    }
    ui->relayout = true;
}

void
ui_layout(Ui *ui, int rows, int cols)
{
    for (int i = 0; i < ui->n_wins; i++) {
        UiWin *w = ui->wins[i];
        if (ui->zoomed && w->wid == ui->zoomed && !w->stowed) {
            /* the zoomed window alone, on the whole area; the others hidden */
            for (int k = 0; k < ui->n_wins; k++) {
                ui->wins[k]->w = ui->wins[k]->h = 0;
            }
            w->y = 1;
            w->x = 0;
            w->h = rows - 3;
            w->w = cols;
            w->dirty = true;
            return;
        }
    }
    ui->zoomed = 0;
    int n = 0;
    for (int i = 0; i < ui->n_wins; i++) {
        n += !ui->wins[i]->stowed;
    }
    if (n == 0) {
        return;
    }
    /* menu bar on row 0, tray and status on the last two rows */
    int top = 1, area_h = rows - 3, area_w = cols;
    int gc = n <= 3 ? n : (int)ceil(sqrt((double)n));
    int gr = (n + gc - 1) / gc;
    int k = 0;
    for (int i = 0; i < ui->n_wins; i++) {
        UiWin *w = ui->wins[i];
        if (w->stowed) {
            continue;
        }
        int r = k / gc, c = k % gc;
        int in_row = (r == gr - 1) ? n - r * gc : gc;   /* the last row may have fewer */
        w->y = top + r * area_h / gr;
        w->h = top + (r + 1) * area_h / gr - w->y;
        w->x = c * area_w / in_row;
        w->w = (c + 1) * area_w / in_row - w->x;
        w->dirty = true;
        k++;
    }
}

bool
ui_win_px(const Ui *ui, const UiWin *w, int *pw, int *ph)
{
    int cw = w->w - 2, ch = w->h - 2;
    if (cw < 1 || ch < 1) {
        return false;
    }
    if (ui->gfx == UI_GFX_SIXEL) {
        *pw = cw * ui->caps.cell_w;
        *ph = ch * ui->caps.cell_h;
        *pw = *pw > ui->max_px_w ? ui->max_px_w : *pw;
        *ph = *ph > ui->max_px_h ? ui->max_px_h : *ph;
    } else {
        *pw = cw;
        *ph = 2 * ch;
    }
    return true;
}

Pix *
ui_win_raster(Ui *ui, UiWin *w, int *cells_w, int *cells_h)
{
    Err e;
    int pw, ph;
    if (!ui_win_px(ui, w, &pw, &ph)) {
        return NULL;
    }
    *cells_w = w->w - 2;
    *cells_h = w->h - 2;
    return pix_new(pw, ph, 3, &e);
}
