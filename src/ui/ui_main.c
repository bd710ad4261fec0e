/* ui_main.c - the TUI's start, screen loop and keys. */
#include <curses.h>
#include <locale.h>
#include <math.h>
#include <poll.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../alg/oslice.h"
#include "../alg/pctl.h"
#include "../alg/vren.h"
#include "../core/orient.h"
#include "../io/vio.h"
#include "../show/out_png.h"
#include "ui_int.h"

#ifndef ANAMICA_KEYMAPS_DIR
#define ANAMICA_KEYMAPS_DIR "/usr/local/share/anamica/keymaps"
#endif

/* Keys that work whatever the script binds (it may rebind them first). */
/* The keys the viewer answers itself when the script leaves them unbound
 * (ui_key's switch); the help lists those not bound otherwise. */
static const struct {
    int ch;
    const char *name, *what;
} ui_builtin_keys[] = {
    { KEY_LEFT, "arrows", "move the crosshair / cursor in the focused window" },
    { KEY_NPAGE, "pgup pgdn", "previous / next slice in the focused view" },
    { '\t', "tab", "focus the next window" },
    { 'w', "w W l L", "narrower / wider window, lower / higher level" },
    { 's', "s", "stow the focused window in the tray; 1..9 brings one back" },
    { 'x', "x", "close the focused window" },
    { 'S', "S", "save the focused window as PNG (current folder)" },
    { '?', "? f1", "this help" },
    { KEY_F(10), "f10", "the menus" },
    { 'q', "q", "quit" },
};

static bool ui_bound(const Ui *ui, MenuContext ctx, KeyCode k);

/* Whether ctx's own bindings (not the global ones) bind k. */
static bool
ui_bound_in(const Ui *ui, MenuContext ctx, KeyCode k)
{
    for (int i = 0; i < ui->menu->n_binds; i++) {
        if (ui->menu->binds[i].ctx == ctx && ui->menu->binds[i].key == k) {
            return true;
        }
    }
    return false;
}

/* The help of context ctx, made from the bindings in force: the script's keys
 * of ctx, then its global keys and menu accelerators, then the built-in keys
 * the script leaves free.  Returns the line count. */
static int
ui_help_text(const Ui *ui, MenuContext ctx, char (*l)[120], int max)
{
    const Menu *m = ui->menu;
    int n = 0;
    snprintf(l[n++], sizeof l[0], "keys of %s windows (the menu script's bindings):",
             menu_context_name(ctx));
    for (int pass = 0; pass < 3 && n < max; pass++) {
        if (pass == 1 && n < max) {
            snprintf(l[n++], sizeof l[0], "everywhere:");
        }
        int count = pass == 2 ? m->n_entries : m->n_binds;
        for (int i = 0; i < count && n < max; i++) {
            KeyCode k;
            int op;
            const MenuArg *args;
            int n_args;
            if (pass < 2) {
                const MenuBind *b = &m->binds[i];
                MenuContext want = pass == 0 ? ctx : MENU_CTX_GLOBAL;
                if (b->ctx != want || (pass == 1 && ui_bound_in(ui, ctx, b->key))) {
                    continue; /* the context's own binding of the key wins */
                }
                k = b->key, op = b->op, args = b->args, n_args = b->n_args;
            } else {
                const MenuEntry *en = &m->entries[i];
                if (en->kind != MENU_ITEM || en->accel == KEYC_NONE) {
                    continue;
                }
                k = en->accel, op = en->op, args = en->args, n_args = en->n_args;
            }
            char kn[KEY_NAME_MAX], av[64] = "";
            key_to_name(k, kn, sizeof kn);
            size_t al = 0;
            for (int a = 0; a < n_args && al + 20 < sizeof av; a++) {
                al += (size_t)snprintf(av + al, sizeof av - al, " %s=%s", args[a].name,
                                       args[a].value);
            }
            snprintf(l[n++], sizeof l[0], "  %-10s %s%s: %s", kn, optable_ops[op].name, av,
                     optable_ops[op].help);
        }
    }
    if (n < max) {
        snprintf(l[n++], sizeof l[0], "built in:");
    }
    for (size_t i = 0; i < sizeof ui_builtin_keys / sizeof ui_builtin_keys[0] && n < max; i++) {
        if (!ui_bound(ui, ctx, ui_key_from_curses(ui_builtin_keys[i].ch))) {
            snprintf(l[n++], sizeof l[0], "  %-10s %s", ui_builtin_keys[i].name,
                     ui_builtin_keys[i].what);
        }
    }
    return n;
}

void
ui_log(const char *fmt, ...)
{
    /* ANAMICA_UI_LOG=FILE: keys and render jobs, for debugging terminals and tests */
    static FILE *log;
    static bool tried;
    if (!tried) {
        tried = true;
        const char *p = getenv("ANAMICA_UI_LOG");
        log = p ? fopen(p, "a") : NULL;
    }
    if (!log) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    vfprintf(log, fmt, ap);
    va_end(ap);
    fputc('\n', log);
    fflush(log);
}

static void
ui_status(Ui *ui, const char *fmt, const char *arg)
{
    snprintf(ui->status, sizeof ui->status, fmt, arg);
}

int
ui_open(Ui *ui, const char *path)
{
    Err e;
    Vol *v = NULL;
    if (vio_read(&v, path, NULL, &e)) {
        snprintf(ui->status, sizeof ui->status, "%s", e.msg);
        return ERR_IO;
    }
    if (ui->sched) {
        /* jobs may hold the old volume's bricks: let them finish first */
        sched_cancel_all(ui->sched);
        sched_wait_idle(ui->sched);
        ui_jobs_collect(ui);
    }
    vren_bricks_free(ui->bricks);
    ui->bricks = NULL;
    vol_unref(ui->vol);
    ui->vol = v;
    ui->range_vol = NULL;
    snprintf(ui->path, sizeof ui->path, "%s", path);
    for (int i = 0; i < 3; i++) {
        ui->cross[i] = (long)v->dim[i] / 2;
    }
    if (pctl_vol(v, 0.5, 99.5, &ui->lo, &ui->hi, &e) || !(ui->hi > ui->lo)) {
        ui->lo = 0;
        ui->hi = 1;
    }
    /* the three orthogonal views, linked through the crosshair */
    for (int i = ui->n_wins - 1; i >= 0; i--) {
        if (ui->wins[i]->kind == UIW_SLICE) {
            ui_win_close(ui, i);
        }
    }
    for (int a = 0; a < OSLICE_COUNT; a++) {
        UiWin *w = ui_win_add(ui, UIW_SLICE, oslice_axis_name((OsliceAxis)a));
        if (w) {
            w->axis = a;
        }
    }
    ui->focus = 0;
    char codes[4];
    orient_codes(&v->ijk_to_ras, codes);
    snprintf(ui->status, sizeof ui->status, "%s: %zux%zux%zu %s, %s", path, v->dim[0], v->dim[1],
             v->dim[2], vol_type_name(v->type), codes);
    /* what the reader had to say (uneven slices, a pixdim read by its
     * absolute value, an unknown spacing) is the first thing shown */
    if (v->warn[0] || !vol_spacing_known(v)) {
        snprintf(ui->status, sizeof ui->status, "WARNING %.100s: %.200s", path,
                 v->warn[0] ? v->warn : v->spacing_unknown);
    }
    return ERR_OK;
}

void
ui_relayout_now(Ui *ui)
{
    ui_layout(ui, LINES, COLS);
    ui->relayout = true;
}

void
ui_dirty_all(Ui *ui)
{
    for (int i = 0; i < ui->n_wins; i++) {
        ui->wins[i]->dirty = true;
    }
}

/* Moves the crosshair by (dx, dy) pixels of the focused slice view. */
void
ui_cross_move(Ui *ui, UiWin *w, int dx, int dy, int dslice)
{
    if (!ui->vol || w->kind != UIW_SLICE) {
        return;
    }
    Img *im = ui_view_slice(ui, w);
    if (!im) {
        return;
    }
    Mat4 inv;
    if (mat4_invert(&inv, &ui->vol->ijk_to_ras)) {
        double ijk[3] = { (double)ui->cross[0], (double)ui->cross[1], (double)ui->cross[2] };
        double p[3], q[3];
        vol_index_to_ras(ui->vol, ijk, p);
        for (int i = 0; i < 3; i++) {
            p[i] += dx * im->ux[i] + dy * im->uy[i];
        }
        mat4_apply(q, &inv, p);
        for (int i = 0; i < 3; i++) {
            long v = lround(q[i]);
            ui->cross[i] = v < 0 ? 0 : (v >= (long)ui->vol->dim[i] ? (long)ui->vol->dim[i] - 1 : v);
        }
    }
    if (dslice) {
        int va = oslice_voxel_axis(ui->vol, (OsliceAxis)w->axis);
        long v = ui->cross[va] + dslice;
        ui->cross[va] = v < 0 ? 0 : (v >= (long)ui->vol->dim[va] ? (long)ui->vol->dim[va] - 1 : v);
    }
    img_free(im);
    for (int i = 0; i < ui->n_wins; i++) {
        if (ui->wins[i]->kind == UIW_SLICE) {
            ui->wins[i]->dirty = true;
        }
    }
}

static void
ui_save_png(Ui *ui, UiWin *w)
{
    Err e;
    Img *im = w->kind == UIW_SLICE && ui->vol ? ui_view_slice(ui, w) : w->img;
    if (!im) {
        ui_status(ui, "%s: nothing to save", w->title);
        return;
    }
    static int n;
    char path[128];
    snprintf(path, sizeof path, "anamica-%s-%d.png", w->title, ++n);
    double lo = w->kind == UIW_SLICE ? ui->lo : w->lo, hi = w->kind == UIW_SLICE ? ui->hi : w->hi;
    Pix *p = pix_from_img(im, lo, hi, &e);
    if (p && out_png_write(path, p, "anamica (interactive)", &e) == ERR_OK) {
        ui_status(ui, "saved %s", path);
    } else {
        snprintf(ui->status, sizeof ui->status, "%s", e.msg);
    }
    pix_free(p);
    if (im != w->img) {
        img_free(im);
    }
}

static void
ui_window_level(Ui *ui, double dwidth, double dlevel)
{
    double c = 0.5 * (ui->lo + ui->hi), wd = ui->hi - ui->lo;
    wd *= dwidth;
    c += dlevel * wd;
    ui->lo = c - 0.5 * wd;
    ui->hi = c + 0.5 * wd;
    char buf[96];
    snprintf(buf, sizeof buf, "window %.4g .. %.4g", ui->lo, ui->hi);
    ui_status(ui, "%s", buf);
    for (int i = 0; i < ui->n_wins; i++) {
        ui->wins[i]->dirty = ui->wins[i]->dirty || ui->wins[i]->kind == UIW_SLICE;
    }
}

static MenuContext ui_context(const Ui *ui);

static void
ui_draw_frame(Ui *ui)
{
    int rows = LINES, cols = COLS;
    attron(A_REVERSE);
    mvhline(0, 0, ' ', cols);
    mvprintw(0, 1, "anamica  %s  [%s]", ui->path[0] ? ui->path : "(no scan)", ui_gfx_name(ui->gfx));
    mvprintw(0, cols > 20 ? cols - 18 : 0, "? help  q quit");
    attroff(A_REVERSE);
    for (int i = 0; i < ui->n_wins; i++) {
        UiWin *w = ui->wins[i];
        if (w->stowed || w->w < 3 || w->h < 3) {
            continue;
        }
        /* frames go into stdscr itself, so that any repaint of stdscr (after
         * a pull-down closes) restores them */
        if (i == ui->focus) {
            attron(A_BOLD);
        }
        mvaddch(w->y, w->x, ACS_ULCORNER);
        mvhline(w->y, w->x + 1, ACS_HLINE, w->w - 2);
        mvaddch(w->y, w->x + w->w - 1, ACS_URCORNER);
        mvvline(w->y + 1, w->x, ACS_VLINE, w->h - 2);
        mvvline(w->y + 1, w->x + w->w - 1, ACS_VLINE, w->h - 2);
        mvaddch(w->y + w->h - 1, w->x, ACS_LLCORNER);
        mvhline(w->y + w->h - 1, w->x + 1, ACS_HLINE, w->w - 2);
        mvaddch(w->y + w->h - 1, w->x + w->w - 1, ACS_LRCORNER);
        char t[96];
        if (w->kind == UIW_SLICE && ui->vol) {
            int va = oslice_voxel_axis(ui->vol, (OsliceAxis)w->axis);
            snprintf(t, sizeof t, " %s %ld/%zu ", w->title, ui->cross[va], ui->vol->dim[va] - 1);
        } else {
            snprintf(t, sizeof t, " %s%s ", w->title,
                     w->kind == UIW_RENDER && w->ren_preview ? " (preview)" : "");
        }
        mvaddnstr(w->y, w->x + 2, t, w->w - 4);
        attroff(A_BOLD);
        if (w->kind == UIW_HELP) {
            char l[64][120];
            int n = ui_help_text(ui, (MenuContext)w->axis, l, 64);
            for (int k = 0; k < n && k < w->h - 2; k++) {
                mvaddnstr(w->y + 1 + k, w->x + 1, l[k], w->w - 2);
            }
        }
        /* the content area is left alone: images go there after doupdate */
    }
    /* tray: stowed windows as numbered names; then the keys of this window */
    mvhline(rows - 2, 0, ' ', cols);
    int x = 0, k = 0;
    mvprintw(rows - 2, x, "tray:");
    x += 6;
    for (int i = 0; i < ui->n_wins; i++) {
        if (ui->wins[i]->stowed) {
            mvprintw(rows - 2, x, "[%d %s]", ++k, ui->wins[i]->title);
            x += (int)strlen(ui->wins[i]->title) + 5;
        }
    }
    MenuContext ctx = ui_context(ui);
    char keys[512] = "";
    size_t kl = 0;
    const char *last_op = "";
    for (int i = 0; i < ui->menu->n_binds && kl + 40 < sizeof keys; i++) {
        const MenuBind *b = &ui->menu->binds[i];
        const char *op = optable_ops[b->op].name;
        if (b->ctx != ctx || strcmp(op, last_op) == 0) {
            continue; /* one key per operation is enough for a reminder */
        }
        char kn[KEY_NAME_MAX];
        key_to_name(b->key, kn, sizeof kn);
        kl += (size_t)snprintf(keys + kl, sizeof keys - kl, " %s %s", kn, op);
        last_op = op;
    }
    if (x + 12 < cols) {
        mvprintw(rows - 2, x + 2, "| %s:%.*s  F10 menus", menu_context_name(ctx),
                 cols - x - 26 > 0 ? cols - x - 26 : 0, keys);
    }
    /* status line with the value under the crosshair */
    mvhline(rows - 1, 0, ' ', cols);
    if (ui->vol) {
        double ijk[3] = { (double)ui->cross[0], (double)ui->cross[1], (double)ui->cross[2] }, p[3];
        vol_index_to_ras(ui->vol, ijk, p);
        double val = vol_value_at(ui->vol, vol_index(ui->vol, (size_t)ui->cross[0],
                                                     (size_t)ui->cross[1], (size_t)ui->cross[2]));
        mvprintw(rows - 1, 0, "voxel %ld,%ld,%ld  RAS %.1f,%.1f,%.1f mm  value %.6g  | %s",
                 ui->cross[0], ui->cross[1], ui->cross[2], p[0], p[1], p[2], val, ui->status);
    } else {
        mvprintw(rows - 1, 0, "%s", ui->status);
    }
    wnoutrefresh(stdscr);
}

static MenuContext
ui_context(const Ui *ui)
{
    const UiWin *w = (ui->focus >= 0 && ui->focus < ui->n_wins) ? ui->wins[ui->focus] : NULL;
    if (!w) {
        return MENU_CTX_GLOBAL;
    }
    switch (w->kind) {
    case UIW_SLICE: case UIW_IMAGE: return MENU_CTX_IMAGE;
    case UIW_JOBS: return MENU_CTX_JOBLIST;
    case UIW_SURFACE: return MENU_CTX_SURFACE;
    case UIW_RENDER: return MENU_CTX_RENDER;
    default: return MENU_CTX_GLOBAL;
    }
}

/* Whether the script binds k in ctx, globally or as an accelerator. */
static bool
ui_bound(const Ui *ui, MenuContext ctx, KeyCode k)
{
    const Menu *m = ui->menu;
    for (int i = 0; i < m->n_binds; i++) {
        if ((m->binds[i].ctx == ctx || m->binds[i].ctx == MENU_CTX_GLOBAL)
            && m->binds[i].key == k) {
            return true;
        }
    }
    for (int i = 0; i < m->n_entries; i++) {
        if (m->entries[i].kind == MENU_ITEM && m->entries[i].accel == k) {
            return true;
        }
    }
    return false;
}

void
ui_help_open(Ui *ui)
{
    MenuContext ctx = ui_context(ui);
    char t[48];
    snprintf(t, sizeof t, "help: %s keys", menu_context_name(ctx));
    UiWin *w = ui_win_add(ui, UIW_HELP, t);
    if (w) {
        w->axis = (int)ctx; /* the keys of the window that was focused */
    }
}

/* Runs what the script binds to k: the focused context's bindings, then the
 * global ones, then the menu items' accelerators.  False when unbound. */
static bool
ui_dispatch(Ui *ui, KeyCode k)
{
    const Menu *m = ui->menu;
    MenuContext ctx = ui_context(ui);
    const MenuArg *args = NULL;
    int n_args = 0, op = -1, form = -1;
    for (int pass = 0; pass < 2 && op < 0; pass++) {
        MenuContext want = pass == 0 ? ctx : MENU_CTX_GLOBAL;
        for (int i = 0; i < m->n_binds; i++) {
            if (m->binds[i].ctx == want && m->binds[i].key == k) {
                op = m->binds[i].op;
                args = m->binds[i].args;
                n_args = m->binds[i].n_args;
                form = m->binds[i].form;
                break;
            }
        }
    }
    for (int i = 0; i < m->n_entries && op < 0; i++) {
        const MenuEntry *en = &m->entries[i];
        if (en->kind == MENU_ITEM && en->accel == k) {
            op = en->op;
            args = en->args;
            n_args = en->n_args;
            form = en->form;
        }
    }
    if (op < 0) {
        return false;
    }
    UiArgs a;
    memset(&a, 0, sizeof a);
    for (int i = 0; i < n_args; i++) {
        ui_args_add(&a, args[i].name, args[i].value);
    }
    if (form < 0 || ui_form(ui, &m->forms[form], &a)) {
        ui_op_run(ui, op, &a);
    }
    return true;
}

/* A click in a window focuses it; in a slice view it also moves the
 * crosshair there, in an image window the cursor. */
static void
ui_mouse(Ui *ui)
{
    MEVENT me;
    if (getmouse(&me) != OK || !(me.bstate & (BUTTON1_CLICKED | BUTTON1_PRESSED))) {
        return;
    }
    for (int i = 0; i < ui->n_wins; i++) {
        UiWin *w = ui->wins[i];
        if (w->stowed || me.y < w->y || me.y >= w->y + w->h || me.x < w->x || me.x >= w->x + w->w) {
            continue;
        }
        ui->focus = i;
        if (w->fit_sc[0] <= 0 || w->fit_sc[1] <= 0) {
            return;
        }
        /* the centre of the clicked cell, in raster pixels, then image pixels */
        double cw = ui->gfx == UI_GFX_SIXEL ? ui->caps.cell_w : 1;
        double ch = ui->gfx == UI_GFX_SIXEL ? ui->caps.cell_h : 2;
        double rx = (me.x - w->x - 1 + 0.5) * cw, ry = (me.y - w->y - 1 + 0.5) * ch;
        int ix = (int)floor((rx - w->fit_off[0]) / w->fit_sc[0]);
        int iy = (int)floor((ry - w->fit_off[1]) / w->fit_sc[1]);
        if (w->kind == UIW_SLICE) {
            int x, y;
            if (ui_view_cross_px(ui, w, &x, &y)) {
                ui_cross_move(ui, w, ix - x, iy - y, 0);
            }
        } else if (w->kind == UIW_IMAGE && w->img && ix >= 0 && iy >= 0 && ix < w->img->w
                   && iy < w->img->h) {
            w->cx = ix;
            w->cy = iy;
            w->dirty = true;
        }
        return;
    }
}

void
ui_popup_menu(Ui *ui)
{
    const Menu *m = ui->menu;
    MenuContext ctx = ui_context(ui);
    enum { MAXB = 64 };
    char text[MAXB][128];
    const char *lines[MAXB];
    int idx[MAXB], n = 0;
    for (int i = 0; i < m->n_binds && n < MAXB; i++) {
        const MenuBind *b = &m->binds[i];
        if (b->ctx != ctx && b->ctx != MENU_CTX_GLOBAL) {
            continue;
        }
        char kn[KEY_NAME_MAX], args[64] = "";
        key_to_name(b->key, kn, sizeof kn);
        size_t al = 0;
        for (int k = 0; k < b->n_args && al + 20 < sizeof args; k++) {
            al += (size_t)snprintf(args + al, sizeof args - al, " %s=%s", b->args[k].name,
                                   b->args[k].value);
        }
        snprintf(text[n], sizeof text[n], "%-12s %s%s: %s", kn, optable_ops[b->op].name, args,
                 optable_ops[b->op].help);
        lines[n] = text[n];
        idx[n++] = i;
    }
    char title[64];
    snprintf(title, sizeof title, "%s window", menu_context_name(ctx));
    int c = ui_choose(ui, title, lines, n);
    if (c < 0) {
        return;
    }
    const MenuBind *b = &m->binds[idx[c]];
    UiArgs a;
    memset(&a, 0, sizeof a);
    for (int i = 0; i < b->n_args; i++) {
        ui_args_add(&a, b->args[i].name, b->args[i].value);
    }
    if (b->form < 0 || ui_form(ui, &m->forms[b->form], &a)) {
        ui_op_run(ui, b->op, &a);
    }
}

static void
ui_key(Ui *ui, int ch)
{
    if (ch == KEY_MOUSE) {
        ui_mouse(ui);
        return;
    }
    KeyCode k = ui_key_from_curses(ch);
    char kname[KEY_NAME_MAX] = "?";
    key_to_name(k, kname, sizeof kname);
    ui_log("key %d -> %s", ch, kname);
    if (k != KEYC_NONE && ui_dispatch(ui, k)) {
        return;
    }
    /* built-in keys for what the script leaves unbound */
    UiWin *w = ui->focus >= 0 && ui->focus < ui->n_wins ? ui->wins[ui->focus] : NULL;
    switch (ch) {
    case 'q':
        ui->quit = true;
        break;
    case '\t':
        for (int i = 1; i <= ui->n_wins; i++) {
            int j = (ui->focus + i) % ui->n_wins;
            if (!ui->wins[j]->stowed) {
                ui->focus = j;
                break;
            }
        }
        break;
    case KEY_LEFT: case KEY_RIGHT: case KEY_UP: case KEY_DOWN:
        if (w) {
            ui_cross_move(ui, w, ch == KEY_LEFT ? -1 : ch == KEY_RIGHT ? 1 : 0,
                          ch == KEY_UP ? -1 : ch == KEY_DOWN ? 1 : 0, 0);
        }
        break;
    case KEY_PPAGE: case KEY_NPAGE:
        if (w) {
            ui_cross_move(ui, w, 0, 0, ch == KEY_PPAGE ? -1 : 1);
        }
        break;
    case 'w': ui_window_level(ui, 1 / 1.25, 0); break;
    case 'W': ui_window_level(ui, 1.25, 0); break;
    case 'l': ui_window_level(ui, 1, -0.05); break;
    case 'L': ui_window_level(ui, 1, 0.05); break;
    case 's':
        if (w) {
            w->stowed = true;
            ui->relayout = true;
            ui_key(ui, '\t');
        }
        break;
    case 'x':
        ui_win_close(ui, ui->focus);
        break;
    case 'S':
        if (w) {
            ui_save_png(ui, w);
        }
        break;
    case '?': case KEY_F(1):
        ui_help_open(ui);
        break;
    case KEY_F(10): {
        UiArgs a;
        memset(&a, 0, sizeof a);
        ui_op_run(ui, menu_op_find(optable_ops, optable_n_ops, "menu"), &a);
        break;
    }
    case 'r': case KEY_RESIZE:
        ui->relayout = true;
        break;
    default:
        if (ch < '1' || ch > '9') {
            char kn[KEY_NAME_MAX] = "?";
            if (k != KEYC_NONE) {
                key_to_name(k, kn, sizeof kn);
            }
            snprintf(ui->status, sizeof ui->status,
                     "key %s (%d) does nothing here: ? lists the keys", kn, ch);
        }
        if (ch >= '1' && ch <= '9') {
            int n = 0;
            for (int i = 0; i < ui->n_wins; i++) {
                if (ui->wins[i]->stowed && ++n == ch - '0') {
                    ui->wins[i]->stowed = false;
                    ui->focus = i;
                    ui->relayout = true;
                }
            }
        }
        break;
    }
}

/* The job list: name, progress bar, elapsed time, state. */
static void
ui_draw_jobs(Ui *ui, const UiWin *w)
{
    SchedInfo *info;
    int n = ui_jobs_snapshot(ui, &info);
    if (n < 0) {
        mvaddnstr(w->y + 1, w->x + 1, "out of memory listing the jobs", w->w - 2);
        return;
    }
    int rows = w->h - 2, first = n > rows ? n - rows : 0, bar = w->w - 40;
    bar = bar < 5 ? 5 : (bar > 30 ? 30 : bar);
    for (int i = first, r = 0; i < n; i++, r++) {
        int fill = (int)(info[i].fraction * bar + 0.5);
        move(w->y + 1 + r, w->x + 1);
        printw("%-9s [%.*s%*s] %5.1fs  %.*s", job_state_name(info[i].state), fill,
                  "##############################", bar - fill, "", info[i].elapsed_s,
                  w->w - bar - 26 > 0 ? w->w - bar - 26 : 0, info[i].name);
    }
    free(info);
    if (n == 0) {
        mvaddnstr(w->y + 1, w->x + 1, "no jobs yet: Image > Filter, Calculate ... start them",
                  w->w - 2);
    }
}

static int
ui_menu_load(Ui *ui, const char *keymap)
{
    Err e;
    err_clear(&e);
    char path[1200];
    const char *name = keymap ? keymap : "anamica";
    struct stat st;
    if (strchr(name, '/') || (strlen(name) > 5 && strcmp(name + strlen(name) - 5, ".menu") == 0)) {
        snprintf(path, sizeof path, "%s", name);
    } else {
        char file[300];
        snprintf(file, sizeof file, "%s.menu", name);
        /* the shipped scripts: $ANAMICA_KEYMAPS, else beside the program (the
         * source tree's keymaps/ or PREFIX/share/anamica/keymaps), else the
         * install folder compiled in */
        const char *dir = getenv("ANAMICA_KEYMAPS");
        char exe[1024], cand[1100];
        ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
        if (!dir && n > 0) {
            exe[n] = '\0';
            char *slash = strrchr(exe, '/');
            if (slash) {
                *slash = '\0';
            }
            static const char *const rel[] = { "/../keymaps", "/../share/anamica/keymaps" };
            for (int i = 0; i < 2 && !dir; i++) {
                snprintf(cand, sizeof cand, "%s%s", exe, rel[i]);
                if (stat(cand, &st) == 0 && S_ISDIR(st.st_mode)) {
                    dir = cand;
                }
            }
        }
        if (!dir) {
            dir = ANAMICA_KEYMAPS_DIR;
        }
        if (menu_find(path, sizeof path, file, dir, &e)) {
            fprintf(stderr, "anamica: %s\n", e.msg);
            return 1;
        }
    }
    MenuErrors errs;
    memset(&errs, 0, sizeof errs);
    if (menu_load(&ui->menu, path, optable_ops, optable_n_ops, &errs, &e)) {
        for (int i = 0; i < errs.n; i++) {
            fprintf(stderr, "%s\n", errs.v[i].text);
        }
        fprintf(stderr, "anamica: %s\n", e.msg);
        menu_errors_free(&errs);
        return 1;
    }
    menu_errors_free(&errs);
    return 0;
}

int
ui_run(const UiOpts *o)
{
    Err e;
    Ui *ui = calloc(1, sizeof *ui);
    if (!ui) {
        return 1;
    }
    ui->journal = o->journal;
    ui->results = o->results;
    ui->jobs_win = -1;
    if (ui_menu_load(ui, o->keymap)) {
        free(ui);
        return 1;
    }
    if (sched_new(&ui->sched, 0, &e)) {
        fprintf(stderr, "anamica: %s\n", e.msg);
        menu_free(ui->menu);
        free(ui);
        return 1;
    }
    if (o->journal) {
        ui->journal_fp = fopen(o->journal, "a");
        if (!ui->journal_fp) {
            fprintf(stderr, "anamica: %s: cannot open the journal for appending\n", o->journal);
        }
    }
    /* probe before curses owns the terminal; late replies are swallowed */
    term_probe(&ui->caps, STDIN_FILENO, STDOUT_FILENO, 250);
    usleep(30000);
    tcflush(STDIN_FILENO, TCIFLUSH);
    ui->gfx = o->gfx != UI_GFX_COUNT ? o->gfx : ui->caps.sixel ? UI_GFX_SIXEL : UI_GFX_CELLS;
    ui->max_px_w = ui->caps.max_px_w > 0 ? ui->caps.max_px_w : 1000;
    ui->max_px_h = ui->caps.max_px_h > 0 ? ui->caps.max_px_h : 1000;
    snprintf(ui->status, sizeof ui->status, "graphics: %s; F10 menus, ? keys",
             ui_gfx_name(ui->gfx));
    if (o->path && ui_open(ui, o->path) == ERR_OK) {
        ui_journal(ui, "anamica info %s", o->path);
    }
    setlocale(LC_CTYPE, "");
    initscr();
    cbreak();
    noecho();
    keypad(stdscr, TRUE);
    curs_set(0);
    nodelay(stdscr, TRUE);
    set_escdelay(25);
    typeahead(-1); /* always finish a repaint: pending input must not leave half a screen */
    mousemask(BUTTON1_CLICKED | BUTTON1_PRESSED, NULL);
    mouseinterval(0);
    ui->relayout = true;
    while (!ui->quit) {
        if (ui->relayout) {
            ui_layout(ui, LINES, COLS);
            clear();
            ui_dirty_all(ui);
            ui->relayout = false;
            /* a rendering whose window changed size is made again at the new size */
            for (int i = 0; i < ui->n_wins; i++) {
                UiWin *w = ui->wins[i];
                int pw, ph;
                /* also a preview whose refinement could not start (hidden window) */
                if (w->kind == UIW_RENDER && !w->stowed && w->ren_pw > 0
                    && ui_win_px(ui, w, &pw, &ph)
                    && (pw != w->ren_pw || ph != w->ren_ph || (w->ren_preview && !w->ren_job))) {
                    ui_log("vren wid %d resized %dx%d -> %dx%d", w->wid, w->ren_pw, w->ren_ph,
                           pw, ph);
                    ui_vren_start(ui, w);
                }
            }
        }
        ui_draw_frame(ui);
        int counts[JOB_STATE_COUNT];
        sched_counts(ui->sched, counts);
        for (int i = 0; i < ui->n_wins; i++) {
            if (ui->wins[i]->kind == UIW_JOBS && !ui->wins[i]->stowed) {
                ui_draw_jobs(ui, ui->wins[i]);
            }
        }
        wnoutrefresh(stdscr);
        doupdate();
        fflush(stdout);
        for (int i = 0; i < ui->n_wins; i++) {
            UiWin *w = ui->wins[i];
            if (!w->stowed && w->dirty && w->kind != UIW_HELP && w->kind != UIW_JOBS) {
                ui_view_draw(ui, w);
                w->dirty = false;
            }
        }
        /* the keyboard and the scheduler's wake pipe, together */
        struct pollfd pf[2] = { { STDIN_FILENO, POLLIN, 0 },
                                { sched_wake_fd(ui->sched), POLLIN, 0 } };
        bool busy = counts[JOB_RUNNING] + counts[JOB_QUEUED] > 0;
        poll(pf, 2, busy ? 200 : 1000);
        if (pf[1].revents & POLLIN) {
            ui_jobs_collect(ui);
        }
        int ch;
        while ((ch = getch()) != ERR && !ui->quit) {
            ui_key(ui, ch);
        }
    }
    endwin();
    sched_free(ui->sched);
    ui->sched = NULL; /* closing the windows below has no jobs left to cancel */
    vren_bricks_free(ui->bricks);
    while (ui->n_wins) {
        ui_win_close(ui, ui->n_wins - 1);
    }
    if (ui->journal_fp) {
        fclose(ui->journal_fp);
    }
    menu_free(ui->menu);
    vol_unref(ui->vol);
    free(ui);
    return 0;
}
