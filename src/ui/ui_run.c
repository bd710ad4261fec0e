/* ui_run.c - runs an operation of the table (src/ops) in the viewer: its
 * arguments from the item's presets, the form and the points placed; its input
 * from the focused window; its computation as a job (the same run function
 * as the command line); its result to a window by the result's kind; its
 * journal line from op_format, so that every line replays. */
#include <stdlib.h>
#include <string.h>

#include "../alg/oslice.h"
#include "../alg/pctl.h"
#include "../io/vio.h"
#include "../show/plot.h"
#include "ui_int.h"

typedef struct UiOpJob {
    OpArgs args;
    OpIn in;
    Img *img;           /* owned input image */
    Vol *vol;           /* a reference of its own */
    char title[80];
} UiOpJob;

typedef struct UiOpResult {
    OpResult res;
    const Op *op;
    char title[80], source[160];
} UiOpResult;

static void
op_job_free(void *p)
{
    UiOpJob *j = p;
    if (j) {
        op_args_free(&j->args);
        img_free(j->img);
        vol_unref(j->vol);
        free(j);
    }
}

static void
op_result_free_ui(void *p)
{
    UiOpResult *r = p;
    if (r) {
        op_result_free(&r->res);
        free(r);
    }
}

static int
op_job_run(void **out, void *ctx, Progress *pg, Err *e)
{
    UiOpJob *j = ctx;
    UiOpResult *r = calloc(1, sizeof *r);
    if (!r) {
        return err_set(e, ERR_NOMEM, "out of memory");
    }
    op_result_init(&r->res);
    int rc = j->args.op->run(&r->res, &j->args, &j->in, pg, e);
    if (rc == ERR_OK && progress_cancelled(pg)) {
        rc = err_set(e, ERR_CANCELLED, "cancelled");
    }
    if (rc) {
        op_result_free_ui(r);
        return rc;
    }
    r->op = j->args.op;
    snprintf(r->title, sizeof r->title, "%s", j->title);
    const char *o = op_str(&j->args, "output");
    snprintf(r->source, sizeof r->source, "%s", o ? o : "");
    *out = r;
    return ERR_OK;
}

/* "x,y" or "x,y,z" numbers into buf. */
static void
fmt_pt(char *buf, size_t len, const double *v, int n)
{
    size_t k = 0;
    for (int i = 0; i < n && k < len; i++) {
        k += (size_t)snprintf(buf + k, len - k, "%s%.10g", i ? "," : "", v[i]);
    }
}

/* The crosshair in patient mm. */
static void
cross_ras(Ui *ui, double ras[3])
{
    double ijk[3] = { (double)ui->cross[0], (double)ui->cross[1], (double)ui->cross[2] };
    vol_index_to_ras(ui->vol, ijk, ras);
}

/* Fills the fields the viewer takes from its crosshair and the points placed,
 * unless a form or preset gave them.  ERR_USAGE saying what to place first. */
static int
fill_picks(Ui *ui, UiWin *w, OpArgs *a, Err *e)
{
    for (int i = 0; i < a->n; i++) {
        const OpField *f = a->f[i];
        if (f->pick == OPP_NONE || a->val[i].set) {
            continue;
        }
        char buf[4096];
        buf[0] = '\0';
        size_t k = 0;
        int need = 0;
        switch (f->pick) {
        case OPP_CROSS_PX: {
            int x = 0, y = 0;
            if (w && w->kind == UIW_SLICE) {
                ui_view_cross_px(ui, w, &x, &y);
            } else if (w && w->kind == UIW_IMAGE) {
                x = w->cx;
                y = w->cy;
            }
            snprintf(buf, sizeof buf, "%d,%d", x, y);
            break;
        }
        case OPP_CROSS_IJK:
            if (ui->vol) {
                snprintf(buf, sizeof buf, "%ld,%ld,%ld", ui->cross[0], ui->cross[1],
                         ui->cross[2]);
            }
            break;
        case OPP_CROSS_RAS:
            if (ui->vol) {
                double p[3];
                cross_ras(ui, p);
                fmt_pt(buf, sizeof buf, p, 3);
            }
            break;
        case OPP_PICKS_PX:
            for (int p = 0; p < ui->n_picks && k + 64 < sizeof buf; p++) {
                k += (size_t)snprintf(buf + k, sizeof buf - k, "%s%.10g,%.10g", p ? ";" : "",
                                      ui->picks[p][0], ui->picks[p][1]);
            }
            need = f->kind == OPF_POINT ? 1 : 2;
            break;
        case OPP_PICKS_RAS:
            for (int p = 0; p < ui->n_picks && k + 96 < sizeof buf; p++) {
                if (!ui->picks_has_ras[p]) {
                    return err_set(e, ERR_USAGE, "%s: point %d has no position in the patient",
                                   a->op->name, p + 1);
                }
                if (p) {
                    buf[k++] = ';';
                }
                fmt_pt(buf + k, sizeof buf - k, ui->picks_ras[p], 3);
                k += strlen(buf + k);
            }
            need = 2;
            break;
        case OPP_PICK_LAST:
        case OPP_PICK_BEFORE:
        case OPP_PICK_FIRST3: {
            int back = f->pick == OPP_PICK_LAST ? 1 : f->pick == OPP_PICK_BEFORE ? 2 : 3;
            int p = ui->n_picks - back;
            if (p < 0 || !ui->picks_has_ras[p]) {
                return err_set(e, ERR_USAGE, "%s: place %d point%s (Enter) on the slices first",
                               a->op->name, back, back > 1 ? "s" : "");
            }
            fmt_pt(buf, sizeof buf, ui->picks_ras[p], 3);
            break;
        }
        default:
            break;
        }
        if (need && ui->n_picks < need) {
            return err_set(e, ERR_USAGE, "%s: place %d or more points (Enter) first (--%s)",
                           a->op->name, need, f->name);
        }
        if (buf[0]) {
            int rc = op_args_set(a, f->name, buf, e);
            if (rc) {
                return rc;
            }
            a->val[i].set = true;
        }
    }
    return ERR_OK;
}

/* Gives the job its input from the focused window (and the journal its
 * source: the scan with --axis/--index, or the result file a window shows). */
static int
take_input(Ui *ui, UiWin *w, UiOpJob *j, Err *e)
{
    OpArgs *a = &j->args;
    const Op *op = a->op;
    if (op->in == OPI_VOLUME) {
        if (!ui->vol) {
            return err_set(e, ERR_USAGE, "%s: no scan loaded", op->name);
        }
        j->vol = vol_ref(ui->vol);
        j->in.vol = j->vol;
        return a->n_pos == 0 ? op_args_pos(a, ui->path, e) : ERR_OK;
    }
    if (op->in != OPI_IMAGE && op->in != OPI_IMAGES) {
        return ERR_OK;
    }
    j->img = ui_focus_img(ui, NULL);
    if (!j->img) {
        return err_set(e, ERR_USAGE, "%s: focus an image or slice window first (Tab)", op->name);
    }
    char src[1100];
    int rc = ERR_OK;
    if (w->kind == UIW_SLICE) {
        snprintf(src, sizeof src, "%s", ui->path);
        int va = oslice_voxel_axis(ui->vol, (OsliceAxis)w->axis);
        char idx[32];
        snprintf(idx, sizeof idx, "%ld", ui->cross[va]);
        rc = op_args_set(a, "axis", oslice_axis_name((OsliceAxis)w->axis), e);
        if (!rc) {
            rc = op_args_set(a, "index", idx, e);
        }
    } else {
        snprintf(src, sizeof src, "%s", w->source[0] ? w->source : "IN");
    }
    if (rc) {
        return rc;
    }
    if (op->in == OPI_IMAGES) {
        char nm[1200];
        snprintf(nm, sizeof nm, "a=%s", src);
        rc = op_args_pos(a, nm, e);
        j->in.imgs[0] = j->img;
        j->in.names[0] = a->pos[a->n_pos - 1];
        j->in.n_imgs = 1;
        return rc;
    }
    j->in.img = j->img;
    return a->n_pos == 0 ? op_args_pos(a, src, e) : ERR_OK;
}

void
ui_op_submit(Ui *ui, OpArgs *args)
{
    Err e;
    err_clear(&e);
    UiWin *w = (ui->focus >= 0 && ui->focus < ui->n_wins) ? ui->wins[ui->focus] : NULL;
    const Op *op = args->op;
    UiOpJob *j = calloc(1, sizeof *j);
    if (!j) {
        op_args_free(args);
        ui_say(ui, "out of memory");
        return;
    }
    j->args = *args; /* taken over */
    memset(args, 0, sizeof *args);
    j->in.threads = ui_threads();
    int rc = fill_picks(ui, w, &j->args, &e);
    if (!rc && j->args.n_pos < op->min_pos) {
        rc = take_input(ui, w, j, &e);
    }
    /* an image or volume result is written under this name when the journal
     * is replayed, and later lines read it from there */
    if (!rc && op_args_find(&j->args, "output") >= 0 && !op_given(&j->args, "output")
        && (op->res == OPR_IMAGE || op->res == OPR_VOLUME)) {
        char o[32];
        snprintf(o, sizeof o, "result%d.mha", ui->n_results + 1);
        rc = op_args_set(&j->args, "output", o, &e);
    }
    if (!rc) {
        rc = op_args_complete(&j->args, &e);
    }
    if (rc) {
        ui_say(ui, "%s", e.msg);
        op_job_free(j);
        return;
    }
    char *line = op_format(&j->args, &e);
    const char *detail = op->fields && op->fields[0].kind == OPF_CHOICE
                       ? op_str(&j->args, op->fields[0].name) : NULL;
    snprintf(j->title, sizeof j->title, "%d %s%s%s%s%.30s", ++ui->n_results, op->name,
             detail ? " " : "", detail ? detail : "", w ? " of " : "", w ? w->title : "");
    Job *job = job_new(j->title, op_job_run, j, op_job_free, op_result_free_ui, &e);
    if (!job) { /* job_new has freed j */
        ui_say(ui, "%s", e.msg);
        free(line);
        return;
    }
    job_set_kind(job, UI_JOB_OP);
    if (sched_submit(ui->sched, job, &e)) {
        ui_say(ui, "%s", e.msg);
    } else {
        ui_say(ui, "started: %s", job_name(job));
        if (line) {
            ui_journal(ui, "%s", line);
        }
    }
    free(line);
    job_unref(job);
}

bool
ui_op_generic(Ui *ui, const Op *op, const UiArgs *args)
{
    if (!op || !op->run || (op->flags & OP_NOUI)) {
        return false;
    }
    Err e;
    err_clear(&e);
    OpArgs a;
    op_args_init(&a, op);
    for (int i = 0; i < args->n; i++) {
        if (args->value[i][0] && op_args_set(&a, args->name[i], args->value[i], &e)) {
            ui_say(ui, "%s: %s", op->name, e.msg);
            op_args_free(&a);
            return true;
        }
    }
    ui_op_submit(ui, &a);
    return true;
}

/* ---- results, by kind ---- */

static void
show_measures(Ui *ui, const UiOpResult *r)
{
    size_t k = 0;
    k += (size_t)snprintf(ui->status, sizeof ui->status, "%s:", r->op->name);
    if (r->res.text && r->res.text[0]) {
        k += (size_t)snprintf(ui->status + k, sizeof ui->status - k, " %s", r->res.text);
    }
    for (int i = 0; i < r->res.n_m && k < sizeof ui->status; i++) {
        k += (size_t)snprintf(ui->status + k, sizeof ui->status - k, " %s %.6g%s%s",
                              r->res.m[i].name, r->res.m[i].value, r->res.m[i].unit ? " " : "",
                              r->res.m[i].unit ? r->res.m[i].unit : "");
    }
}

void
ui_op_collect(Ui *ui, Job *j)
{
    Err e;
    UiOpResult *r = job_take_result(j);
    if (!r) {
        return;
    }
    OpResult *res = &r->res;
    const char *title = res->title[0] ? res->title : r->title;
    char t[80];
    snprintf(t, sizeof t, "%s", r->title);
    if (res->kind == OPR_IMAGE && res->img) {
        UiWin *w = ui_win_add(ui, UIW_IMAGE, t);
        if (w) {
            w->img = res->img;
            res->img = NULL;
            snprintf(w->source, sizeof w->source, "%s", r->source);
            if (res->window[1] > res->window[0]) {
                w->lo = res->window[0];
                w->hi = res->window[1];
            } else if (pctl_img(w->img, 0.5, 99.5, &w->lo, &w->hi, &e) || !(w->hi > w->lo)) {
                w->hi = w->lo + 1;
            }
            w->cx = w->img->w / 2;
            w->cy = w->img->h / 2;
        }
        ui_say(ui, "done: %s (%.2f s)", job_name(j), job_elapsed(j));
    } else if (res->kind == OPR_PLOT && res->x && res->y) {
        UiWin *w = ui_win_add(ui, UIW_PLOT, t);
        if (w) {
            w->plot_x = res->x;
            w->plot_y = res->y;
            w->plot_y2 = res->y2;
            res->x = res->y = res->y2 = NULL;
            w->plot_n = res->n;
            w->plot_style = res->plot_style;
            snprintf(w->plot_xlabel, sizeof w->plot_xlabel, "%s", res->xlabel);
            snprintf(w->plot_ylabel, sizeof w->plot_ylabel, "%s", res->ylabel);
        }
        show_measures(ui, r);
    } else if (res->kind == OPR_VOLUME && res->vol && r->source[0]) {
        if (vio_write(r->source, res->vol, &e)) {
            ui_say(ui, "%s", e.msg);
        } else {
            ui_say(ui, "wrote %s", r->source);
        }
    } else if (res->kind == OPR_TEXT && res->text) {
        const char *lines[64];
        int n = 0;
        for (char *p = res->text; p && *p && n < 64; n++) {
            lines[n] = p;
            p = strchr(p, '\n');
            if (p) {
                *p++ = '\0';
            }
        }
        ui_popup(ui, title, lines, n);
    } else {
        show_measures(ui, r);
    }
    op_result_free_ui(r);
}
