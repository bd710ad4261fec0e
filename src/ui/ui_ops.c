/* ui_ops.c - what each operation of the table (src/script/optable.c) does in
 * the viewer.  Computations run as jobs on the scheduler: the job gets a
 * copy of its input image and its arguments, never touches curses, and its
 * result becomes a new window when the UI collects it. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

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

static double
ui_arg_num(const UiArgs *a, const char *name, double def)
{
    const char *v = ui_arg(a, name, NULL);
    char *end;
    double x = v ? strtod(v, &end) : def;
    return (v && *end == '\0' && isfinite(x)) ? x : def;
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
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > 64 ? 64 : (int)n;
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

/* "FILE --axis A --index N" or the window's own source, for the journal. */
static void
ui_source(Ui *ui, const UiWin *w, char *buf, size_t len)
{
    if (w && w->kind == UIW_SLICE && ui->vol) {
        int va = oslice_voxel_axis(ui->vol, (OsliceAxis)w->axis);
        snprintf(buf, len, "%.100s --axis %s --index %ld", ui->path,
                 oslice_axis_name((OsliceAxis)w->axis),
                 ui->cross[va]);
    } else if (w && w->source[0]) {
        snprintf(buf, len, "%s", w->source);
    } else {
        snprintf(buf, len, "IN");
    }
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

/* ---- image jobs ---- */

typedef struct UiImgJob {
    int op;              /* index into optable_ops */
    Img *in;             /* owned */
    UiArgs args;
    char title[80], source[160];
} UiImgJob;

typedef struct UiImgResult {
    Img *img;
    char title[80], source[160];
} UiImgResult;

static void
ui_img_job_free(void *p)
{
    UiImgJob *j = p;
    if (j) {
        img_free(j->in);
        free(j);
    }
}

static void
ui_img_result_free(void *p)
{
    UiImgResult *r = p;
    if (r) {
        img_free(r->img);
        free(r);
    }
}

/* Wraps a job's image as its result (taking r over, freeing it on failure). */
static int
ui_img_result_hand(void **out, Img *r, const char *title, const char *source, Err *e)
{
    UiImgResult *res = calloc(1, sizeof *res);
    if (!res) {
        img_free(r);
        return err_set(e, ERR_NOMEM, "out of memory");
    }
    res->img = r;
    snprintf(res->title, sizeof res->title, "%s", title);
    snprintf(res->source, sizeof res->source, "%s", source);
    *out = res;
    return ERR_OK;
}

static bool
ui_parse_range(const char *s, double *lo, double *hi)
{
    return s && s[0] && strchr(s + 1, ':') && sscanf(s, "%lf", lo) == 1
        && sscanf(strchr(s + 1, ':') + 1, "%lf", hi) == 1 && *hi > *lo;
}

static int
ui_img_job_run(void **out, void *ctx, Progress *pg, Err *e)
{
    UiImgJob *j = ctx;
    const char *op = optable_ops[j->op].name;
    const UiArgs *a = &j->args;
    Img *r = NULL;
    int rc = ERR_OK;
    if (strcmp(op, "filter") == 0) {
        const char *f = ui_arg(a, "op", "gaussian");
        if (strcmp(f, "gaussian") == 0) {
            rc = filt_gauss(&r, j->in, ui_arg_num(a, "sigma", 1), e);
        } else if (strcmp(f, "lowpass") == 0) {
            rc = filt_lowpass(&r, j->in, (int)ui_arg_num(a, "size", 3), e);
        } else if (strcmp(f, "invgauss") == 0) {
            rc = filt_invgauss(&r, j->in, ui_arg_num(a, "sigma", 1), ui_arg_num(a, "amount", 1),
                               e);
        } else if (strcmp(f, "highpass") == 0) {
            rc = filt_highpass(&r, j->in, (int)ui_arg_num(a, "size", 3), e);
        } else if (strcmp(f, "sobel") == 0) {
            const char *c = ui_arg(a, "component", "mag");
            rc = filt_sobel(&r, j->in, c[0] == 'x' ? FILT_SOBEL_X : c[0] == 'y' ? FILT_SOBEL_Y
                                                                  : FILT_SOBEL_MAG, e);
        } else if (strcmp(f, "laplacian") == 0) {
            rc = filt_laplace(&r, j->in, (int)ui_arg_num(a, "neighbours", 4), e);
        } else {
            rc = err_set(e, ERR_USAGE, "unknown filter '%s'", f);
        }
    } else if (strcmp(op, "calc") == 0) {
        const char *names[1] = { "a" };
        const Img *imgs[1] = { j->in };
        rc = calc_run(&r, ui_arg(a, "expr", "b = a"), names, imgs, 1, e);
    } else if (strcmp(op, "equalize") == 0) {
        double lo, hi;
        rc = ui_parse_range(ui_arg(a, "range", NULL), &lo, &hi) ? histeq_range(&r, j->in, lo, hi, e)
                                                                : histeq_img(&r, j->in, e);
    } else if (strcmp(op, "zoom") == 0) {
        int w = 0, h = 0;
        if (sscanf(ui_arg(a, "size", ""), "%dx%d", &w, &h) != 2 || w < 1 || h < 1) {
            rc = err_set(e, ERR_USAGE, "zoom: size must be WxH, e.g. 512x512");
        } else {
            rc = zoom_bilinear(&r, j->in, w, h, e);
        }
    } else if (strcmp(op, "rotate") == 0) {
        rc = rot_quarter(&r, j->in, (int)ui_arg_num(a, "quarter-turns", 1), e);
    } else if (strcmp(op, "window") == 0) {
        double lo, hi;
        size_t kept;
        if (!ui_parse_range(ui_arg(a, "range", NULL), &lo, &hi)) {
            rc = err_set(e, ERR_USAGE, "window: range must be LO:HI with LO < HI");
        } else {
            rc = iwin_apply(&r, j->in, lo, hi, strcmp(ui_arg(a, "outside", "no"), "yes") == 0,
                            &kept, e);
        }
    } else if (strcmp(op, "roi") == 0) {
        static const char *const kinds[] = { "rect", "poly", "circle", "bspline" };
        const char *shape = ui_arg(a, "shape", "rect");
        int k = 0;
        while (k < 4 && strcmp(kinds[k], shape) != 0) {
            k++;
        }
        Roi *roi = NULL;
        if (k == 4) {
            rc = err_set(e, ERR_USAGE, "roi: unknown shape '%s'", shape);
        } else if ((rc = roi_parse(&roi, (RoiKind)k, ui_arg(a, "region", ""), e)) == ERR_OK) {
            size_t count;
            rc = roi_apply(&r, j->in, roi, strcmp(ui_arg(a, "outside", "no"), "yes") == 0,
                           strcmp(ui_arg(a, "crop", "no"), "yes") == 0, NULL, &count, e);
        }
        roi_free(roi);
    } else {
        rc = err_set(e, ERR_UNSUPPORTED, "%s does not run as an image job", op);
    }
    if (rc == ERR_OK && progress_cancelled(pg)) {
        img_free(r);
        return ERR_CANCELLED;
    }
    if (rc) {
        img_free(r);
        return rc;
    }
    return ui_img_result_hand(out, r, j->title, j->source, e);
}

static void
ui_img_job_submit(Ui *ui, int op, const UiArgs *args)
{
    Err e;
    UiWin *w;
    Img *in = ui_focus_img(ui, &w);
    if (!in) {
        ui_say(ui, "%s: focus an image or slice window first (Tab)", optable_ops[op].name);
        return;
    }
    UiImgJob *j = calloc(1, sizeof *j);
    if (!j) {
        img_free(in);
        return;
    }
    j->op = op;
    j->in = in;
    j->args = *args;
    const char *name = optable_ops[op].name;
    const char *detail = strcmp(name, "filter") == 0 ? ui_arg(args, "op", "")
                       : strcmp(name, "calc") == 0 ? ui_arg(args, "expr", "") : "";
    snprintf(j->title, sizeof j->title, "%d %s%s%s of %.30s", ++ui->n_results, name,
             detail[0] ? " " : "", detail, w->title);
    char src[160];
    ui_source(ui, w, src, sizeof src);
    /* the journal line: the same operation as a batch command */
    char line[1024];
    int n = snprintf(line, sizeof line, "anamica %s", name);
    if (strcmp(name, "calc") == 0) {
        n += snprintf(line + n, sizeof line - (size_t)n, " '%s' a=%s", ui_arg(args, "expr", ""),
                      src);
    } else {
        n += snprintf(line + n, sizeof line - (size_t)n, " %s", src);
        for (int i = 0; i < args->n && n < (int)sizeof line - 64; i++) {
            if (args->value[i][0]) {
                n += snprintf(line + n, sizeof line - (size_t)n, " --%s %s", args->name[i],
                              args->value[i]);
            }
        }
    }
    snprintf(line + n, sizeof line - (size_t)n, " -o result%d.mha", ui->n_results);
    snprintf(j->source, sizeof j->source, "result%d.mha", ui->n_results);
    Job *job = job_new(j->title, ui_img_job_run, j, ui_img_job_free, ui_img_result_free, &e);
    if (!job) { /* job_new has freed j */
        ui_say(ui, "%s", e.msg);
        return;
    }
    if (sched_submit(ui->sched, job, &e)) {
        ui_say(ui, "%s", e.msg);
    } else {
        ui_say(ui, "started: %s", job_name(job));
        ui_journal(ui, "%s", line);
    }
    job_unref(job);
}

typedef struct UiIsoResult UiIsoResult;
typedef struct UiVrenResult UiVrenResult;
static void ui_iso_collect(Ui *ui, Job *j, UiIsoResult *r);
static void ui_vren_collect(Ui *ui, Job *job, UiVrenResult *r);
static void ui_vren_ended(Ui *ui, Job *j);
static UiWin *ui_vren_win_of_job(Ui *ui, uint64_t id);
static void ui_vren_result_free(void *p);
static void ui_iso_result_free(void *p);
#define UI_ISO_PREFIX "isosurface"

void
ui_jobs_collect(Ui *ui)
{
    Err e;
    sched_wake_drain(ui->sched);
    Job *j;
    while ((j = sched_completed_pop(ui->sched)) != NULL) {
        JobState st = job_state(j);
        if (job_kind(j) == UI_JOB_OP) {
            if (st == JOB_DONE) {
                ui_op_collect(ui, j);
            } else if (st == JOB_FAILED) {
                ui_say(ui, "%s failed: %s", job_name(j), job_err(j)->msg);
            } else if (st == JOB_CANCELLED) {
                ui_say(ui, "cancelled: %s", job_name(j));
            }
            job_unref(j);
            continue;
        }
        bool vren = job_kind(j) == UI_JOB_VREN;
        if (st == JOB_DONE && vren) {
            UiVrenResult *vr = job_take_result(j);
            if (vr) {
                ui_vren_collect(ui, j, vr);
                ui_vren_result_free(vr);
            }
        } else if (st == JOB_CANCELLED && vren && !ui_vren_win_of_job(ui, job_id(j))) {
            /* cancelled for a newer view of its window: nothing to say */
        } else if (st == JOB_DONE && job_kind(j) == UI_JOB_ISO) {
            UiIsoResult *ir = job_take_result(j);
            if (ir) {
                ui_iso_collect(ui, j, ir);
                ui_iso_result_free(ir);
            }
        } else if (st == JOB_DONE) {
            UiImgResult *r = job_take_result(j);
            if (r) {
                UiWin *w = ui_win_add(ui, UIW_IMAGE, r->title);
                if (w) {
                    w->img = r->img;
                    r->img = NULL;
                    snprintf(w->source, sizeof w->source, "%s", r->source);
                    if (pctl_img(w->img, 0.5, 99.5, &w->lo, &w->hi, &e) || !(w->hi > w->lo)) {
                        w->hi = w->lo + 1;
                    }
                    w->cx = w->img->w / 2;
                    w->cy = w->img->h / 2;
                }
                ui_img_result_free(r);
                ui_say(ui, "done: %s (%.2f s)", job_name(j), job_elapsed(j));
            }
        } else if (st == JOB_FAILED) {
            ui_say(ui, "%s failed: %s", job_name(j), job_err(j)->msg);
        } else if (st == JOB_CANCELLED) {
            ui_say(ui, "cancelled: %s", job_name(j));
        }
        if (vren && st != JOB_DONE) {
            ui_vren_ended(ui, j);
        }
        job_unref(j);
    }
    ui->full_redraw = true;
}

/* ---- jobs over the volume that give an image: sections, cut-outs ---- */

typedef struct UiVolJob {
    Vol *vol;               /* a reference of its own */
    char op[24];
    UiArgs args;
    double p[3];            /* the crosshair, patient mm */
    Img *slice;             /* section_curve: the slice the points were placed on */
    double xy[128];
    int n;
    char title[80], source[160];
} UiVolJob;

static void
ui_vol_job_free(void *p)
{
    UiVolJob *j = p;
    if (j) {
        vol_unref(j->vol);
        img_free(j->slice);
        free(j);
    }
}

static bool
ui_vec3(const char *s, double v[3])
{
    return s && sscanf(s, "%lf,%lf,%lf", &v[0], &v[1], &v[2]) == 3;
}

static int
ui_vol_job_run(void **out, void *ctx, Progress *pg, Err *e)
{
    UiVolJob *j = ctx;
    Img *r = NULL;
    int rc = ERR_OK;
    if (strcmp(j->op, "section") == 0) {
        SectPlane pl;
        SectOpts so;
        section_opts_default(&so);
        so.spacing = ui_arg_num(&j->args, "spacing", 0);
        double n[3], a[4];
        const char *ang = ui_arg(&j->args, "angles", NULL);
        if (ang && sscanf(ang, "%lf,%lf,%lf,%lf", &a[0], &a[1], &a[2], &a[3]) == 4) {
            rc = section_plane_angles(&pl, j->p, a[0], a[1], a[2], a[3], e);
        } else if (ui_vec3(ui_arg(&j->args, "normal", "0,0.5,1"), n)) {
            rc = section_plane_normal(&pl, j->p, n, e);
        } else {
            rc = err_set(e, ERR_USAGE, "section: give the normal as NX,NY,NZ");
        }
        SectInfo info;
        if (!rc) {
            rc = section_extract(&r, j->vol, &pl, &so, &info, pg, e);
        }
    } else if (strcmp(j->op, "section_curve") == 0) {
        CSectOpts co;
        csection_opts_default(&co);
        co.depth = ui_arg_num(&j->args, "depth", 0);
        CSection *cs = NULL;
        rc = csection_extract(&cs, j->vol, j->slice, j->xy, j->n, &co, pg, e);
        if (!rc) {
            r = cs->img;
            cs->img = NULL;
        }
        csection_free(cs);
    } else if (strcmp(j->op, "cutout") == 0) {
        double n[3], lo, hi;
        CutOpts co;
        cutout_opts_default(&co);
        pctl_vol(j->vol, 30, 99, &lo, &hi, e);
        co.level = ui_arg_num(&j->args, "level", lo + 0.25 * (hi - lo));
        co.view.az = 30;
        co.view.el = 15;
        co.view.w = co.view.h = 512;
        if (!ui_vec3(ui_arg(&j->args, "normal", "0,1,0"), n)) {
            rc = err_set(e, ERR_USAGE, "cutout: give the normal as NX,NY,NZ");
        }
        if (!rc) {
            rc = section_plane_normal(&co.plane, j->p, n, e);
        }
        Mesh m;
        mesh_init(&m);
        IsoOpts io;
        iso_opts_default(&io);
        io.level = co.level;
        if (!rc) {
            rc = iso_extract(&m, j->vol, &io, pg, e);
        }
        if (!rc) {
            rc = cutout_render(&r, j->vol, &m, &co, pg, e);
        }
        mesh_done(&m);
    } else {
        rc = err_set(e, ERR_UNSUPPORTED, "%s is not a volume job", j->op);
    }
    if (rc) {
        img_free(r);
        return rc;
    }
    return ui_img_result_hand(out, r, j->title, j->source, e);
}

static void
ui_vol_job_submit(Ui *ui, const char *op, const UiArgs *args)
{
    Err e;
    if (!ui->vol) {
        ui_say(ui, "%s: no scan loaded", op);
        return;
    }
    UiVolJob *j = calloc(1, sizeof *j);
    if (!j) {
        return;
    }
    snprintf(j->op, sizeof j->op, "%s", op);
    j->args = *args;
    double ijk[3] = { (double)ui->cross[0], (double)ui->cross[1], (double)ui->cross[2] };
    vol_index_to_ras(ui->vol, ijk, j->p);
    if (strcmp(op, "section_curve") == 0) {
        UiWin *w;
        j->slice = ui_focus_img(ui, &w);
        if (!j->slice || !w || w->kind != UIW_SLICE || ui->n_picks < 2) {
            ui_say(ui, "curved section: place 2 or more points (Enter) on a slice view first");
            ui_vol_job_free(j);
            return;
        }
        j->n = ui->n_picks > 64 ? 64 : ui->n_picks;
        for (int i = 0; i < j->n; i++) {
            j->xy[2 * i] = ui->picks[i][0];
            j->xy[2 * i + 1] = ui->picks[i][1];
        }
    }
    j->vol = vol_ref(ui->vol);
    snprintf(j->title, sizeof j->title, "%d %s", ++ui->n_results, op);
    snprintf(j->source, sizeof j->source, "result%d.mha", ui->n_results);
    Job *job = job_new(j->title, ui_vol_job_run, j, ui_vol_job_free, ui_img_result_free, &e);
    if (!job) { /* job_new has freed j */
        ui_say(ui, "%s", e.msg);
        return;
    }
    if (sched_submit(ui->sched, job, &e)) {
        ui_say(ui, "%s", e.msg);
    } else {
        ui_say(ui, "started: %s", j->title);
        if (strcmp(op, "section") == 0) {
            ui_journal(ui, "anamica section %s --point %g,%g,%g --normal %s -o result%d.mha",
                       ui->path, j->p[0], j->p[1], j->p[2], ui_arg(args, "normal", "0,0.5,1"),
                       ui->n_results);
        } else if (strcmp(op, "cutout") == 0) {
            ui_journal(ui, "anamica cutout %s --plane %g,%g,%g,%s -o result%d.png", ui->path,
                       j->p[0], j->p[1], j->p[2], ui_arg(args, "normal", "0,1,0"), ui->n_results);
        }
    }
    job_unref(job);
}

/* ---- measures on the points placed ---- */

static int
ui_picks_ras(Ui *ui, int need, double (*out)[3])
{
    if (ui->n_picks < need) {
        return 0;
    }
    for (int i = 0; i < need; i++) {
        int k = ui->n_picks - need + i;
        if (!ui->picks_has_ras[k]) {
            return 0;
        }
        memcpy(out[i], ui->picks_ras[k], sizeof out[i]);
    }
    return need;
}

static void
ui_op_measure(Ui *ui, const char *what)
{
    Err e;
    double p[3][3];
    if (strcmp(what, "distance") == 0) {
        if (!ui_picks_ras(ui, 2, p)) {
            ui_say(ui, "distance: place two points (Enter) on slices first");
            return;
        }
        ui_say(ui, "distance %.2f mm from %.1f,%.1f,%.1f to %.1f,%.1f,%.1f",
               meas_distance(p[0], p[1]), p[0][0], p[0][1], p[0][2], p[1][0], p[1][1], p[1][2]);
        ui_journal(ui, "anamica measure distance %s --from %g,%g,%g --to %g,%g,%g --json",
                   ui->path, p[0][0], p[0][1], p[0][2], p[1][0], p[1][1], p[1][2]);
    } else if (strcmp(what, "angle") == 0) {
        double deg;
        if (!ui_picks_ras(ui, 3, p)) {
            ui_say(ui, "angle: place three points (Enter) first; the angle is at the second");
            return;
        }
        if (meas_angle(&deg, p[1], p[0], p[2], &e)) {
            ui_say(ui, "%s", e.msg);
            return;
        }
        ui_say(ui, "angle %.2f degrees at %.1f,%.1f,%.1f", deg, p[1][0], p[1][1], p[1][2]);
        ui_journal(ui, "anamica measure angle %s --at %g,%g,%g --a %g,%g,%g --b %g,%g,%g --json",
                   ui->path, p[1][0], p[1][1], p[1][2], p[0][0], p[0][1], p[0][2], p[2][0],
                   p[2][1], p[2][2]);
    } else {
        UiWin *w;
        Img *im = ui_focus_img(ui, &w);
        if (!im || ui->n_picks < 3) {
            ui_say(ui, "area: place 3 or more points (Enter) around the region on one image");
            img_free(im);
            return;
        }
        double xy[128], px2, mm2;
        int n = ui->n_picks > 64 ? 64 : ui->n_picks;
        for (int i = 0; i < n; i++) {
            xy[2 * i] = ui->picks[i][0];
            xy[2 * i + 1] = ui->picks[i][1];
        }
        if (meas_area(&px2, &mm2, xy, n, im->spacing[0], im->spacing[1], &e)) {
            ui_say(ui, "%s", e.msg);
        } else {
            ui_say(ui, "area %.2f mm2 (%.1f pixels) inside the B-spline through %d points", mm2,
                   px2, n);
        }
        img_free(im);
    }
}

static void ui_plot_window(Ui *ui, const char *title, const double *x, const double *y, int n,
                           int style, const char *xl, const char *yl);

static void
ui_op_compare(Ui *ui)
{
    Err e;
    UiWin *w;
    Img *im = ui_focus_img(ui, &w);
    if (!im || ui->n_picks < 4) {
        ui_say(ui, "compare: place 4 points (Enter): two corners of each rectangle");
        img_free(im);
        return;
    }
    uint8_t *mask[2] = { NULL, NULL };
    Roi *roi[2] = { NULL, NULL };
    int rc = ERR_OK;
    for (int s = 0; s < 2 && !rc; s++) {
        const double *p0 = ui->picks[ui->n_picks - 4 + 2 * s];
        const double *p1 = ui->picks[ui->n_picks - 3 + 2 * s];
        double v[4] = { fmin(p0[0], p1[0]), fmin(p0[1], p1[1]), fmax(p0[0], p1[0]),
                        fmax(p0[1], p1[1]) };
        size_t cnt;
        rc = roi_new(&roi[s], ROI_RECT, v, 4, &e);
        if (!rc) {
            rc = roi_mask(&mask[s], &cnt, roi[s], im->w, im->h, &e);
        }
    }
    CmpRoi c;
    if (!rc && (rc = cmproi_run(&c, im, mask[0], im, mask[1], 0, &e)) == ERR_OK) {
        double *edges = malloc(sizeof(double) * (size_t)(c.bins + 1));
        double *y[2] = { malloc(sizeof(double) * (size_t)c.bins),
                         malloc(sizeof(double) * (size_t)c.bins) };
        if (edges && y[0] && y[1]) {
            for (int i = 0; i <= c.bins; i++) {
                edges[i] = hist_bin_edge(&c.h[0], i);
            }
            for (int s = 0; s < 2; s++) {
                double peak = 0;
                for (int i = 0; i < c.bins; i++) {
                    peak = (double)c.h[s].count[i] > peak ? (double)c.h[s].count[i] : peak;
                }
                for (int i = 0; i < c.bins; i++) {
                    y[s][i] = peak > 0 ? (double)c.h[s].count[i] / peak : 0;
                }
            }
            char t[80];
            snprintf(t, sizeof t, "%d compare: metric %.3f, %s", ++ui->n_results, c.match.metric,
                     c.match.metric < TURN_SIMILAR ? "similar" : "different");
            ui_plot_window(ui, t, edges, y[0], c.bins, PLOT_STEPS, "intensity", "count / peak");
            UiWin *pw = ui->wins[ui->n_wins - 1];
            if (pw->kind == UIW_PLOT && !pw->plot_y2) {
                pw->plot_y2 = y[1];
                y[1] = NULL;
            }
            ui_say(ui, "turning-function metric %.3f: %s (below %.1f is similar)", c.match.metric,
                   c.match.metric < TURN_SIMILAR ? "similar" : "different", TURN_SIMILAR);
        }
        free(edges);
        free(y[0]);
        free(y[1]);
        cmproi_free(&c);
    }
    if (rc) {
        ui_say(ui, "compare: %s", e.msg);
    }
    for (int s = 0; s < 2; s++) {
        roi_free(roi[s]);
        alloc_free(mask[s]);
    }
    img_free(im);
}

/* ---- isosurfaces ---- */

typedef struct UiIsoJob {
    Vol *vol;            /* a reference of its own: the user may open another scan */
    IsoOpts o;
    char out[256];       /* write the mesh here instead of showing it */
} UiIsoJob;

struct UiIsoResult {
    Mesh mesh;
    MeshMeasure mm;
    bool written;
};

static void
ui_iso_job_free(void *p)
{
    UiIsoJob *j = p;
    if (j) {
        vol_unref(j->vol);
        free(j);
    }
}

static void
ui_iso_result_free(void *p)
{
    UiIsoResult *r = p;
    if (r) {
        mesh_done(&r->mesh);
        free(r);
    }
}

static int
ui_iso_job_run(void **out, void *ctx, Progress *pg, Err *e)
{
    UiIsoJob *j = ctx;
    UiIsoResult *r = calloc(1, sizeof *r);
    if (!r) {
        return err_set(e, ERR_NOMEM, "out of memory");
    }
    mesh_init(&r->mesh);
    int rc = iso_extract(&r->mesh, j->vol, &j->o, pg, e);
    if (!rc) {
        rc = meshm_measure(&r->mm, &r->mesh, e);
    }
    if (!rc && j->out[0]) {
        rc = meshio_write(j->out, &r->mesh, e);
        r->written = rc == ERR_OK;
    }
    if (rc) {
        ui_iso_result_free(r);
        return rc;
    }
    *out = r;
    return ERR_OK;
}

/* (iso jobs are told apart by their kind, UI_JOB_ISO) */

static void
ui_op_iso(Ui *ui, const UiArgs *a)
{
    Err e;
    if (!ui->vol) {
        ui_say(ui, "iso: no scan loaded");
        return;
    }
    UiIsoJob *j = calloc(1, sizeof *j);
    if (!j) {
        return;
    }
    iso_opts_default(&j->o);
    double lo, hi;
    /* no level given: between background and the bright tissue, a skin-like value */
    if (pctl_vol(ui->vol, 30, 99, &lo, &hi, &e)) {
        lo = ui->lo;
        hi = ui->hi;
    }
    j->o.level = ui_arg_num(a, "level", lo + 0.25 * (hi - lo));
    j->o.step = (int)ui_arg_num(a, "step", 1);
    snprintf(j->out, sizeof j->out, "%s", ui_arg(a, "output", ""));
    j->vol = vol_ref(ui->vol);
    char name[96];
    snprintf(name, sizeof name, UI_ISO_PREFIX " %d at %g%s", ++ui->n_results, j->o.level,
             j->o.step > 1 ? " (preview)" : "");
    Job *job = job_new(name, ui_iso_job_run, j, ui_iso_job_free, ui_iso_result_free, &e);
    if (!job) { /* job_new has freed j */
        ui_say(ui, "%s", e.msg);
        return;
    }
    job_set_kind(job, UI_JOB_ISO);
    if (sched_submit(ui->sched, job, &e)) {
        ui_say(ui, "%s", e.msg);
    } else {
        ui_say(ui, "started: %s", name);
        ui_journal(ui, "anamica iso %s --level %g --step %d%s%s --json", ui->path, j->o.level,
                   j->o.step, j->out[0] ? " --mesh " : "", j->out);
    }
    job_unref(job);
}

static void
ui_iso_collect(Ui *ui, Job *j, UiIsoResult *r)
{
    if (r->written) {
        ui_say(ui, "%s: %zu triangles written", job_name(j), r->mesh.n_tri);
        return;
    }
    UiWin *w = ui_win_add(ui, UIW_SURFACE, job_name(j));
    if (!w) {
        return;
    }
    w->mesh = malloc(sizeof *w->mesh);
    if (!w->mesh) {
        return;
    }
    *w->mesh = r->mesh;       /* the window takes the mesh over */
    mesh_init(&r->mesh);
    w->zoom = 1;
    ui_say(ui, "%s: %zu triangles, area %.0f mm2, %ld components (%.2f s)", job_name(j),
           w->mesh->n_tri, r->mm.area_mm2, r->mm.components, job_elapsed(j));
}

/* ---- volume rendering ---- */

#define UI_VREN_PREFIX "rendering"
/* Seconds a preview's rays should take at most once a full frame's time is known. */
#define UI_VREN_PREVIEW_S 0.05

typedef struct UiVrenJob {
    Vol *vol;            /* a reference of its own */
    VrenOpts o;
    VrenCut cuts[8];     /* o.cuts points here */
    int wid;             /* the window the image goes to */
    unsigned gen;        /* the window's view generation it renders */
} UiVrenJob;

struct UiVrenResult {
    Img *img;
    int wid;
    unsigned gen;
    int preview;         /* VrenOpts.preview it was made with: > 1 is a preview */
    VrenBricks *bricks;  /* made by this job for its volume, handed to the UI */
    Vol *vol;            /* borrowed, only compared: the volume they belong to */
};

static void
ui_vren_job_free(void *p)
{
    UiVrenJob *j = p;
    if (j) {
        vol_unref(j->vol);
        free(j);
    }
}

static void
ui_vren_result_free(void *p)
{
    UiVrenResult *r = p;
    if (r) {
        img_free(r->img);
        vren_bricks_free(r->bricks);
        free(r);
    }
}

static int
ui_vren_job_run(void **out, void *ctx, Progress *pg, Err *e)
{
    UiVrenJob *j = ctx;
    UiVrenResult *r = calloc(1, sizeof *r);
    if (!r) {
        return err_set(e, ERR_NOMEM, "out of memory");
    }
    r->wid = j->wid;
    r->gen = j->gen;
    r->preview = j->o.preview;
    r->vol = j->vol;
    int rc = ERR_OK;
    if (!j->o.bricks) {
        /* the first rendering of this volume makes the brick grid, once */
        rc = vren_bricks_new(&r->bricks, j->vol, e);
        j->o.bricks = r->bricks;
    }
    if (!rc) {
        rc = vren_render(&r->img, NULL, j->vol, &j->o, pg, e);
    }
    if (rc) {
        ui_vren_result_free(r);
        return rc;
    }
    *out = r;
    return ERR_OK;
}

/* The value range of the loaded volume, computed once per volume. */
static void
ui_vol_range(Ui *ui, double *lo, double *hi)
{
    if (ui->range_vol != ui->vol) {
        vol_range(ui->vol, &ui->range_lo, &ui->range_hi);
        ui->range_vol = ui->vol;
    }
    *lo = ui->range_lo;
    *hi = ui->range_hi;
}

/* Preview level k (one ray per k x k block) from the window's last full frame
 * time t: 4 (a sixteenth of the rays) while t is unknown; none (1: the full
 * frame at once) when t < UI_VREN_PREVIEW_S, as the full frame is then as quick
 * as a preview should be; else k = ceil(sqrt(t / UI_VREN_PREVIEW_S)), 4..16, so
 * that the preview's rays take about UI_VREN_PREVIEW_S. */
static int
ui_vren_preview_level(const UiWin *w)
{
    if (w->ren_full_s <= 0) {
        return 4;
    }
    if (w->ren_full_s < UI_VREN_PREVIEW_S) {
        return 1;
    }
    double q = ceil(sqrt(w->ren_full_s / UI_VREN_PREVIEW_S));
    return q > 16 ? 16 : (q > 4 ? (int)q : 4);
}

/* Submits one rendering of window w's current view at its current pixel size:
 * preview > 1 is a coarse preview (a ray per preview x preview block), 1 the full
 * frame.  The job becomes w's live job. */
static void
ui_vren_submit(Ui *ui, UiWin *w, int preview)
{
    Err e;
    int cw, ch;
    Pix *r = ui_win_raster(ui, w, &cw, &ch);
    if (!r || !ui->vol) {
        pix_free(r);
        return;
    }
    UiVrenJob *j = calloc(1, sizeof *j);
    if (!j) {
        pix_free(r);
        return;
    }
    vren_opts_default(&j->o);
    j->o.view.az = w->az;
    j->o.view.el = w->el;
    j->o.view.zoom = w->zoom > 0 ? w->zoom : 1;
    j->o.view.w = r->w;
    j->o.view.h = r->h;
    pix_free(r);
    w->ren_pw = j->o.view.w;
    w->ren_ph = j->o.view.h;
    /* the step stays: at preview 4 the per-ray costs dominate, and twice the step
     * saved nothing measurable (ch2 640x640: 13 ms either way, 67 ms full) */
    j->o.preview = preview;
    double lo, hi;
    ui_vol_range(ui, &lo, &hi);
    bool ct = lo < -500; /* Hounsfield units: air is about -1000 */
    if (tf_preset(&j->o.tf, w->preset, ct, lo, hi, &e)) {
        ui_say(ui, "%s", e.msg);
        free(j);
        return;
    }
    j->o.tf.mode = strcmp(w->mode, "mip") == 0 ? TF_MIP
                 : strcmp(w->mode, "transparent") == 0 ? TF_TRANSPARENT : TF_SURFACE;
    j->vol = vol_ref(ui->vol);
    j->wid = w->wid;
    j->gen = w->ren_gen;
    j->o.bricks = ui->bricks; /* borrowed; the UI frees them only when no job runs */
    for (int i = 0; i < w->n_cuts && i < 8; i++) {
        vren_cut_voxels(&j->cuts[i], ui->vol, w->cuts[i], w->cuts[i] + 3);
    }
    j->o.cuts = j->cuts;
    j->o.n_cuts = w->n_cuts < 8 ? w->n_cuts : 8;
    if (w->plan && j->o.n_cuts < 8) {
        /* the rehearsal channel down to the current step, seen along the path */
        Err ce;
        if (rehearse_cut(&j->cuts[j->o.n_cuts], w->plan, w->step, &ce) == ERR_OK) {
            j->o.n_cuts++;
        }
    }
    char name[112];
    const char *pv = preview > 1 ? " (preview)" : "";
    if (w->plan) {
        snprintf(name, sizeof name, UI_VREN_PREFIX " rehearsal step %d of %d (%.1f mm)%s",
                 w->step, w->n_steps, rehearse_depth(w->plan, w->step), pv);
    } else {
        snprintf(name, sizeof name, UI_VREN_PREFIX " %s %s az %.0f el %.0f%s", w->mode,
                 w->preset, w->az, w->el, pv);
    }
    Job *job = job_new(name, ui_vren_job_run, j, ui_vren_job_free, ui_vren_result_free, &e);
    if (!job) { /* job_new has freed j */
        ui_say(ui, "%s", e.msg);
        return;
    }
    job_set_kind(job, UI_JOB_VREN);
    if (sched_submit(ui->sched, job, &e)) {
        ui_say(ui, "%s", e.msg);
    } else {
        w->rendering = true;
        w->ren_job = job_id(job);
        ui_log("vren wid %d gen %u start %s %dx%d job %llu", w->wid, w->ren_gen,
               preview > 1 ? "preview" : "full", w->ren_pw, w->ren_ph,
               (unsigned long long)w->ren_job);
    }
    job_unref(job);
}

void
ui_vren_start(Ui *ui, UiWin *w)
{
    if (w->ren_job) {
        /* the old view's job, queued or running, is of no use any more */
        if (sched_cancel_id(ui->sched, w->ren_job)) {
            ui_log("vren wid %d gen %u cancel job %llu", w->wid, w->ren_gen,
                   (unsigned long long)w->ren_job);
        }
        w->ren_job = 0;
    }
    w->rendering = false;
    w->ren_gen++;
    int k = ui_vren_preview_level(w);
    ui_vren_submit(ui, w, k);
    if (w->rendering && k > 1) {
        ui_say(ui, "rendering %s (%s): preview 1/%d of the rays ...", w->mode, w->preset, k * k);
    } else if (w->rendering) {
        ui_say(ui, "rendering %s (%s) ...", w->mode, w->preset);
    }
}

/* The window whose live render job is job id, or NULL. */
static UiWin *
ui_vren_win_of_job(Ui *ui, uint64_t id)
{
    for (int i = 0; i < ui->n_wins; i++) {
        if (ui->wins[i]->kind == UIW_RENDER && ui->wins[i]->ren_job == id) {
            return ui->wins[i];
        }
    }
    return NULL;
}

/* A render job that ended otherwise than DONE: its window, if it was that
 * window's live job, has no render in flight any more. */
static void
ui_vren_ended(Ui *ui, Job *j)
{
    UiWin *w = ui_vren_win_of_job(ui, job_id(j));
    ui_log("vren job %llu %s%s", (unsigned long long)job_id(j), job_state_name(job_state(j)),
           w ? "" : " (outdated view)");
    if (w) {
        w->ren_job = 0;
        w->rendering = false;
        w->ren_preview = false;
    }
}

/* A finished rendering: shown when it is of its window's current view (a
 * preview then starts the full frame), dropped when the view has changed. */
static void
ui_vren_collect(Ui *ui, Job *job, UiVrenResult *r)
{
    if (r->bricks && !ui->bricks && r->vol == ui->vol) {
        ui->bricks = r->bricks;
        r->bricks = NULL;
    }
    UiWin *w = NULL;
    for (int i = 0; i < ui->n_wins; i++) {
        if (ui->wins[i]->wid == r->wid && ui->wins[i]->kind == UIW_RENDER) {
            w = ui->wins[i];
        }
    }
    if (!w || r->gen != w->ren_gen || job_id(job) != w->ren_job) {
        ui_log("vren wid %d gen %u %s dropped: outdated (window at gen %u)", r->wid, r->gen,
               r->preview > 1 ? "preview" : "full", w ? w->ren_gen : 0);
        return;
    }
    img_free(w->img);
    w->img = r->img;
    r->img = NULL;
    w->rendering = false;
    w->ren_job = 0;
    w->ren_preview = r->preview > 1;
    if (w->img->nc == 3) {
        w->lo = 0;
        w->hi = 255;
    } else {
        Err e;
        if (pctl_img(w->img, 1, 99.9, &w->lo, &w->hi, &e) || !(w->hi > w->lo)) {
            w->hi = w->lo + 1;
        }
    }
    w->dirty = true;
    if (w->ren_preview) {
        ui_log("vren wid %d gen %u preview %d shown (%.3f s)", w->wid, r->gen, r->preview,
               job_elapsed(job));
        ui_say(ui, "%s: %.2f s; refining ...", job_name(job), job_elapsed(job));
        ui_vren_submit(ui, w, 1);
        return;
    }
    w->ren_full_s = job_elapsed(job);
    ui_log("vren wid %d gen %u full shown az %.0f el %.0f %dx%d (%.3f s)", w->wid, r->gen,
           w->az, w->el, w->img->w, w->img->h, job_elapsed(job));
    ui_say(ui, "done: %s (%.2f s)", job_name(job), job_elapsed(job));
    ui_journal(ui, "anamica render %s --mode %s --preset %s --az %g --el %g --size %dx%d -o "
               "render%d.png", ui->path, w->mode, w->preset, w->az, w->el, w->img->w,
               w->img->h, w->wid);
}

static void
ui_op_rehearse(Ui *ui, UiWin *w, const UiArgs *a, bool step_only)
{
    Err e;
    if (step_only) {
        if (!w || w->kind != UIW_RENDER || !w->plan) {
            ui_say(ui, "rehearsal: focus a rehearsal window (Surface > Surgery rehearsal)");
            return;
        }
        int s = w->step + (int)ui_arg_num(a, "by", 1);
        w->step = s < 1 ? 1 : (s > w->n_steps ? w->n_steps : s);
        ui_say(ui, "rehearsal step %d of %d: %.1f mm below the entry", w->step, w->n_steps,
               rehearse_depth(w->plan, w->step));
        ui_vren_start(ui, w);
        return;
    }
    double entry[3][3];
    if (!ui->vol || !ui_picks_ras(ui, 1, entry)) {
        ui_say(ui, "rehearsal: place the entry point on the skin (Enter), then move the "
               "crosshair to the target");
        return;
    }
    double ijk[3] = { (double)ui->cross[0], (double)ui->cross[1], (double)ui->cross[2] };
    double target[3];
    vol_index_to_ras(ui->vol, ijk, target);
    RehearsePlan *plan = malloc(sizeof *plan);
    if (!plan) {
        return;
    }
    int steps = (int)ui_arg_num(a, "steps", 5);
    if (rehearse_plan(plan, ui->vol, entry[0], target, ui_arg_num(a, "width", 20),
                      ui_arg_num(a, "height", 20), steps, &e)) {
        ui_say(ui, "%s", e.msg);
        free(plan);
        return;
    }
    char t[80];
    snprintf(t, sizeof t, "%d rehearsal %.0f mm", ++ui->n_results, plan->length);
    UiWin *rw = ui_win_add(ui, UIW_RENDER, t);
    if (!rw) {
        free(plan);
        return;
    }
    snprintf(rw->mode, sizeof rw->mode, "surface");
    snprintf(rw->preset, sizeof rw->preset, "skin");
    View v;
    view_default(&v);
    rehearse_view(&v, plan);
    rw->az = v.az;
    rw->el = v.el;
    rw->zoom = 1;
    rw->plan = plan;
    rw->step = 1;
    rw->n_steps = steps;
    /* the tissues crossed: the profile along the path, as a plot */
    double *dist = NULL, *val = NULL;
    int n = 0;
    if (rehearse_profile(&dist, &val, &n, ui->vol, plan, 1.0, &e) == ERR_OK && n >= 2) {
        char pt[80];
        snprintf(pt, sizeof pt, "%d tissues along the path", ++ui->n_results);
        ui_plot_window(ui, pt, dist, val, n, PLOT_LINES, "depth from the entry (mm)", "value");
    }
    alloc_free(dist);
    alloc_free(val);
    for (int i = 0; i < ui->n_wins; i++) {
        if (ui->wins[i] == rw) {
            ui->focus = i; /* PgDn / PgUp step the rehearsal */
        }
    }
    ui_relayout_now(ui);
    ui_journal(ui, "anamica rehearse %s --entry %g,%g,%g --target %g,%g,%g --rect %g,%g "
               "--steps %d -o rehearsal", ui->path, entry[0][0], entry[0][1], entry[0][2],
               target[0], target[1], target[2], ui_arg_num(a, "width", 20),
               ui_arg_num(a, "height", 20), steps);
    ui_say(ui, "rehearsal: step 1 of %d (PgDn deeper, PgUp back)", steps);
    ui_vren_start(ui, rw);
}

static void
ui_op_render_cut(Ui *ui, UiWin *w, const UiArgs *a)
{
    if (!w || w->kind != UIW_RENDER || !ui->vol) {
        ui_say(ui, "cut-away: focus a volume rendering window (Surface > Volume rendering)");
        return;
    }
    const char *box = ui_arg(a, "box", NULL);
    if (box && strcmp(box, "none") == 0) {
        w->n_cuts = 0;
    } else if (w->n_cuts < 8) {
        double *c = w->cuts[w->n_cuts];
        if (box) {
            if (sscanf(box, "%lf:%lf,%lf:%lf,%lf:%lf", &c[0], &c[3], &c[1], &c[4], &c[2], &c[5])
                != 6) {
                ui_say(ui, "cut-away: the block is X0:X1,Y0:Y1,Z0:Z1 in voxel indices");
                return;
            }
        } else {
            /* the crosshair's octant: from the crosshair to the far corner of
             * each axis, the side whose patient direction faces the viewer */
            for (int i = 0; i < 3; i++) {
                c[i] = (double)ui->cross[i];
                c[i + 3] = (double)ui->vol->dim[i] - 1;
            }
        }
        w->n_cuts++;
        ui_journal(ui, "anamica render %s --mode %s --cut %g:%g,%g:%g,%g:%g -o render.png",
                   ui->path, w->mode, c[0], c[3], c[1], c[4], c[2], c[5]);
    } else {
        ui_say(ui, "cut-away: at most 8 blocks");
        return;
    }
    ui_vren_start(ui, w);
}

static void
ui_op_render(Ui *ui, UiWin *w, const UiArgs *a, bool relative)
{
    if (ui_arg(a, "mode", NULL) || !w || (w->kind != UIW_SURFACE && w->kind != UIW_RENDER)) {
        if (relative) {
            ui_say(ui, "orbit: focus a surface or rendering window");
            return;
        }
        if (!ui->vol) {
            ui_say(ui, "render: no scan loaded");
            return;
        }
        char t[80];
        snprintf(t, sizeof t, "%d volume rendering %s %s", ++ui->n_results,
                 ui_arg(a, "mode", "surface"), ui_arg(a, "preset", "skin"));
        w = ui_win_add(ui, UIW_RENDER, t);
        if (!w) {
            return;
        }
        snprintf(w->mode, sizeof w->mode, "%s", ui_arg(a, "mode", "surface"));
        snprintf(w->preset, sizeof w->preset, "%s", ui_arg(a, "preset", "skin"));
        w->zoom = 1;
        ui_relayout_now(ui); /* the window needs its size before the render starts */
    }
    if (relative) {
        w->az += ui_arg_num(a, "by-az", 0);
        w->el += ui_arg_num(a, "by-el", 0);
        w->el = w->el > 90 ? 90 : (w->el < -90 ? -90 : w->el);
        w->az = fmod(w->az + 540.0, 360.0) - 180.0;
    } else {
        static const struct {
            const char *name;
            double az, el;
        } sides[] = {
            { "front", 0, 0 }, { "back", 180, 0 }, { "left", 90, 0 }, { "right", -90, 0 },
            { "top", 0, 90 }, { "bottom", 0, -90 },
        };
        const char *v = ui_arg(a, "view", "front");
        for (size_t i = 0; i < sizeof sides / sizeof sides[0]; i++) {
            if (strcmp(v, sides[i].name) == 0) {
                w->az = sides[i].az;
                w->el = sides[i].el;
            }
        }
        w->az += ui_arg_num(a, "azimuth", 0);
        w->el += ui_arg_num(a, "elevation", 0);
    }
    w->dirty = true;
    ui_say(ui, "view azimuth %.0f, elevation %.0f, zoom %.2g", w->az, w->el, w->zoom);
    if (w->kind == UIW_RENDER) {
        ui_vren_start(ui, w);
    }
}

/* ---- plots ---- */

static void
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

static bool
ui_point_arg(const UiArgs *a, const char *name, double *x, double *y)
{
    const char *v = ui_arg(a, name, NULL);
    return v && sscanf(v, "%lf,%lf", x, y) == 2;
}

static void
ui_op_probe(Ui *ui, const UiArgs *a)
{
    Err e;
    UiWin *w;
    Img *im = ui_focus_img(ui, &w);
    double x, y;
    int cx, cy;
    if (!im) {
        ui_say(ui, "probe: focus an image or slice window first");
        return;
    }
    if (!ui_point_arg(a, "at", &x, &y)) {
        if (!ui_cursor(ui, w, &cx, &cy)) {
            img_free(im);
            return;
        }
        x = cx;
        y = cy;
    }
    ProbePoint p;
    if (probe_point(&p, im, (int)lround(x), (int)lround(y), &e)) {
        ui_say(ui, "%s", e.msg);
    } else {
        ui_say(ui, "probe %d,%d: value %.6g  gradient %.4g %s at %.1f deg", (int)lround(x),
               (int)lround(y), p.value, p.mag, p.mm ? "/mm" : "/px", p.angle_deg);
        char src[160];
        ui_source(ui, w, src, sizeof src);
        ui_journal(ui, "anamica probe %s --at %d,%d --json", src, (int)lround(x), (int)lround(y));
    }
    img_free(im);
}

static void
ui_op_profile(Ui *ui, const UiArgs *a)
{
    Err e;
    UiWin *w;
    Img *im = ui_focus_img(ui, &w);
    double x0, y0, x1, y1;
    if (!im) {
        ui_say(ui, "profile: focus an image or slice window first");
        return;
    }
    if (!ui_point_arg(a, "from", &x0, &y0) || !ui_point_arg(a, "to", &x1, &y1)) {
        if (ui->n_picks < 2) {
            ui_say(ui, "profile: place two points with Enter first (or give from and to)");
            img_free(im);
            return;
        }
        x0 = ui->picks[ui->n_picks - 2][0];
        y0 = ui->picks[ui->n_picks - 2][1];
        x1 = ui->picks[ui->n_picks - 1][0];
        y1 = ui->picks[ui->n_picks - 1][1];
    }
    ProbeProfile pr;
    memset(&pr, 0, sizeof pr);
    if (probe_profile(&pr, im, x0, y0, x1, y1, (int)ui_arg_num(a, "samples", 0), &e)) {
        ui_say(ui, "%s", e.msg);
    } else {
        char t[80];
        snprintf(t, sizeof t, "%d profile %.0f,%.0f-%.0f,%.0f", ++ui->n_results, x0, y0, x1, y1);
        ui_plot_window(ui, t, pr.t, pr.v, pr.n, PLOT_LINES,
                       pr.mm ? "distance (mm)" : "distance (px)", "value");
        char src[160];
        ui_source(ui, w, src, sizeof src);
        ui_journal(ui, "anamica profile %s --from %g,%g --to %g,%g -o profile%d.png", src, x0, y0,
                   x1, y1, ui->n_results);
    }
    probe_profile_free(&pr);
    img_free(im);
}

static void
ui_op_hist(Ui *ui, const UiArgs *a)
{
    Err e;
    UiWin *w;
    Img *im = ui_focus_img(ui, &w);
    if (!im) {
        ui_say(ui, "hist: focus an image or slice window first");
        return;
    }
    uint8_t *mask = NULL;
    const char *rect = ui_arg(a, "rect", NULL);
    Roi *roi = NULL;
    size_t cnt;
    if (rect && (roi_parse(&roi, ROI_RECT, rect, &e)
                 || roi_mask(&mask, &cnt, roi, im->w, im->h, &e))) {
        ui_say(ui, "%s", e.msg);
        roi_free(roi);
        img_free(im);
        return;
    }
    double lo = NAN, hi = NAN;
    ui_parse_range(ui_arg(a, "range", NULL), &lo, &hi);
    Hist h;
    memset(&h, 0, sizeof h);
    if (hist_img(&h, im, mask, (int)ui_arg_num(a, "bins", 64), lo, hi, &e)) {
        ui_say(ui, "%s", e.msg);
    } else {
        double *edges = malloc(sizeof(double) * (size_t)(h.bins + 1));
        double *cnts = malloc(sizeof(double) * (size_t)h.bins);
        if (edges && cnts) {
            for (int i = 0; i <= h.bins; i++) {
                edges[i] = hist_bin_edge(&h, i);
            }
            for (int i = 0; i < h.bins; i++) {
                cnts[i] = (double)h.count[i];
            }
            char t[80];
            snprintf(t, sizeof t, "%d histogram of %.40s", ++ui->n_results, w->title);
            ui_plot_window(ui, t, edges, cnts, h.bins, PLOT_BARS, "value", "pixels");
            ui_say(ui, "histogram: %llu pixels, mean %.4g, sd %.4g", (unsigned long long)h.n,
                   h.mean, h.sd);
        }
        free(edges);
        free(cnts);
    }
    hist_free(&h);
    free(mask);
    roi_free(roi);
    img_free(im);
}

/* ---- the rest ---- */

static void
ui_op_level(Ui *ui, const UiArgs *a)
{
    Err e;
    /* CT presets as window width / level in HU */
    static const struct {
        const char *name;
        double lo, hi;
    } presets[] = {
        { "bone", -450, 1050 }, { "soft", -160, 240 }, { "brain", 0, 80 }, { "lung", -1350, 150 },
    };
    const char *p = ui_arg(a, "preset", "auto");
    double lo = ui->lo, hi = ui->hi;
    if (strcmp(p, "auto") == 0) {
        if (ui->vol) {
            pctl_vol(ui->vol, 0.5, 99.5, &lo, &hi, &e);
        }
    } else if (strcmp(p, "custom") == 0) {
        lo = ui_arg_num(a, "lo", lo);
        hi = ui_arg_num(a, "hi", hi);
    } else {
        for (size_t i = 0; i < sizeof presets / sizeof presets[0]; i++) {
            if (strcmp(presets[i].name, p) == 0) {
                lo = presets[i].lo;
                hi = presets[i].hi;
            }
        }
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

static void
ui_op_save(Ui *ui, const UiArgs *a)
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
        const char *path = ui_arg(a, "output", "view.png");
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
    const char *path = ui_arg(a, "output", "view.png");
    double lo = w->kind == UIW_SLICE ? ui->lo : w->lo, hi = w->kind == UIW_SLICE ? ui->hi : w->hi;
    Pix *p = pix_from_img(im, lo, hi, &e);
    if (p && out_png_write(path, p, "anamica view (interactive)", &e) == ERR_OK) {
        ui_say(ui, "saved %s", path);
        char src[160];
        ui_source(ui, w, src, sizeof src);
        ui_journal(ui, "anamica slice %s --window %g:%g -o %s", src, lo, hi, path);
    } else {
        ui_say(ui, "%s", e.msg);
    }
    pix_free(p);
    img_free(im);
}

static void
ui_op_info(Ui *ui)
{
    if (!ui->vol) {
        ui_say(ui, "no scan loaded (File > Open)");
        return;
    }
    const Vol *v = ui->vol;
    char codes[4], l[8][128];
    orient_codes(&v->ijk_to_ras, codes);
    snprintf(l[0], sizeof l[0], "file:        %.100s", ui->path);
    snprintf(l[1], sizeof l[1], "format:      %s", v->format);
    snprintf(l[2], sizeof l[2], "dims:        %zu x %zu x %zu", v->dim[0], v->dim[1], v->dim[2]);
    snprintf(l[3], sizeof l[3], "spacing:     %.5g x %.5g x %.5g mm", v->spacing[0],
             v->spacing[1], v->spacing[2]);
    snprintf(l[4], sizeof l[4], "datatype:    %s (value = raw * %g + %g)", vol_type_name(v->type),
             v->slope, v->inter);
    snprintf(l[5], sizeof l[5], "orientation: %s", codes);
    snprintf(l[6], sizeof l[6], "display:     %.5g .. %.5g", ui->lo, ui->hi);
    snprintf(l[7], sizeof l[7], "graphics:    %s", ui_gfx_name(ui->gfx));
    const char *lines[8];
    for (int i = 0; i < 8; i++) {
        lines[i] = l[i];
    }
    ui_popup(ui, "scan info", lines, 8);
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

static void
ui_op_job_cancel(Ui *ui, bool all)
{
    if (all) {
        int n = sched_cancel_all(ui->sched);
        ui_say(ui, "cancelled %d job%s", n, n == 1 ? "" : "s");
        return;
    }
    SchedInfo info[64];
    int n = sched_snapshot(ui->sched, info, 64);
    for (int i = n - 1; i >= 0; i--) {
        if (info[i].state == JOB_RUNNING || info[i].state == JOB_QUEUED) {
            if (sched_cancel_id(ui->sched, info[i].id)) {
                ui_say(ui, "cancelling %s", info[i].name);
            }
            return;
        }
    }
    ui_say(ui, "no running job to cancel");
}

void
ui_op_run(Ui *ui, int op, UiArgs *args)
{
    if (op < 0 || op >= optable_n_ops) {
        return;
    }
    const char *name = optable_ops[op].name;
    UiWin *w = (ui->focus >= 0 && ui->focus < ui->n_wins) ? ui->wins[ui->focus] : NULL;
    /* the viewer's own ways with these: navigation, surface and render windows */
    static const char *const own[] = { "slice", "convert", "iso", "render", "rehearse", "info" };
    bool mine = false;
    for (size_t k = 0; k < sizeof own / sizeof own[0]; k++) {
        mine = mine || strcmp(name, own[k]) == 0;
    }
    if (!mine && ui_op_generic(ui, op_find(name), args)) {
        return;
    }
    if (strcmp(name, "quit") == 0) {
        ui->quit = true;
    } else if (strcmp(name, "open") == 0) {
        const char *f = ui_arg(args, "file", NULL);
        if (f && ui_open(ui, f) == ERR_OK) {
            ui_journal(ui, "anamica info %s", f);
        }
    } else if (strcmp(name, "save_png") == 0) {
        ui_op_save(ui, args);
    } else if (strcmp(name, "convert") == 0) {
        Err e;
        const char *out = ui_arg(args, "output", "scan.nii.gz");
        if (!ui->vol) {
            ui_say(ui, "convert: no scan loaded");
        } else if (vio_write(out, ui->vol, &e)) {
            ui_say(ui, "%s", e.msg);
        } else {
            ui_say(ui, "wrote %s", out);
            ui_journal(ui, "anamica convert %s %s", ui->path, out);
        }
    } else if (strcmp(name, "info") == 0) {
        ui_op_info(ui);
    } else if (strcmp(name, "slice") == 0) {
        OsliceAxis ax = oslice_axis_from_name(ui_arg(args, "axis", "axial"));
        for (int i = 0; i < ui->n_wins && ax != OSLICE_COUNT; i++) {
            if (ui->wins[i]->kind == UIW_SLICE && ui->wins[i]->axis == (int)ax) {
                ui->wins[i]->stowed = false;
                ui->focus = i;
                ui->relayout = true;
                const char *idx = ui_arg(args, "index", NULL);
                if (idx && ui->vol) {
                    int va = oslice_voxel_axis(ui->vol, ax);
                    long k = atol(idx);
                    if (k >= 0 && k < (long)ui->vol->dim[va]) {
                        ui->cross[va] = k;
                    }
                }
            }
        }
    } else if (strcmp(name, "slice_step") == 0) {
        if (w) {
            ui_cross_move(ui, w, 0, 0, (int)ui_arg_num(args, "by", 1));
        }
    } else if (strcmp(name, "move") == 0) {
        const char *d = ui_arg(args, "dir", "right");
        int s = strcmp(ui_arg(args, "big", "no"), "yes") == 0 ? 10 : 1;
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
        ui_op_level(ui, args);
    } else if (strcmp(name, "filter") == 0 || strcmp(name, "calc") == 0
               || strcmp(name, "equalize") == 0 || strcmp(name, "zoom") == 0
               || strcmp(name, "rotate") == 0 || strcmp(name, "window") == 0
               || strcmp(name, "roi") == 0) {
        ui_img_job_submit(ui, op, args);
    } else if (strcmp(name, "section") == 0 || strcmp(name, "section_curve") == 0
               || strcmp(name, "cutout") == 0) {
        ui_vol_job_submit(ui, name, args);
    } else if (strcmp(name, "compare") == 0) {
        ui_op_compare(ui);
    } else if (strncmp(name, "measure_", 8) == 0) {
        ui_op_measure(ui, name + 8);
    } else if (strcmp(name, "iso") == 0) {
        ui_op_iso(ui, args);
    } else if (strcmp(name, "rehearse") == 0 || strcmp(name, "rehearse_step") == 0) {
        ui_op_rehearse(ui, w, args, strcmp(name, "rehearse_step") == 0);
    } else if (strcmp(name, "render_cut") == 0) {
        ui_op_render_cut(ui, w, args);
    } else if (strcmp(name, "render") == 0 || strcmp(name, "orbit") == 0) {
        ui_op_render(ui, w, args, strcmp(name, "orbit") == 0);
    } else if (strcmp(name, "view_zoom") == 0 && w
               && (w->kind == UIW_SURFACE || w->kind == UIW_RENDER)) {
        w->zoom *= ui_arg_num(args, "factor", 2);
        w->dirty = true;
        ui_say(ui, "zoom %.3g", w->zoom);
        if (w->kind == UIW_RENDER) {
            ui_vren_start(ui, w);
        }
    } else if (strcmp(name, "probe") == 0) {
        ui_op_probe(ui, args);
    } else if (strcmp(name, "profile") == 0) {
        ui_op_profile(ui, args);
    } else if (strcmp(name, "hist") == 0) {
        ui_op_hist(ui, args);
    } else if (strcmp(name, "jobs") == 0) {
        ui_op_jobs(ui);
    } else if (strcmp(name, "job_cancel") == 0 || strcmp(name, "job_cancel_all") == 0) {
        ui_op_job_cancel(ui, strcmp(name, "job_cancel_all") == 0);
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
    } else if (strcmp(name, "help") == 0) {
        ui_win_add(ui, UIW_HELP, "help");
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
