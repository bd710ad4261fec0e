/* ui_run.c - runs an operation of the table (src/ops) in the viewer: its
 * arguments from the item's presets, the form and the points placed; its input
 * from the focused window; its computation as a job (the same run function
 * as the command line); its result to a window by the result's kind; its
 * journal line from op_format, so that every line replays. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../alg/oslice.h"
#include "../alg/pctl.h"
#include "../core/alloc.h"
#include "../io/meshio.h"
#include "../io/rfile.h"
#include "../io/vio.h"
#include "../show/plot.h"
#include "../cli/cli.h"
#include "ui_int.h"

typedef struct UiOpJob {
    OpArgs args;
    OpIn in;
    Img *img;           /* owned input image */
    Vol *vol;           /* a reference of its own */
    int num;            /* the result's number (windows are numbered) */
    char *line;         /* its journal line (owned) */
    bool auto_out;      /* -o resultN.mha is the viewer's choice, not the user's */
    char title[80];
} UiOpJob;

typedef struct UiOpResult {
    OpResult res;
    const Op *op;
    int num;
    char *line;         /* the journal line (owned) */
    char title[80], source[160];
} UiOpResult;

static void
op_job_free(void *p)
{
    UiOpJob *j = p;
    if (j) {
        op_args_free(&j->args);
        free(j->line);
        img_free(j->img);
        vol_unref(j->vol);
        for (int i = 0; i < j->in.n_files; i++) {
            alloc_free(j->in.files[i].data);
        }
        free(j);
    }
}

static void
op_result_free_ui(void *p)
{
    UiOpResult *r = p;
    if (r) {
        op_result_free(&r->res);
        free(r->line);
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
    if (j->auto_out && r->res.kind == OPR_IMAGE && r->res.img && r->res.img->nc > 1) {
        /* a colour picture (cutout) cannot be a volume: the line writes a PNG */
        char o[32], *line;
        snprintf(o, sizeof o, "result%d.png", j->num);
        if (op_args_set(&j->args, "output", o, e) || !(line = op_format(&j->args, e))) {
            op_result_free_ui(r);
            return e->code ? e->code : ERR_NOMEM;
        }
        free(j->line);
        j->line = line;
    }
    r->op = j->args.op;
    r->num = j->num;
    r->line = j->line;
    j->line = NULL;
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

/* Whether field f takes effect with the values of a so far: its .when
 * ("op=gaussian|invgauss", "rehearse=yes", "curve=no") holds, or names a field
 * the op lacks (section_curve shares section's list).  A plane section (an op
 * with a `curve` flag, off) takes no slice points, axis or index: its run
 * refuses them. */
bool
ui_field_applies(const OpArgs *a, const OpField *f)
{
    int ci = op_args_find(a, "curve");
    if (ci >= 0 && a->f[ci]->kind == OPF_FLAG && !op_flag(a, "curve")
        && (f->kind == OPF_POINTS || !strcmp(f->name, "axis") || !strcmp(f->name, "index"))) {
        return false;
    }
    if (!f->when) {
        return true;
    }
    const char *eq = strchr(f->when, '=');
    char name[64];
    snprintf(name, sizeof name, "%.*s", eq ? (int)(eq - f->when) : (int)strlen(f->when),
             f->when);
    int i = op_args_find(a, name);
    if (i < 0) {
        return true;
    }
    const char *want = eq ? eq + 1 : "yes";
    const char *have = a->f[i]->kind == OPF_FLAG ? (op_flag(a, name) ? "yes" : "no")
                     : op_str(a, name) ? op_str(a, name) : "";
    size_t hl = strlen(have);
    for (const char *p = want; p; p = strchr(p, '|') ? strchr(p, '|') + 1 : NULL) {
        if (strncmp(p, have, hl) == 0 && (p[hl] == '|' || p[hl] == '\0')) {
            return true;
        }
    }
    return false;
}

/* Fills the fields the viewer takes from its crosshair and the points placed,
 * unless a form or preset gave them (or their .when does not hold).  ERR_USAGE
 * saying what to place first; lax (a form's first values) fills what it can. */
static int
fill_picks(Ui *ui, UiWin *w, OpArgs *a, bool lax, Err *e)
{
    if (!w) {
        w = (ui->focus >= 0 && ui->focus < ui->n_wins) ? ui->wins[ui->focus] : NULL;
    }
    for (int i = 0; i < a->n; i++) {
        const OpField *f = a->f[i];
        if (f->pick == OPP_NONE || a->val[i].set || !ui_field_applies(a, f)) {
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
        case OPP_PICKS_PX: {
            /* the k-th of c point (or region) fields takes its share of the last
             * points placed: profile --from the one before the last, --to the
             * last; compare --roi1 the two before --roi2's */
            int c = 0, kth = 0;
            for (int q = 0; q < a->n; q++) {
                if (a->f[q]->pick == OPP_PICKS_PX && a->f[q]->kind == f->kind) {
                    kth = q == i ? c : kth;
                    c++;
                }
            }
            const char *shape = f->kind == OPF_ROI && op_has(a, "shape") ? op_str(a, "shape")
                              : "rect";
            bool all = f->kind == OPF_POINTS
                    || (f->kind == OPF_ROI && strcmp(shape, "rect") && strcmp(shape, "circle"));
            int per = f->kind == OPF_POINT ? 1 : 2;
            need = all ? (f->kind == OPF_ROI ? 3 : 2) : per * c;
            if (ui->n_picks < need) {
                break;
            }
            int p0 = all ? 0 : ui->n_picks - per * (c - kth), p1 = all ? ui->n_picks : p0 + per;
            if (f->kind == OPF_ROI) {
                k += (size_t)snprintf(buf, sizeof buf, "%s:", shape);
            }
            const double *q0 = ui->picks[p0], *q1 = ui->picks[p1 - 1];
            if (f->kind == OPF_ROI && !strcmp(shape, "rect")) {
                snprintf(buf + k, sizeof buf - k, "%.10g,%.10g,%.10g,%.10g", fmin(q0[0], q1[0]),
                         fmin(q0[1], q1[1]), fmax(q0[0], q1[0]), fmax(q0[1], q1[1]));
                break;
            }
            if (f->kind == OPF_ROI && !strcmp(shape, "circle")) {
                snprintf(buf + k, sizeof buf - k, "%.10g,%.10g,%.10g", q0[0], q0[1],
                         hypot(q1[0] - q0[0], q1[1] - q0[1]));
                break;
            }
            const char *sep = f->kind == OPF_ROI ? "," : ";";
            for (int p = p0; p < p1 && k + 64 < sizeof buf; p++) {
                k += (size_t)snprintf(buf + k, sizeof buf - k, "%s%.10g,%.10g", p > p0 ? sep : "",
                                      ui->picks[p][0], ui->picks[p][1]);
            }
            break;
        }
        case OPP_PICKS_RAS:
            for (int p = 0; p < ui->n_picks && k + 96 < sizeof buf; p++) {
                if (!ui->picks_has_ras[p]) {
                    if (lax) {
                        break;
                    }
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
                if (lax) {
                    break;
                }
                return err_set(e, ERR_USAGE, "%s: place %d point%s (Enter) on the slices first",
                               a->op->name, back, back > 1 ? "s" : "");
            }
            fmt_pt(buf, sizeof buf, ui->picks_ras[p], 3);
            break;
        }
        default:
            break;
        }
        if (need && ui->n_picks < need && lax) {
            continue;
        }
        if (need && ui->n_picks < need) {
            return err_set(e, ERR_USAGE, "%s: place %d or more points (Enter) first (--%s)",
                           a->op->name, need, f->name);
        }
        if (buf[0]) {
            int rc = op_args_set(a, f->name, buf, e);
            if (rc && lax) {
                continue;
            }
            if (rc) {
                return rc;
            }
            a->val[i].set = true;
        }
    }
    return ERR_OK;
}

int
ui_fill_picks(Ui *ui, UiWin *w, OpArgs *a, Err *e)
{
    return fill_picks(ui, w, a, false, e);
}

void
ui_fill_picks_lax(Ui *ui, UiWin *w, OpArgs *a)
{
    Err e;
    fill_picks(ui, w, a, true, &e);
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
        /* points placed on a slice (section_curve, area): which slice */
        int ai = op_args_find(a, "axis");
        if (w && w->kind == UIW_SLICE && ai >= 0 && !op_given(a, "axis")
            && ui_field_applies(a, a->f[ai])) {
            char idx[32];
            snprintf(idx, sizeof idx, "%ld",
                     ui->cross[oslice_voxel_axis(ui->vol, (OsliceAxis)w->axis)]);
            int rc = op_args_set(a, "axis", oslice_axis_name((OsliceAxis)w->axis), e);
            rc = rc ? rc : op_args_find(a, "index") >= 0 ? op_args_set(a, "index", idx, e) : 0;
            if (rc) {
                return rc;
            }
        }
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

/* An image of a named file: the file's slice the line's --axis/--index ask for. */
static int
load_img(const OpArgs *a, const char *path, Img **out, Err *e)
{
    Vol *v;
    int rc = vio_read(&v, path, NULL, e);
    if (rc) {
        return rc;
    }
    OsliceAxis ax = op_has(a, "axis") ? oslice_axis_from_name(op_str(a, "axis")) : OSLICE_AXIAL;
    long idx = op_has(a, "index") ? op_int(a, "index") : oslice_count(v, ax) / 2;
    rc = oslice_extract(out, v, ax, idx, op_flag(a, "neurological") ? OSLICE_NEUROLOGICAL
                                                                    : OSLICE_RADIOLOGICAL, e);
    vol_unref(v);
    return rc;
}

/* The input files a `:` line names itself (the first NAME=FILE for calc). */
static int
load_named(UiOpJob *j, Err *e)
{
    const OpArgs *a = &j->args;
    if (a->op->in == OPI_VOLUME) {
        int rc = vio_read(&j->vol, a->pos[0], NULL, e);
        j->in.vol = j->vol;
        return rc;
    }
    if (a->op->in == OPI_IMAGE) {
        int rc = load_img(a, a->pos[0], &j->img, e);
        j->in.img = j->img;
        return rc;
    }
    for (int i = 0; a->op->in == OPI_IMAGES && i < a->n_pos; i++) {
        const char *eq = strchr(a->pos[i], '=');
        if (eq && eq > a->pos[i] && !strchr(a->pos[i], ' ') && !j->img) {
            int rc = load_img(a, eq + 1, &j->img, e);
            if (rc) {
                return rc;
            }
            j->in.imgs[0] = j->img;
            j->in.names[0] = a->pos[i];
            j->in.n_imgs = 1;
        }
    }
    return ERR_OK;
}

/* The files of the OPF_INFILE fields given (measure volume --contours): read
 * here, as the command line reads them, since a run reads no file itself. */
static int
load_infiles(UiOpJob *j, Err *e)
{
    const OpArgs *a = &j->args;
    for (int i = 0; i < a->n; i++) {
        const char *path = a->val[i].has ? a->val[i].text : NULL;
        if (!(a->f[i]->flags & OPF_INFILE) || !path || j->in.n_files >= OP_MAX_INFILES) {
            continue;
        }
        OpInFile *fl = &j->in.files[j->in.n_files];
        int rc = rfile_slurp(path, OP_INFILE_MAX, &fl->data, &fl->len, e);
        if (rc) {
            return rc;
        }
        fl->field = a->f[i]->name;
        fl->path = path; /* the args live as long as the job */
        j->in.n_files++;
    }
    return ERR_OK;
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
    int rc = ui_fill_picks(ui, w, &j->args, &e);
    bool named = op->in == OPI_IMAGES ? j->args.n_pos >= 2 : j->args.n_pos >= op->min_pos;
    if (!rc && !named) {
        rc = take_input(ui, w, j, &e);
    } else if (!rc && op->in != OPI_NONE) {
        rc = load_named(j, &e);
    }
    /* an image or volume result is written under this name when the journal
     * is replayed, and later lines read it from there */
    if (!rc && op_args_find(&j->args, "output") >= 0 && !op_given(&j->args, "output")
        && (op->res == OPR_IMAGE || op->res == OPR_VOLUME)) {
        char o[32];
        snprintf(o, sizeof o, "result%d.mha", ui->n_results + 1);
        rc = op_args_set(&j->args, "output", o, &e);
        j->auto_out = true;
    }
    /* numbers are journalled as JSON: a replay prints them to compare */
    bool mesh_shown = op->res == OPR_MESH && !op_has(&j->args, "output");
    if (!rc && (op->res == OPR_MEASURES || op->res == OPR_PLOT || op->res == OPR_TEXT
                || mesh_shown) && op_args_find(&j->args, "json") >= 0) {
        rc = op_args_set(&j->args, "json", "yes", &e);
    }
    if (!rc) {
        rc = op_args_complete(&j->args, &e);
    }
    if (!rc) {
        rc = load_infiles(j, &e);
    }
    if (rc) {
        ui_say(ui, "%s", e.msg);
        op_job_free(j);
        return;
    }
    char *line = op_format(&j->args, &e);
    const char *detail = op->fields && op->fields[0].kind == OPF_CHOICE
                       ? op_str(&j->args, op->fields[0].name) : NULL;
    j->num = ++ui->n_results;
    snprintf(j->title, sizeof j->title, "%d %s%s%s%s%.30s", j->num, op->name,
             detail ? " " : "", detail ? detail : "", w ? " of " : "", w ? w->title : "");
    /* journalled when it is done (ui_op_collect): a failed or cancelled job
     * leaves no line that would fail, or write what nobody saw, on replay */
    j->line = line ? strdup(line) : NULL;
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
    }
    free(line);
    job_unref(job);
}

/* ---- results, by kind ---- */

static void
show_measures(Ui *ui, const UiOpResult *r)
{
    char name[80];
    size_t k = (size_t)snprintf(ui->status, sizeof ui->status, "%s:",
                                op_cli_name(r->op, name, sizeof name));
    if (r->res.text && r->res.text[0]) {
        k += (size_t)snprintf(ui->status + k, sizeof ui->status - k, " %.200s", r->res.text);
    }
    for (int i = 0; i < r->res.n_m && k < sizeof ui->status; i++) {
        const OpMeasure *m = &r->res.m[i];
        /* "distance_mm" with unit mm reads "distance 10.00 mm" */
        size_t nl = strlen(m->name), ul = m->unit ? strlen(m->unit) : 0;
        int keep = (int)nl;
        if (ul && nl > ul + 1 && strcmp(m->name + nl - ul, m->unit) == 0
            && m->name[nl - ul - 1] == '_') {
            keep = (int)(nl - ul - 1);
        } else if (m->unit && !strcmp(m->unit, "degrees") && nl > 4
                   && !strcmp(m->name + nl - 4, "_deg")) {
            keep = (int)(nl - 4); /* "angle_deg" in degrees reads "angle 45.00 degrees" */
        }
        /* a count reads "samples 11", a quantity "distance 10.00 mm" */
        bool count = !m->unit && m->value == floor(m->value) && fabs(m->value) < 1e15;
        k += (size_t)snprintf(ui->status + k, sizeof ui->status - k, "%s %.*s %.*f%s%s",
                              i ? "," : "", keep, m->name, count ? 0 : 2, m->value,
                              m->unit ? " " : "", m->unit ? m->unit : "");
    }
    if (k >= sizeof ui->status) {
        ui->status[sizeof ui->status - 1] = '\0';
    }
}


void
ui_keep_result(Ui *ui, const char *line, const char *name, const OpResult *res)
{
    if (!ui->results || !line) {
        return;
    }
    Err e;
    char path[2048];
    if (res->kind == OPR_IMAGE && res->img && name && name[0]) {
        snprintf(path, sizeof path, "%s/%s", ui->results, name);
        if (cli_img_write(path, res->img, res->window[0], res->window[1], true) != CLI_OK) {
            ui_say(ui, "--results: cannot write %s", path);
        }
        return;
    }
    /* numbers: the journal line, then name=value pairs, one line per result */
    snprintf(path, sizeof path, "%s/measures.txt", ui->results);
    FILE *fp = fopen(path, "a");
    if (!fp) {
        ui_say(ui, "--results: cannot append to %s", path);
        return;
    }
    fprintf(fp, "%s", line);
    for (int i = 0; i < res->n_m; i++) {
        fprintf(fp, "\t%s=%.17g", res->m[i].name, res->m[i].value);
    }
    fputc('\n', fp);
    fclose(fp);
    (void)e;
}

/* Shows text (cut into its lines, in place) in a box until a key is pressed. */
static void
popup_text(Ui *ui, const char *title, char *text)
{
    const char *lines[80];
    int n = 0;
    for (char *p = text; p && *p && n < 80; n++) {
        lines[n] = p;
        p = strchr(p, '\n');
        if (p) {
            *p++ = '\0';
        }
    }
    ui_popup(ui, title, lines, n);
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
    if (r->line) {
        ui_journal(ui, "%s", r->line);
    }
    ui_keep_result(ui, r->line, r->source, res);
    const char *title = res->title[0] ? res->title : r->title;
    char t[80];
    if (res->title[0]) {
        snprintf(t, sizeof t, "%d %.60s", r->num, res->title);
    } else {
        snprintf(t, sizeof t, "%s", r->title);
    }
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
    } else if (res->kind == OPR_MESH && r->source[0]) {
        if (meshio_write(r->source, &res->mesh, &e)) {
            ui_say(ui, "%s", e.msg);
        } else {
            ui_say(ui, "%s: %zu triangles written to %s", job_name(j), res->mesh.n_tri,
                   r->source);
        }
    } else if (res->kind == OPR_FRAMES && res->n_frames > 0 && res->frames[0].img) {
        /* an animation (a rehearsal typed at ':'): its last frame, the deepest */
        UiWin *w = ui_win_add(ui, UIW_IMAGE, t);
        if (w) {
            OpFrame *f = &res->frames[res->n_frames - 1];
            w->img = f->img;
            f->img = NULL;
            w->lo = 0;
            w->hi = 255;
            w->cx = w->img->w / 2;
            w->cy = w->img->h / 2;
        }
        show_measures(ui, r);
    } else if (res->kind == OPR_MESH) {
        UiWin *w = ui_win_add(ui, UIW_SURFACE, t);
        Mesh *m = w ? malloc(sizeof *m) : NULL;
        if (m) {
            *m = res->mesh; /* the window takes the mesh over */
            mesh_init(&res->mesh);
            w->mesh = m;
            w->zoom = 1;
        }
        show_measures(ui, r);
    } else if (res->kind == OPR_VOLUME && res->vol && r->source[0]) {
        if (vio_write(r->source, res->vol, &e)) {
            ui_say(ui, "%s", e.msg);
        } else {
            ui_say(ui, "wrote %s", r->source);
        }
    } else if (res->kind == OPR_TEXT && res->text) {
        popup_text(ui, title, res->text);
    } else {
        show_measures(ui, r);
    }
    op_result_free_ui(r);
}

/* ---- the `:` prompt ---- */

/* Splits line into words as sh would for plain words and quotes ('..', "..",
 * backslash); returns the count, or -1 for an open quote or too many words. */
static int
split_words(char *line, char **argv, int max)
{
    int n = 0;
    char *r = line, *w = line;
    while (*r) {
        while (*r == ' ' || *r == '\t') {
            r++;
        }
        if (!*r) {
            break;
        }
        if (n >= max) {
            return -1;
        }
        argv[n++] = w;
        char q = 0;
        while (*r && (q || (*r != ' ' && *r != '\t'))) {
            if (q && *r == q) {
                q = 0;
                r++;
            } else if (!q && (*r == '\'' || *r == '"')) {
                q = *r++;
            } else if (*r == '\\' && q != '\'' && r[1]) {
                *w++ = r[1];
                r += 2;
            } else {
                *w++ = *r++;
            }
        }
        if (q) {
            return -1;
        }
        if (*r) {
            r++;
        }
        *w++ = '\0';
    }
    return n;
}

void
ui_command_run(Ui *ui, const char *text)
{
    char line[4096];
    char *argv[OP_MAX_POS + 64];
    snprintf(line, sizeof line, "%s", text);
    int argc = split_words(line, argv, (int)(sizeof argv / sizeof argv[0]));
    int first = argc > 0 && strcmp(argv[0], "anamica") == 0 ? 1 : 0;
    if (argc < 0) {
        ui_say(ui, ": an open quote, or too many words");
        return;
    }
    if (argc <= first) {
        return;
    }
    int used;
    const Op *op = op_find_argv(argc - first, argv + first, &used);
    if (!op || !op->run || (op->flags & OP_NOUI)) {
        ui_say(ui, ":%s is not a command the viewer runs (anamica ops lists them)",
               argv[first]);
        return;
    }
    Err e;
    err_clear(&e);
    OpArgs a;
    bool help;
    /* parsed as the command line parses it, inputs optional: the focused window's */
    int rc = op_parse_opts(&a, op, argc - first - used + 1, argv + first + used - 1, &help, &e);
    if (rc) {
        ui_say(ui, "%s: %s", op->name, e.msg);
        op_args_free(&a);
        return;
    }
    if (help) {
        char *buf = NULL;
        size_t len = 0;
        FILE *fp = open_memstream(&buf, &len);
        if (fp) {
            op_help(fp, op);
            fclose(fp);
            popup_text(ui, op->name, buf);
        }
        free(buf);
        op_args_free(&a);
        return;
    }
    ui_op_submit(ui, &a);
}
