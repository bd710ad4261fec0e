/* ui_vren.c - volume rendering and surgery rehearsal windows.  Each window
 * keeps the render (or rehearse) operation's arguments; every frame sets the
 * view, size and preview level in a copy of them and gets its VrenOpts from
 * op_render_setup, the command line's own setup, so that the viewer and
 * `anamica render` draw the same picture.  A full frame journals its line. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../alg/rehearse.h"
#include "../alg/view.h"
#include "../alg/vren.h"
#include "../core/alloc.h"
#include "../ops/op_render.h"
#include "../show/plot.h"
#include "ui_int.h"

#define UI_VREN_PREFIX "rendering"
/* Seconds a preview's rays should take at most once a full frame's time is known. */
#define UI_VREN_PREVIEW_S 0.05

typedef struct UiVrenJob {
    Vol *vol;            /* a reference of its own */
    OpArgs args;         /* the frame's render (or rehearse) arguments */
    const VrenBricks *bricks; /* the viewer's, borrowed; NULL: this job makes them */
    int threads;
    int wid;             /* the window the image goes to */
    unsigned gen;        /* the window's view generation it renders */
} UiVrenJob;

typedef struct UiVrenResult {
    Img *img;
    int wid;
    unsigned gen;
    int preview;         /* VrenOpts.preview it was made with: > 1 is a preview */
    double lo, hi;       /* the display window (tf_display_window) */
    VrenBricks *bricks;  /* made by this job for its volume, handed to the UI */
    Vol *vol;            /* borrowed, only compared: the volume they belong to */
} UiVrenResult;

static void
vren_job_free(void *p)
{
    UiVrenJob *j = p;
    if (j) {
        vol_unref(j->vol);
        op_args_free(&j->args);
        free(j);
    }
}

static void
vren_result_free(void *p)
{
    UiVrenResult *r = p;
    if (r) {
        img_free(r->img);
        vren_bricks_free(r->bricks);
        free(r);
    }
}

/* One frame: the command line's own run (op_render_run), so the picture is
 * the one `anamica render` draws from the journalled line. */
static int
vren_job_run(void **out, void *ctx, Progress *pg, Err *e)
{
    UiVrenJob *j = ctx;
    UiVrenResult *r = calloc(1, sizeof *r);
    if (!r) {
        return err_set(e, ERR_NOMEM, "out of memory");
    }
    r->wid = j->wid;
    r->gen = j->gen;
    r->preview = (int)op_int(&j->args, "preview");
    r->vol = j->vol;
    int rc = ERR_OK;
    if (!j->bricks) {
        /* the first rendering of this volume makes the brick grid, once */
        rc = vren_bricks_new(&r->bricks, j->vol, e);
        j->bricks = r->bricks;
    }
    OpResult res;
    op_result_init(&res);
    OpIn in = { .vol = j->vol, .threads = j->threads };
    rc = rc ? rc : op_render_run(&res, &j->args, &in, j->bricks, pg, e);
    if (rc || !res.img) {
        op_result_free(&res);
        vren_result_free(r);
        return rc ? rc : err_set(e, ERR_FORMAT, "render: no picture");
    }
    r->img = res.img;
    res.img = NULL;
    r->lo = res.window[0];
    r->hi = res.window[1];
    op_result_free(&res);
    *out = r;
    return ERR_OK;
}

/* Preview level k (one ray per k x k block) from the window's last full frame
 * time t: 4 (a sixteenth of the rays) while t is unknown; none (1: the full
 * frame at once) when t < UI_VREN_PREVIEW_S, as the full frame is then as quick
 * as a preview should be; else k = ceil(sqrt(t / UI_VREN_PREVIEW_S)), 4..16, so
 * that the preview's rays take about UI_VREN_PREVIEW_S. */
static int
preview_level(const UiWin *w)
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

/* The window's operation arguments for its current view at pw x ph pixels. */
static int
frame_args(const UiWin *w, int pw, int ph, int preview, OpArgs *a, Err *e)
{
    int rc = op_args_copy(a, (const OpArgs *)w->rargs, e);
    if (rc) {
        return rc;
    }
    char v[64], cut[8 * 80];
    snprintf(v, sizeof v, "%dx%d", pw, ph);
    rc = op_args_set(a, "size", v, e);
    snprintf(v, sizeof v, "%d", preview);
    rc = rc ? rc : op_args_set(a, "preview", preview > 1 ? v : NULL, e);
    snprintf(v, sizeof v, "%.10g", w->zoom > 0 ? w->zoom : 1);
    rc = rc ? rc : op_args_set(a, "zoom", w->zoom != 1 ? v : NULL, e);
    if (w->plan) {
        snprintf(v, sizeof v, "%d", w->step);
        return rc ? rc : op_args_set(a, "show-step", v, e);
    }
    rc = rc ? rc : op_args_set(a, "view", NULL, e);
    snprintf(v, sizeof v, "%.10g", w->az);
    rc = rc ? rc : op_args_set(a, "azimuth", w->az != 0 ? v : NULL, e);
    snprintf(v, sizeof v, "%.10g", w->el);
    rc = rc ? rc : op_args_set(a, "elevation", w->el != 0 ? v : NULL, e);
    size_t k = 0;
    for (int i = 0; i < w->n_cuts && k + 80 < sizeof cut; i++) {
        const double *c = w->cuts[i];
        k += (size_t)snprintf(cut + k, sizeof cut - k, "%s%g:%g,%g:%g,%g:%g", i ? ";" : "",
                              c[0], c[3], c[1], c[4], c[2], c[5]);
    }
    return rc ? rc : op_args_set(a, "cut", w->n_cuts ? cut : NULL, e);
}

/* Submits one rendering of window w's current view at its current pixel size:
 * preview > 1 is a coarse preview (a ray per preview x preview block), 1 the full
 * frame.  The job becomes w's live job. */
static void
vren_submit(Ui *ui, UiWin *w, int preview)
{
    Err e;
    err_clear(&e);
    int pw, ph;
    if (!ui->vol || !w->rargs || !ui_win_px(ui, w, &pw, &ph)) {
        return;
    }
    UiVrenJob *j = calloc(1, sizeof *j);
    if (!j) {
        return;
    }
    w->ren_pw = pw;
    w->ren_ph = ph;
    /* the setup runs in the job: op_render_run does it, as on the command line */
    if (frame_args(w, w->ren_pw, w->ren_ph, preview, &j->args, &e)) {
        ui_say(ui, "%s", e.msg);
        op_args_free(&j->args); /* what a partial copy holds (none when it failed first) */
        free(j);
        return;
    }
    j->vol = vol_ref(ui->vol);
    j->threads = ui_threads();
    j->wid = w->wid;
    j->gen = w->ren_gen;
    j->bricks = ui->bricks; /* borrowed; the UI frees them only when no job runs */
    char name[112];
    const char *pv = preview > 1 ? " (preview)" : "";
    if (w->plan) {
        snprintf(name, sizeof name, UI_VREN_PREFIX " rehearsal step %d of %d (%.1f mm)%s",
                 w->step, w->n_steps, rehearse_depth(w->plan, w->step), pv);
    } else {
        snprintf(name, sizeof name, UI_VREN_PREFIX " %s az %.0f el %.0f%s", w->title, w->az,
                 w->el, pv);
    }
    Job *job = job_new(name, vren_job_run, j, vren_job_free, vren_result_free, &e);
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
    int k = preview_level(w);
    vren_submit(ui, w, k);
    if (w->rendering && k > 1) {
        ui_say(ui, "rendering %s: preview 1/%d of the rays ...", w->title, k * k);
    } else if (w->rendering) {
        ui_say(ui, "rendering %s ...", w->title);
    }
}

/* The window whose live render job is job id, or NULL. */
static UiWin *
win_of_job(Ui *ui, uint64_t id)
{
    for (int i = 0; i < ui->n_wins; i++) {
        if (ui->wins[i]->kind == UIW_RENDER && ui->wins[i]->ren_job == id) {
            return ui->wins[i];
        }
    }
    return NULL;
}

/* The full frame's command line: what `anamica render` draws the same. */
static void
journal_frame(Ui *ui, UiWin *w)
{
    Err e;
    OpArgs a;
    if (frame_args(w, w->img->w, w->img->h, 1, &a, &e)) {
        return;
    }
    char o[32];
    /* each frame its own name: a replay (and --results) keeps every one */
    snprintf(o, sizeof o, "render%d.png", ui->n_frames + 1);
    if (op_args_set(&a, "output", o, &e) == ERR_OK) {
        char *line = op_format(&a, &e);
        if (line) {
            ui->n_frames++;
            ui_journal(ui, "%s", line);
            OpResult shown;
            op_result_init(&shown);
            shown.kind = OPR_IMAGE;
            shown.img = w->img; /* lent */
            shown.window[0] = w->lo;
            shown.window[1] = w->hi;
            ui_keep_result(ui, line, o, &shown);
            free(line);
        }
    }
    op_args_free(&a);
}

/* A finished rendering: shown when it is of its window's current view (a
 * preview then starts the full frame), dropped when the view has changed. */
static void
vren_collect(Ui *ui, Job *job, UiVrenResult *r)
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
    w->lo = r->lo;
    w->hi = r->hi > r->lo ? r->hi : r->lo + 1;
    w->dirty = true;
    if (w->ren_preview) {
        ui_log("vren wid %d gen %u preview %d shown (%.3f s)", w->wid, r->gen, r->preview,
               job_elapsed(job));
        ui_say(ui, "%s: %.2f s; refining ...", job_name(job), job_elapsed(job));
        vren_submit(ui, w, 1);
        return;
    }
    w->ren_full_s = job_elapsed(job);
    ui_log("vren wid %d gen %u full shown az %.0f el %.0f %dx%d (%.3f s)", w->wid, r->gen,
           w->az, w->el, w->img->w, w->img->h, job_elapsed(job));
    ui_say(ui, "done: %s (%.2f s)", job_name(job), job_elapsed(job));
    journal_frame(ui, w);
}

void
ui_vren_job_done(Ui *ui, Job *j)
{
    JobState st = job_state(j);
    if (st == JOB_DONE) {
        UiVrenResult *r = job_take_result(j);
        if (r) {
            vren_collect(ui, j, r);
            vren_result_free(r);
        }
        return;
    }
    UiWin *w = win_of_job(ui, job_id(j));
    ui_log("vren job %llu %s%s", (unsigned long long)job_id(j), job_state_name(st),
           w ? "" : " (outdated view)");
    if (!w) {
        return; /* cancelled for a newer view of its window: nothing to say */
    }
    w->ren_job = 0;
    w->rendering = false;
    w->ren_preview = false;
    if (st == JOB_FAILED) {
        ui_say(ui, "%s failed: %s", job_name(j), job_err(j)->msg);
    }
}

/* ---- the operations ---- */

/* The operation's arguments as the viewer runs it: oa's (the item's presets
 * and form, checked by the table), the scan, the points placed. */
static int
args_for(Ui *ui, const OpArgs *oa, OpArgs *a, Err *e)
{
    int rc = op_args_copy(a, oa, e);
    if (rc) {
        return rc;
    }
    rc = op_args_pos(a, ui->path, e);
    rc = rc ? rc : ui_fill_picks(ui, NULL, a, e);
    if (rc) {
        op_args_free(a);
    }
    return rc;
}

/* A new render window for a (taken over), its view as the operation sets it. */
static UiWin *
render_window(Ui *ui, const char *title, OpArgs *a, RenderJob *rj)
{
    UiWin *w = ui_win_add(ui, UIW_RENDER, title);
    OpArgs *keep = w ? malloc(sizeof *keep) : NULL;
    if (!keep) {
        op_args_free(a);
        if (w) {
            ui_win_close(ui, ui->n_wins - 1);
        }
        return NULL;
    }
    *keep = *a;
    w->rargs = keep;
    w->az = rj->o.view.az;
    w->el = rj->o.view.el;
    w->zoom = 1; /* ui_win_add has focused it */
    ui_relayout_now(ui); /* the window needs its size before the render starts */
    return w;
}

static void
op_rehearse_new(Ui *ui, const OpArgs *oa)
{
    Err e;
    err_clear(&e);
    OpArgs a;
    RenderJob *rj = malloc(sizeof *rj);
    if (!ui->vol || !rj) {
        free(rj);
        ui_say(ui, "rehearsal: no scan loaded");
        return;
    }
    if (args_for(ui, oa, &a, &e)) {
        free(rj);
        ui_say(ui, "rehearsal: place the entry point on the skin (Enter), then move the "
               "crosshair to the target (%s)", e.msg);
        return;
    }
    if (op_render_setup(rj, &a, ui->vol, ui_threads(), &e)) {
        ui_say(ui, "%s", e.msg);
        op_args_free(&a);
        free(rj);
        return;
    }
    RehearsePlan *plan = malloc(sizeof *plan);
    int steps = (int)op_int(&a, "steps");
    char t[80];
    snprintf(t, sizeof t, "%d rehearsal %.0f mm", ++ui->n_results, rj->plan.length);
    UiWin *w = plan ? render_window(ui, t, &a, rj) : NULL;
    if (!w) {
        free(plan);
        free(rj);
        return;
    }
    *plan = rj->plan;
    w->plan = plan;
    w->step = 1;
    w->n_steps = steps;
    /* the tissues crossed: the profile along the path, as a plot */
    double *dist = NULL, *val = NULL;
    int n = 0;
    if (rehearse_profile(&dist, &val, &n, ui->vol, plan, 1.0, &e) == ERR_OK && n >= 2) {
        char pt[80];
        snprintf(pt, sizeof pt, "%d tissues along the path", ++ui->n_results);
        ui_plot_window(ui, pt, dist, val, n, PLOT_LINES, "depth from the entry (mm)", "value");
        ui_win_focus(ui, w); /* PgDn / PgUp step the rehearsal */
    }
    alloc_free(dist);
    alloc_free(val);
    free(rj);
    ui_say(ui, "rehearsal: step 1 of %d (PgDn deeper, PgUp back)", steps);
    ui_vren_start(ui, w);
}

void
ui_op_rehearse(Ui *ui, UiWin *w, const OpArgs *a, bool step_only)
{
    if (!step_only) {
        op_rehearse_new(ui, a);
        return;
    }
    if (!w || w->kind != UIW_RENDER || !w->plan) {
        ui_say(ui, "rehearsal: focus a rehearsal window (Surface > Surgery rehearsal)");
        return;
    }
    int s = w->step + (int)op_int(a, "by");
    w->step = s < 1 ? 1 : (s > w->n_steps ? w->n_steps : s);
    ui_say(ui, "rehearsal step %d of %d: %.1f mm below the entry", w->step, w->n_steps,
           rehearse_depth(w->plan, w->step));
    ui_vren_start(ui, w);
}

void
ui_op_render_cut(Ui *ui, UiWin *w, const OpArgs *a)
{
    if (!w || w->kind != UIW_RENDER || !ui->vol) {
        ui_say(ui, "cut-away: focus a volume rendering window (Surface > Volume rendering)");
        return;
    }
    const char *box = op_str(a, "box");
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
    } else {
        ui_say(ui, "cut-away: at most 8 blocks");
        return;
    }
    ui_vren_start(ui, w);
}

void
ui_op_render(Ui *ui, UiWin *w, const OpArgs *ua, bool relative)
{
    if (op_given(ua, "mode") || !w || (w->kind != UIW_SURFACE && w->kind != UIW_RENDER)) {
        if (relative) {
            ui_say(ui, "orbit: focus a surface or rendering window");
            return;
        }
        Err e;
        err_clear(&e);
        OpArgs a;
        RenderJob *rj = malloc(sizeof *rj);
        if (!ui->vol || !rj) {
            free(rj);
            ui_say(ui, "render: no scan loaded");
            return;
        }
        if (args_for(ui, ua, &a, &e)) {
            ui_say(ui, "render: %s", e.msg);
            free(rj);
            return;
        }
        if (op_render_setup(rj, &a, ui->vol, ui_threads(), &e)) {
            ui_say(ui, "render: %s", e.msg);
            op_args_free(&a);
            free(rj);
            return;
        }
        char t[80];
        snprintf(t, sizeof t, "%d volume rendering %s %s", ++ui->n_results,
                 op_str(&a, "mode") ? op_str(&a, "mode") : "", op_str(&a, "preset")
                 ? op_str(&a, "preset") : "");
        w = render_window(ui, t, &a, rj);
        free(rj);
        if (w) {
            ui_vren_start(ui, w);
        }
        return;
    }
    if (relative) {
        w->az += op_num(ua, "by-az");
        w->el += op_num(ua, "by-el");
        w->el = w->el > 90 ? 90 : (w->el < -90 ? -90 : w->el);
        w->az = fmod(w->az + 540.0, 360.0) - 180.0;
    } else {
        /* the form's side and angles, as render --view --azimuth --elevation */
        view_side(op_choice(ua, "view"), &w->az, &w->el);
        w->az += op_num(ua, "azimuth");
        w->el += op_num(ua, "elevation");
        w->el = w->el > 90 ? 90 : (w->el < -90 ? -90 : w->el);
    }
    w->dirty = true;
    ui_say(ui, "view azimuth %.0f, elevation %.0f, zoom %.2g", w->az, w->el, w->zoom);
    if (w->kind == UIW_RENDER) {
        ui_vren_start(ui, w);
    }
}
