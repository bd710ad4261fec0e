/* ui_ops.c - what each operation of the table (src/script/optable.c) does in
 * the viewer.  Computations run as jobs on the scheduler: the job gets a
 * copy of its input image and its arguments, never touches curses, and its
 * result becomes a new window when the UI collects it. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../alg/calc.h"
#include "../alg/cmproi.h"
#include "../alg/csection.h"
#include "../alg/cutout.h"
#include "../alg/filt.h"
#include "../alg/hist.h"
#include "../alg/histeq.h"
#include "../alg/iso.h"
#include "../alg/iwin.h"
#include "../alg/meas.h"
#include "../alg/meshm.h"
#include "../alg/rast.h"
#include "../alg/rehearse.h"
#include "../alg/tf.h"
#include "../alg/vren.h"
#include "../alg/oslice.h"
#include "../alg/pctl.h"
#include "../alg/probe.h"
#include "../alg/roi.h"
#include "../alg/section.h"
#include "../alg/rot.h"
#include "../alg/zoom.h"
#include "../core/alloc.h"
#include "../core/par.h"
#include "../core/orient.h"
#include "../io/meshio.h"
#include "../io/vio.h"
#include "../show/out_png.h"
#include "../show/plot.h"
#include "ui_int.h"

void
ui_args_add(UiArgs *a, const char *name, const char *value)
{
    for (int i = 0; i < a->n; i++) {
        if (strcmp(a->name[i], name) == 0) {
            snprintf(a->value[i], sizeof a->value[i], "%s", value ? value : "");
            return;
        }
    }
    if (a->n < UI_ARGS_MAX) {
        snprintf(a->name[a->n], sizeof a->name[0], "%s", name);
        snprintf(a->value[a->n], sizeof a->value[0], "%s", value ? value : "");
        a->n++;
    }
}

const char *
ui_arg(const UiArgs *a, const char *name, const char *def)
{
    for (int i = 0; i < a->n; i++) {
        if (strcmp(a->name[i], name) == 0 && a->value[i][0]) {
            return a->value[i];
        }
    }
    return def;
}

void
ui_journal(Ui *ui, const char *fmt, ...)
{
    FILE *fp = ui->journal_fp;
    if (!fp) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    vfprintf(fp, fmt, ap);
    va_end(ap);
    fputc('\n', fp);
    fflush(fp); /* the journal survives a crash line by line */
}

int
ui_threads(void)
{
    return par_threads(0, 64);
}

void
ui_say(Ui *ui, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ui->status, sizeof ui->status, fmt, ap);
    va_end(ap);
}

Img *
ui_focus_img(Ui *ui, UiWin **win)
{
    Err e;
    UiWin *w = (ui->focus >= 0 && ui->focus < ui->n_wins) ? ui->wins[ui->focus] : NULL;
    if (win) {
        *win = w;
    }
    if (!w) {
        return NULL;
    }
    if (w->kind == UIW_SLICE && ui->vol) {
        return ui_view_slice(ui, w);
    }
    if (w->kind == UIW_IMAGE && w->img) {
        return img_dup(w->img, &e);
    }
    return NULL;
}

/* The cursor of the focused window in its image's pixels. */
static bool
ui_cursor(Ui *ui, UiWin *w, int *x, int *y)
{
    if (!w) {
        return false;
    }
    if (w->kind == UIW_SLICE) {
        return ui_view_cross_px(ui, w, x, y);
    }
    if (w->kind == UIW_IMAGE && w->img) {
        *x = w->cx;
        *y = w->cy;
        return true;
    }
    return false;
}


void
ui_jobs_collect(Ui *ui)
{
    sched_wake_drain(ui->sched);
    Job *j;
    while ((j = sched_completed_pop(ui->sched)) != NULL) {
        JobState st = job_state(j);
        if (job_kind(j) == UI_JOB_OP && st == JOB_DONE) {
            ui_op_collect(ui, j);
        } else if (job_kind(j) == UI_JOB_VREN) {
            ui_vren_job_done(ui, j);
        } else if (st == JOB_FAILED) {
            ui_say(ui, "%s failed: %s", job_name(j), job_err(j)->msg);
        } else if (st == JOB_CANCELLED) {
            ui_say(ui, "cancelled: %s", job_name(j));
        }
        job_unref(j);
    }
    ui->full_redraw = true;
}

/* ---- plots ---- */

void
ui_plot_window(Ui *ui, const char *title, const double *x, const double *y, int n, int style,
               const char *xl, const char *yl)
{
    UiWin *w = ui_win_add(ui, UIW_PLOT, title);
    if (!w) {
        return;
    }
    int nx = (style == PLOT_STEPS || style == PLOT_BARS) ? n + 1 : n;
    w->plot_x = malloc(sizeof(double) * (size_t)nx);
    w->plot_y = malloc(sizeof(double) * (size_t)n);
    if (!w->plot_x || !w->plot_y) {
        ui_say(ui, "out of memory");
        return;
    }
    memcpy(w->plot_x, x, sizeof(double) * (size_t)nx);
    memcpy(w->plot_y, y, sizeof(double) * (size_t)n);
    w->plot_n = n;
    w->plot_style = style;
    snprintf(w->plot_xlabel, sizeof w->plot_xlabel, "%s", xl);
    snprintf(w->plot_ylabel, sizeof w->plot_ylabel, "%s", yl);
}

static void
ui_op_level(Ui *ui, const OpArgs *a)
{
    Err e;
    const char *p = op_str(a, "preset");
    double lo = ui->lo, hi = ui->hi;
    if (strcmp(p, "auto") == 0) {
        if (ui->vol) {
            pctl_vol(ui->vol, 0.5, 99.5, &lo, &hi, &e);
        }
    } else if (strcmp(p, "custom") == 0) {
        lo = op_has(a, "lo") ? op_num(a, "lo") : lo;
        hi = op_has(a, "hi") ? op_num(a, "hi") : hi;
    } else {
        iwin_preset(p, &lo, &hi);
    }
    if (!(hi > lo)) {
        ui_say(ui, "window: the white value must be above the black one");
        return;
    }
    ui->lo = lo;
    ui->hi = hi;
    UiWin *w = ui->focus >= 0 ? ui->wins[ui->focus] : NULL;
    if (w && w->kind == UIW_IMAGE && strcmp(p, "auto") != 0) {
        w->lo = lo;
        w->hi = hi;
    }
    ui_dirty_all(ui);
    ui_say(ui, "window %s: %.5g .. %.5g", p, lo, hi);
}

/* The saved view's command line: `anamica slice` of the same source, window
 * and name, without the orientation letters the view does not draw. */
static void
journal_save(Ui *ui, const UiWin *w, double lo, double hi, const char *path)
{
    Err e;
    OpArgs a;
    const Op *op = op_find("slice");
    if (!op) {
        return;
    }
    op_args_init(&a, op);
    char v[80];
    int rc;
    if (w->kind == UIW_SLICE && ui->vol) {
        snprintf(v, sizeof v, "%ld", ui->cross[oslice_voxel_axis(ui->vol, (OsliceAxis)w->axis)]);
        rc = op_args_pos(&a, ui->path, &e);
        rc = rc ? rc : op_args_set(&a, "axis", oslice_axis_name((OsliceAxis)w->axis), &e);
        rc = rc ? rc : op_args_set(&a, "index", v, &e);
    } else {
        rc = op_args_pos(&a, w->source[0] ? w->source : "IN", &e);
    }
    snprintf(v, sizeof v, "%.17g:%.17g", lo, hi);
    rc = rc ? rc : op_args_set(&a, "window", v, &e);
    rc = rc ? rc : op_args_set(&a, "no-labels", "yes", &e);
    rc = rc ? rc : op_args_set(&a, "output", path, &e);
    char *line = rc ? NULL : op_format(&a, &e);
    if (line) {
        ui_journal(ui, "%s", line);
    } else {
        ui_say(ui, "journal: %s", e.msg);
    }
    free(line);
    op_args_free(&a);
}

static void
ui_op_save(Ui *ui, const OpArgs *a)
{
    Err e;
    UiWin *w;
    Img *im = ui_focus_img(ui, &w);
    if (!im && w && w->kind == UIW_SURFACE && w->mesh) {
        /* a surface is saved as rendered, at 800x800 from the window's view */
        RastScene sc;
        RastMesh rm = { w->mesh, { 225, 205, 180 }, NULL };
        rast_scene_default(&sc);
        sc.meshes = &rm;
        sc.n_meshes = 1;
        sc.view.az = w->az;
        sc.view.el = w->el;
        sc.view.zoom = w->zoom;
        sc.view.w = sc.view.h = 800;
        if (rast_render(&im, &sc, NULL, &e)) {
            ui_say(ui, "%s", e.msg);
            return;
        }
        const char *path = op_str(a, "output");
        Pix *p = pix_from_img(im, 0, 255, &e);
        if (p && out_png_write(path, p, "anamica view (interactive)", &e) == ERR_OK) {
            ui_say(ui, "saved %s", path);
        } else {
            ui_say(ui, "%s", e.msg);
        }
        pix_free(p);
        img_free(im);
        return;
    }
    if (!im) {
        ui_say(ui, "save: focus an image or slice window first");
        return;
    }
    const char *path = op_str(a, "output");
    double lo = w->kind == UIW_SLICE ? ui->lo : w->lo, hi = w->kind == UIW_SLICE ? ui->hi : w->hi;
    Pix *p = pix_from_img(im, lo, hi, &e);
    if (p && out_png_write(path, p, "anamica view (interactive)", &e) == ERR_OK) {
        ui_say(ui, "saved %s", path);
        journal_save(ui, w, lo, hi, path);
    } else {
        ui_say(ui, "%s", e.msg);
    }
    pix_free(p);
    img_free(im);
}


static void
ui_op_jobs(Ui *ui)
{
    for (int i = 0; i < ui->n_wins; i++) {
        if (ui->wins[i]->kind == UIW_JOBS) {
            ui->wins[i]->stowed = false;
            ui->focus = i;
            ui->relayout = true;
            return;
        }
    }
    ui_win_add(ui, UIW_JOBS, "jobs");
}

int
ui_jobs_snapshot(Ui *ui, SchedInfo **out)
{
    *out = NULL;
    /* as many as there are: jobs can be submitted between the count and the
     * copy, so the copy is redone (bounded) until it held them all */
    int cap = 64;
    for (int tries = 0; tries < 8; tries++) {
        SchedInfo *info = malloc((size_t)cap * sizeof *info);
        if (!info) {
            return -1;
        }
        int n = sched_snapshot(ui->sched, info, cap);
        if (n <= cap) {
            *out = info;
            return n;
        }
        free(info);
        cap = n + 16;
    }
    return -1;
}

void
ui_job_cancel(Ui *ui, bool all)
{
    if (all) {
        int n = sched_cancel_all(ui->sched);
        ui_say(ui, "cancelled %d job%s", n, n == 1 ? "" : "s");
        return;
    }
    SchedInfo *info;
    int n = ui_jobs_snapshot(ui, &info);
    if (n < 0) {
        ui_say(ui, "out of memory listing the jobs");
        return;
    }
    for (int i = n - 1; i >= 0; i--) {
        if (info[i].state == JOB_RUNNING || info[i].state == JOB_QUEUED) {
            if (sched_cancel_id(ui->sched, info[i].id)) {
                ui_say(ui, "cancelling %s", info[i].name);
            }
            free(info);
            return;
        }
    }
    free(info);
    ui_say(ui, "no running job to cancel");
}

/* The viewer's own actions, their values read through the table (defaults,
 * ranges: a preset or form value the table refuses is said, not run). */
static void ui_action(Ui *ui, const char *name, UiWin *w, const OpArgs *oa);

void
ui_op_run(Ui *ui, int op, UiArgs *args)
{
    if (op < 0 || op >= optable_n_ops) {
        return;
    }
    const char *name = optable_ops[op].name;
    UiWin *w = (ui->focus >= 0 && ui->focus < ui->n_wins) ? ui->wins[ui->focus] : NULL;
    /* the viewer's own ways with these: navigation, surface and render windows */
    static const char *const own[] = { "slice", "render", "rehearse" };
    bool mine = false;
    for (size_t k = 0; k < sizeof own / sizeof own[0]; k++) {
        mine = mine || strcmp(name, own[k]) == 0;
    }
    /* the item's presets and the form's values, checked by the table once
     * (check_menu has already refused names the operation lacks) */
    const Op *o = op_find(name);
    OpArgs oa;
    op_args_init(&oa, o);
    for (int i = 0; i < args->n; i++) {
        Err e;
        if (args->value[i][0] && op_args_find(&oa, args->name[i]) >= 0
            && op_args_set(&oa, args->name[i], args->value[i], &e)) {
            ui_say(ui, "%s: %s", name, e.msg);
            op_args_free(&oa);
            return;
        }
    }
    if (!mine && o->run && !(o->flags & OP_NOUI)) {
        ui_op_submit(ui, &oa); /* takes the arguments over */
        return;
    }
    ui_action(ui, name, w, &oa);
    op_args_free(&oa);
}

static void
ui_action(Ui *ui, const char *name, UiWin *w, const OpArgs *oa)
{
    if (strcmp(name, "quit") == 0) {
        ui->quit = true;
    } else if (strcmp(name, "open") == 0) {
        const char *f = op_str(oa, "file");
        if (f && ui_open(ui, f) == ERR_OK) {
            ui_journal(ui, "anamica info %s", f);
        }
    } else if (strcmp(name, "save_png") == 0) {
        ui_op_save(ui, oa);
    } else if (strcmp(name, "slice") == 0) {
        OsliceAxis ax = oslice_axis_from_name(op_str(oa, "axis"));
        for (int i = 0; i < ui->n_wins && ax != OSLICE_COUNT; i++) {
            if (ui->wins[i]->kind == UIW_SLICE && ui->wins[i]->axis == (int)ax) {
                ui->wins[i]->stowed = false;
                ui->focus = i;
                ui->relayout = true;
                if (op_has(oa, "index") && ui->vol) {
                    int va = oslice_voxel_axis(ui->vol, ax);
                    long k = op_int(oa, "index");
                    if (k >= 0 && k < (long)ui->vol->dim[va]) {
                        ui->cross[va] = k;
                    }
                }
            }
        }
    } else if (strcmp(name, "slice_step") == 0) {
        if (w) {
            ui_cross_move(ui, w, 0, 0, (int)op_int(oa, "by"));
        }
    } else if (strcmp(name, "move") == 0) {
        const char *d = op_str(oa, "dir");
        int s = op_flag(oa, "big") ? 10 : 1;
        int dx = d[0] == 'l' ? -s : d[0] == 'r' ? s : 0;
        int dy = d[0] == 'u' ? -s : d[0] == 'd' ? s : 0;
        if (w && w->kind == UIW_SLICE) {
            ui_cross_move(ui, w, dx, dy, 0);
        } else if (w && w->kind == UIW_IMAGE && w->img) {
            w->cx = w->cx + dx < 0 ? 0 : (w->cx + dx >= w->img->w ? w->img->w - 1 : w->cx + dx);
            w->cy = w->cy + dy < 0 ? 0 : (w->cy + dy >= w->img->h ? w->img->h - 1 : w->cy + dy);
            w->dirty = true;
            ui_say(ui, "cursor %d,%d: %.6g", w->cx, w->cy, img_get(w->img, w->cx, w->cy, 0));
        }
    } else if (strcmp(name, "pick") == 0) {
        int x, y;
        if (ui_cursor(ui, w, &x, &y) && ui->n_picks < 64) {
            ui->picks[ui->n_picks][0] = x;
            ui->picks[ui->n_picks][1] = y;
            Img *im = ui_focus_img(ui, NULL);
            ui->picks_has_ras[ui->n_picks] = im && im->has_pos;
            if (im && im->has_pos) {
                for (int i = 0; i < 3; i++) {
                    ui->picks_ras[ui->n_picks][i] = im->org[i] + x * im->ux[i] + y * im->uy[i];
                }
            }
            img_free(im);
            ui->n_picks++;
            ui_say(ui, "point %d placed at %d,%d (Backspace removes)", ui->n_picks, x, y);
        }
    } else if (strcmp(name, "unpick") == 0) {
        if (ui->n_picks > 0) {
            ui->n_picks--;
        }
        ui_say(ui, "%d point%s placed", ui->n_picks, ui->n_picks == 1 ? "" : "s");
    } else if (strcmp(name, "level") == 0) {
        ui_op_level(ui, oa);
    } else if (strcmp(name, "rehearse") == 0 || strcmp(name, "rehearse_step") == 0) {
        ui_op_rehearse(ui, w, oa, strcmp(name, "rehearse_step") == 0);
    } else if (strcmp(name, "render_cut") == 0) {
        ui_op_render_cut(ui, w, oa);
    } else if (strcmp(name, "render") == 0 || strcmp(name, "orbit") == 0) {
        ui_op_render(ui, w, oa, strcmp(name, "orbit") == 0);
    } else if (strcmp(name, "view_zoom") == 0 && w
               && (w->kind == UIW_SURFACE || w->kind == UIW_RENDER)) {
        w->zoom *= op_num(oa, "factor");
        w->dirty = true;
        ui_say(ui, "zoom %.3g", w->zoom);
        if (w->kind == UIW_RENDER) {
            ui_vren_start(ui, w);
        }
    } else if (strcmp(name, "jobs") == 0) {
        ui_op_jobs(ui);
    } else if (strcmp(name, "job_cancel") == 0 || strcmp(name, "job_cancel_all") == 0) {
        ui_job_cancel(ui, strcmp(name, "job_cancel_all") == 0);
    } else if (strcmp(name, "menu") == 0) {
        int item = ui_menu_bar(ui, -1);
        if (item >= 0) {
            const MenuEntry *en = &ui->menu->entries[item];
            UiArgs a2;
            memset(&a2, 0, sizeof a2);
            for (int i = 0; i < en->n_args; i++) {
                ui_args_add(&a2, en->args[i].name, en->args[i].value);
            }
            if (en->form < 0 || ui_form(ui, &ui->menu->forms[en->form], &a2)) {
                ui_op_run(ui, en->op, &a2);
            }
        }
    } else if (strcmp(name, "command") == 0) {
        ui_command_prompt(ui);
    } else if (strcmp(name, "help") == 0) {
        ui_help_open(ui);
    } else if (strcmp(name, "win_next") == 0) {
        for (int k = 1; k <= ui->n_wins; k++) {
            int i = (ui->focus + k) % ui->n_wins;
            if (!ui->wins[i]->stowed) {
                ui->focus = i;
                break;
            }
        }
    } else if (strcmp(name, "win_close") == 0) {
        ui_win_close(ui, ui->focus);
    } else if (strcmp(name, "win_stow") == 0) {
        if (w) {
            w->stowed = true;
            ui->relayout = true;
            ui_say(ui, "stowed %s: Window > Tray or its number brings it back", w->title);
            for (int k = 1; k <= ui->n_wins; k++) {
                int i = (ui->focus + k) % ui->n_wins;
                if (!ui->wins[i]->stowed) {
                    ui->focus = i;
                    break;
                }
            }
        }
    } else if (strcmp(name, "tray") == 0) {
        for (int i = 0; i < ui->n_wins; i++) {
            if (ui->wins[i]->stowed) {
                ui->wins[i]->stowed = false;
                ui->focus = i;
                ui->relayout = true;
                break;
            }
        }
    } else if (strcmp(name, "redraw") == 0) {
        ui->relayout = true;
    } else if (strcmp(name, "popup") == 0) {
        ui_popup_menu(ui);
    } else if (strcmp(name, "win_zoom") == 0) {
        ui->zoomed = (w && ui->zoomed != w->wid) ? w->wid : 0;
        ui->relayout = true;
    } else if (strcmp(name, "win_move") == 0) {
        int f = ui->focus, g = -1;
        for (int k = 1; k < ui->n_wins && g < 0; k++) {
            int i = (f + k) % ui->n_wins;
            g = ui->wins[i]->stowed ? -1 : i;
        }
        if (w && g >= 0) {
            ui->wins[f] = ui->wins[g];
            ui->wins[g] = w;
            ui->focus = g;
            ui->relayout = true;
        }
    } else {
        /* in the table and the script, but not in the viewer yet: say so */
        ui_say(ui, "%s: not available in the viewer yet (use 'anamica %s' on the command line)",
               name, name);
    }
}
