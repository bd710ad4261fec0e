/* op_render.c - `render`: ray-cast volume rendering (surface, transparent,
 * mip), cut-away blocks, the step for an error target, and the surgery
 * rehearsal (--rehearse; also `rehearse`, op_rehearse.c). */
#include "op_render.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../alg/vren_acc.h"
#include "../core/alloc.h"
#include "op_vol.h"

#define HUGE_V 1e30

/* The fields both operations take, written once: the rehearsal's, then the
 * picture's. */
#define REHEARSAL_FIELDS \
    { .name = "entry", .kind = OPF_POINT, .dims = 3, .unit = "mm", .min = -HUGE_V, \
      .max = HUGE_V, .pick = OPP_PICK_LAST, .when = WHEN_REH, \
      .help = "rehearsal: the entry point on the skin (patient mm, RAS)" }, \
    { .name = "target", .kind = OPF_POINT, .dims = 3, .unit = "mm", .min = -HUGE_V, \
      .max = HUGE_V, .pick = OPP_CROSS_RAS, .when = WHEN_REH, \
      .help = "rehearsal: the target inside (patient mm, RAS)" }, \
    { .name = "cut-size", .kind = OPF_TEXT, .unit = "mm", .alias = "rect", .when = WHEN_REH, \
      .rule = CUT_SIZE_RULE, .help = "rehearsal: the channel's cross-section WxH (1 to 1000)" }, \
    { .name = "steps", .kind = OPF_INTEGER, .min = 1, .max = 1000, .def = "5", \
      .when = WHEN_REH, .help = "rehearsal: frames from the skin to the target" }, \
    { .name = "show-step", .kind = OPF_INTEGER, .min = 1, .max = 1000, \
      .rule = "every step (a frame each)", .when = WHEN_REH, \
      .help = "rehearsal: render this step alone, as one picture (the viewer's PgDn)" }, \
    { .name = "delay", .kind = OPF_INTEGER, .unit = "ms", .min = 0, .max = 65535, \
      .def = "500", .flags = OPF_CLI, .when = WHEN_REH, \
      .help = "rehearsal: each frame of an .apng and of --play shown MS ms" }, \
    { .name = "play", .kind = OPF_FLAG, .flags = OPF_CLI, .when = WHEN_REH, \
      .help = "rehearsal: then play the frames in place on the terminal (sixel, else " \
              "character cells); standard output must be a terminal" }

#define PICTURE_FIELDS \
    { .name = "mode", .kind = OPF_CHOICE, .choices = "surface|transparent|mip", \
      .rule = "the preset's; surface for a rehearsal", \
      .help = "isovalue surface, transparent region boundaries, maximum intensity " \
              "projection" }, \
    { .name = "preset", .kind = OPF_CHOICE, .choices = "skin|bone|vessels|brain", \
      .rule = "none: the mode's own (surface: a level 16% up the value range)", \
      .help = "transfer function: HU for CT, else fractions of the largest value" }, \
    { .name = "level", .kind = OPF_NUMBER, .min = -HUGE_V, .max = HUGE_V, \
      .rule = "the preset's, else 16% up the value range", .when = "mode=surface", \
      .help = "surface: the isovalue (scan units)" }, \
    { .name = "window", .kind = OPF_RANGE, .min = -HUGE_V, .max = HUGE_V, \
      .rule = "the preset's; mip: the value range", \
      .help = "display window (mip) and the grey of cut walls, LO:HI" }, \
    { .name = "view", .kind = OPF_CHOICE, .choices = "front|back|left|right|top|bottom", \
      .def = "front", .help = "the side seen; --azimuth and --elevation turn from it" }, \
    { .name = "azimuth", .kind = OPF_NUMBER, .unit = "degrees", .min = -360, .max = 360, \
      .def = "0", .step = 15, .alias = "az", \
      .help = "turn about the vertical (0 and elevation 0: the eye anterior, facing the " \
              "face)" }, \
    { .name = "elevation", .kind = OPF_NUMBER, .unit = "degrees", .min = -90, .max = 90, \
      .def = "0", .step = 15, .alias = "el", .help = "tilt up (+) or down" }, \
    { .name = "roll", .kind = OPF_NUMBER, .unit = "degrees", .min = -360, .max = 360, \
      .def = "0", .step = 15, .help = "turn about the line of sight" }, \
    { .name = "zoom", .kind = OPF_NUMBER, .min = 0, .max = 100, .def = "1", \
      .flags = OPF_POSITIVE, .step = 0.25, .help = "1: the volume's bounding sphere fits" }, \
    { .name = "perspective", .kind = OPF_FLAG, .help = "a perspective camera" }, \
    { .name = "size", .kind = OPF_TEXT, .unit = "pixels", .def = "512x512", \
      .help = "output WxH (1 to 16384 each)" }, \
    { .name = "step", .kind = OPF_NUMBER, .unit = "mm", .min = 0, .max = 1000, \
      .flags = OPF_POSITIVE, .rule = "the smallest voxel spacing", .step = 0.25, \
      .help = "sample distance along the rays" }, \
    { .name = "preview", .kind = OPF_INTEGER, .min = 1, .max = 64, .def = "1", \
      .help = "one ray per KxK pixels" }, \
    { .name = "cut", .kind = OPF_TEXT, .rule = "none", .flags = OPF_MULTI, \
      .help = "cut away voxels X0:X1,Y0:Y1,Z0:Z1 (inclusive; again for another block, or " \
              "several joined by ';'); the walls are opaque and show the grey values inside" }, \
    { .name = "no-shade", .kind = OPF_FLAG, .help = "no Phong shading" }

#define WHEN_REH "rehearse=yes"
#define CUT_SIZE_RULE "20x20"
static const OpField render_fields[] = {
    { .name = "rehearse", .kind = OPF_FLAG,
      .help = "surgery rehearsal (the same as `anamica rehearse`): a channel from --entry "
              "toward --target, deepened in --steps frames" },
    { .name = "max-error", .kind = OPF_NUMBER, .min = 0, .max = 255, .flags = OPF_POSITIVE,
      .rule = "none: --step", .step = 0.1,
      .help = "the largest step whose RMSE (8-bit levels) against a step-1/16 reference is at "
              "most E, measured for this scene on 1/16 of its rays (0.3: about the 8-bit "
              "floor; 1: hardly visible)" },
    { .name = "depth", .kind = OPF_PATH, .flags = OPF_CLI, .when = "mode=mip",
      .help = "also write the depth of each ray's maximum (mm; .png near bright, .mha values)" },
    { .name = "width", .kind = OPF_NUMBER, .unit = "mm", .min = 0, .max = 1000, .def = "1.5",
      .flags = OPF_POSITIVE, .step = 0.5, .when = "mode=surface",
      .help = "surface: the transition width with --level" },
    REHEARSAL_FIELDS,
    PICTURE_FIELDS,
};
#undef WHEN_REH
#undef CUT_SIZE_RULE

/* rehearse: the channel also as --width and --height (the viewer's form) */
#define WHEN_REH NULL
#define CUT_SIZE_RULE "--width x --height"
const OpField op_rehearse_fields[OP_REHEARSE_N_FIELDS] = {
    REHEARSAL_FIELDS,
    { .name = "width", .kind = OPF_NUMBER, .unit = "mm", .min = 1, .max = 1000, .def = "20",
      .step = 1, .help = "the channel's width at the entry (with --height; or --cut-size)" },
    { .name = "height", .kind = OPF_NUMBER, .unit = "mm", .min = 1, .max = 1000, .def = "20",
      .step = 1, .help = "the channel's height at the entry" },
    PICTURE_FIELDS,
};
_Static_assert(sizeof op_rehearse_fields / sizeof op_rehearse_fields[0] == OP_REHEARSE_N_FIELDS,
               "OP_REHEARSE_N_FIELDS counts rehearse's fields");

static double
now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* "WxH" (or "W,H"): two numbers in [lo, hi], whole when whole is set. */
static bool
parse_wxh(const char *s, double lo, double hi, bool whole, double *w, double *h)
{
    char *end;
    *w = strtod(s, &end);
    if (end == s || (*end != 'x' && *end != 'X' && *end != ',')) {
        return false;
    }
    const char *p = end + 1;
    *h = strtod(p, &end);
    return end != p && !*end && *w >= lo && *w <= hi && *h >= lo && *h <= hi
        && (!whole || (*w == floor(*w) && *h == floor(*h)));
}

/* One block "X0:X1,Y0:Y1,Z0:Z1" at *s, up to ';' or the end. */
static bool
parse_box(const char **s, double lo[3], double hi[3])
{
    char *end;
    const char *p = *s;
    for (int k = 0; k < 6; k++) {
        double v = strtod(p, &end);
        if (end == p || !isfinite(v)) {
            return false;
        }
        char want = k == 5 ? ';' : (k % 2 == 0 ? ':' : ',');
        if (*end != want && !(k == 5 && *end == '\0')) {
            return false;
        }
        (k % 2 == 0 ? lo : hi)[k / 2] = v;
        p = *end ? end + 1 : end;
    }
    *s = p;
    return lo[0] <= hi[0] && lo[1] <= hi[1] && lo[2] <= hi[2];
}

static int
setup_cuts(RenderJob *j, const char *s, Vol *vol, Err *e)
{
    j->n_cuts = 0;
    while (s && *s) {
        double lo[3], hi[3];
        if (j->n_cuts >= VREN_CUTS_MAX - 1) {
            return err_set(e, ERR_USAGE, "--cut: at most %d blocks", VREN_CUTS_MAX - 1);
        }
        const char *at = s;
        if (!parse_box(&s, lo, hi)) {
            return err_set(e, ERR_USAGE, "--cut '%s' is not X0:X1,Y0:Y1,Z0:Z1 (voxels, X0 <= "
                           "X1; several joined by ';')", at);
        }
        vren_cut_voxels(&j->cuts[j->n_cuts++], vol, lo, hi);
    }
    j->o.cuts = j->cuts;
    j->o.n_cuts = j->n_cuts;
    return ERR_OK;
}

static int
setup_view(RenderJob *j, const OpArgs *a, Err *e)
{
    View *w = &j->o.view;
    view_side(op_choice(a, "view"), &w->az, &w->el);
    w->az += op_num(a, "azimuth");
    w->el += op_num(a, "elevation");
    w->el = w->el > 90 ? 90 : (w->el < -90 ? -90 : w->el);
    w->roll = op_num(a, "roll");
    w->zoom = op_num(a, "zoom");
    w->perspective = op_flag(a, "perspective");
    double pw, ph;
    if (!parse_wxh(op_str(a, "size"), 1, 16384, true, &pw, &ph)) {
        return err_set(e, ERR_USAGE, "--size '%s' is not WxH (pixels, 1 to 16384)",
                       op_str(a, "size"));
    }
    w->w = (int)pw;
    w->h = (int)ph;
    return ERR_OK;
}

int
op_render_setup(RenderJob *j, const OpArgs *a, Vol *vol, int threads, Err *e)
{
    memset(j, 0, sizeof *j);
    vren_opts_default(&j->o);
    bool render_op = op_args_find(a, "rehearse") >= 0;
    j->render_op = render_op;
    j->rehearse = !render_op || op_flag(a, "rehearse");
    if (!j->rehearse && (op_given(a, "delay") || op_flag(a, "play"))) {
        return err_set(e, ERR_USAGE, "--delay and --play are for --rehearse");
    }
    if (render_op && op_given(a, "step") && op_given(a, "max-error")) {
        return err_set(e, ERR_USAGE, "--step and --max-error both choose the step: give one");
    }
    if (op_flag(a, "play") && op_flag(a, "json")) {
        return err_set(e, ERR_USAGE, "--play and --json both use standard output: give one");
    }
    int mode = op_choice(a, "mode");
    TfSpec ts = { .preset = op_str(a, "preset"), .mode = mode,
                  .has_level = op_given(a, "level"), .level = op_num(a, "level"),
                  .width = render_op ? op_num(a, "width") : 0,
                  .has_window = op_given(a, "window") };
    if (!ts.preset && mode < 0) {
        if (!j->rehearse) {
            return err_set(e, ERR_USAGE, "--mode surface|transparent|mip (or --preset P) is "
                           "required");
        }
        ts.mode = TF_SURFACE;
    }
    int n;
    const double *w = op_vec(a, "window", &n);
    if (ts.has_window && w && n == 2) {
        ts.lo = w[0];
        ts.hi = w[1];
    }
    int rc = setup_view(j, a, e);
    if (rc) {
        return rc;
    }
    j->o.shading = !op_flag(a, "no-shade");
    j->o.step = op_has(a, "step") ? op_num(a, "step") : 0;
    j->o.preview = (int)op_int(a, "preview");
    j->o.threads = threads;
    j->max_error = render_op && op_has(a, "max-error") ? op_num(a, "max-error") : 0;
    double vmin, vmax;
    vol_range_once(vol, &vmin, &vmax);
    if ((rc = tf_from_spec(&j->o.tf, &ts, vmin, vmax, e))
        || (rc = setup_cuts(j, op_str(a, "cut"), vol, e))) {
        return rc;
    }
    if (!j->rehearse) {
        return ERR_OK;
    }
    const double *en = op_vec(a, "entry", &n), *ta;
    if (!op_has(a, "entry") || !en) {
        return err_set(e, ERR_USAGE, "--rehearse needs --entry X,Y,Z (mm)");
    }
    if (!op_has(a, "target") || !(ta = op_vec(a, "target", &n))) {
        return err_set(e, ERR_USAGE, "--rehearse needs --target X,Y,Z (mm)");
    }
    double rw = 20, rh = 20;
    if (!render_op && !op_given(a, "cut-size")) {
        rw = op_num(a, "width");
        rh = op_num(a, "height");
    } else if (op_given(a, "cut-size")
               && !parse_wxh(op_str(a, "cut-size"), 1, 1000, false, &rw, &rh)) {
        return err_set(e, ERR_USAGE, "--cut-size '%s' is not WxH (mm, 1 to 1000)",
                       op_str(a, "cut-size"));
    }
    if (op_has(a, "show-step") && op_int(a, "show-step") > op_int(a, "steps")) {
        return err_set(e, ERR_USAGE, "--show-step %ld is beyond --steps %ld",
                       op_int(a, "show-step"), op_int(a, "steps"));
    }
    if ((rc = rehearse_plan(&j->plan, vol, en, ta, rw, rh, (int)op_int(a, "steps"), e))) {
        return rc;
    }
    rehearse_view(&j->o.view, &j->plan);
    return ERR_OK;
}

static const char *const mode_names[] = { "surface", "transparent", "mip" };

/* One picture: the view (or one rehearsal step) into res (IMAGE). */
static int
picture(OpResult *res, const OpArgs *a, RenderJob *j, Vol *vol, const VrenBricks *bricks,
        Progress *pg, Err *e)
{
    VrenOpts *o = &j->o;
    if (j->rehearse) {
        int s = (int)op_int(a, "show-step");
        int rc = rehearse_cut(&j->cuts[j->n_cuts], &j->plan, s, e);
        if (rc) {
            return rc;
        }
        o->n_cuts = j->n_cuts + 1;
    }
    /* vol_values and the bricks apart from the timing: both are kept with the
     * volume by the viewer */
    if (!vol_values(vol, e)) {
        return e->code ? (int)e->code : ERR_NOMEM;
    }
    VrenBricks *own = NULL;
    double bsec = 0;
    if (!bricks) {
        double t0 = now();
        int rc = vren_bricks_new(&own, vol, e);
        if (rc) {
            return rc;
        }
        bsec = now() - t0;
        bricks = own;
    }
    o->bricks = bricks;
    VrenAcc acc;
    double asec = 0;
    int rc = ERR_OK;
    if (j->max_error > 0) {
        double t0 = now();
        rc = vren_step_for_error(&acc, vol, o, j->max_error, pg, e);
        asec = now() - t0;
        o->step = acc.step;
    }
    /* --depth: the map is made (the command line writes it) */
    bool depth = j->render_op && op_has(a, "depth");
    Img *im = NULL;
    double t0 = now();
    rc = rc ? rc : vren_render(&im, depth ? &res->depth : NULL, vol, o, pg, e);
    double rsec = now() - t0;
    vren_bricks_free(own);
    if (rc) {
        img_free(im);
        return rc;
    }
    tf_display_window(&o->tf, &res->window[0], &res->window[1]);
    size_t np = (size_t)im->w * (size_t)im->h * (size_t)im->nc;
    if (o->tf.mode == TF_MIP) {
        /* missed rays (NaN) show as the window's low end */
        for (size_t i = 0; i < np; i++) {
            im->data[i] = isnan(im->data[i]) ? (float)o->tf.lo : im->data[i];
        }
    }
    res->kind = OPR_IMAGE;
    res->img = im;
    snprintf(res->title, sizeof res->title, "%s", mode_names[o->tf.mode]);
    op_measure(res, "step_mm", o->step > 0 ? o->step : 0.0, "mm");
    op_measure(res, "cuts", j->n_cuts, NULL);
    op_measure(res, "render_seconds", rsec, "s");
    op_measure(res, "bricks_seconds", bsec, "s");
    char *js = NULL, *tx = NULL;
    size_t jn = 0, tn = 0;
    FILE *jf = open_memstream(&js, &jn), *tf = open_memstream(&tx, &tn);
    if (!jf || !tf) {
        if (jf) {
            fclose(jf);
        }
        free(js);
        return err_set(e, ERR_NOMEM, "render: out of memory");
    }
    fprintf(jf, "\"file\": ");
    text_json_put(jf, a->n_pos > 0 ? a->pos[0] : "");
    fprintf(jf, ", \"mode\": \"%s\"", mode_names[o->tf.mode]);
    fprintf(tf, "%s %s az %.0f el %.0f %dx%d\n", mode_names[o->tf.mode],
        op_str(a, "preset") ? op_str(a, "preset") : "", o->view.az, o->view.el, im->w, im->h);
    if (j->rehearse) {
        fprintf(jf, ", \"step\": %ld, \"depth_mm\": %.3f", op_int(a, "show-step"),
            rehearse_depth(&j->plan, (int)op_int(a, "show-step")));
    }
    if (j->max_error > 0) {
        op_measure(res, "max_error", j->max_error, NULL);
        op_measure(res, "error_estimate", acc.rmse, NULL);
        op_measure(res, "error_seconds", asec, "s");
        fprintf(jf, ", \"error_met\": %s, \"error_curve\": [", acc.met ? "true" : "false");
        for (int k = 0; k < acc.n; k++) {
            fprintf(jf, "%s[%.6g, %.6g]", k ? ", " : "", acc.steps[k], acc.errs[k]);
        }
        fprintf(jf, "]");
        fprintf(tf, "step %.4g mm: estimated error %.3f %s %.3g (rays 1 in %dx%d, reference "
            "step %.4g mm, %.2f s)\n", acc.step, acc.rmse, acc.met ? "<=" : "above the target",
            j->max_error, acc.rays_k, acc.rays_k, acc.ref_step, asec);
    }
    fclose(jf);
    fclose(tf);
    res->json = js;
    res->text = tx;
    return ERR_OK;
}

/* Every rehearsal step: a frame each (res FRAMES, captioned with the step's
 * depth), and the profile along the path (the text, also as x, y). */
static int
rehearse_all(OpResult *res, const OpArgs *a, RenderJob *j, Vol *vol, Progress *pg, Err *e)
{
    RehearsePlan *pl = &j->plan;
    res->frames = calloc((size_t)pl->steps, sizeof *res->frames);
    char *js = NULL, *tx = NULL;
    size_t jn = 0, tn = 0;
    FILE *jf = res->frames ? open_memstream(&js, &jn) : NULL;
    FILE *tf = jf ? open_memstream(&tx, &tn) : NULL;
    int rc = tf ? ERR_OK : err_set(e, ERR_NOMEM, "rehearsal: out of memory");
    VrenBricks *br = NULL;
    if (!rc && !vol_values(vol, e)) {
        rc = e->code ? (int)e->code : ERR_NOMEM;
    }
    rc = rc ? rc : vren_bricks_new(&br, vol, e);
    j->o.bricks = br;
    j->o.n_cuts = j->n_cuts + 1;
    for (int s = 1; s <= pl->steps && !rc; s++) {
        OpFrame *fr = &res->frames[res->n_frames];
        double d = rehearse_depth(pl, s);
        rc = rehearse_cut(&j->cuts[j->n_cuts], pl, s, e);
        rc = rc ? rc : vren_render(&fr->img, NULL, vol, &j->o, pg, e);
        if (rc) {
            break;
        }
        res->n_frames++;
        snprintf(fr->caption, sizeof fr->caption, "step %d depth %.2f mm", s, d);
        fr->json = text_printf("\"step\": %d, \"depth_mm\": %.3f", s, d);
        rc = fr->json ? ERR_OK : err_set(e, ERR_NOMEM, "rehearsal: out of memory");
    }
    vren_bricks_free(br);
    double *dist = NULL, *val = NULL;
    int n = 0;
    rc = rc ? rc : rehearse_profile(&dist, &val, &n, vol, pl, 1.0, e);
    if (!rc) {
        fprintf(jf, "\"length_mm\": %.3f, \"profile\": [", pl->length);
        fprintf(tf, "path length %.2f mm; profile (mm value):\n", pl->length);
        for (int i = 0; i < n; i++) {
            if (isnan(val[i])) {
                fprintf(jf, "%s[%.3f, null]", i ? ", " : "", dist[i]);
            } else {
                fprintf(jf, "%s[%.3f, %.6g]", i ? ", " : "", dist[i], val[i]);
            }
            fprintf(tf, "%.2f %.6g\n", dist[i], val[i]);
        }
        fprintf(jf, "]");
    }
    if (jf) {
        fclose(jf);
    }
    if (tf) {
        fclose(tf);
    }
    res->json = js;
    res->text = tx;
    if (!rc && n > 0) {
        res->x = malloc(sizeof *res->x * (size_t)n);
        res->y = malloc(sizeof *res->y * (size_t)n);
        if (res->x && res->y) {
            memcpy(res->x, dist, sizeof *res->x * (size_t)n);
            memcpy(res->y, val, sizeof *res->y * (size_t)n);
            res->n = n;
        }
        snprintf(res->xlabel, sizeof res->xlabel, "depth from the entry (mm)");
        snprintf(res->ylabel, sizeof res->ylabel, "value");
    }
    alloc_free(dist);
    alloc_free(val);
    if (rc) {
        return rc; /* the caller frees what res holds */
    }
    res->kind = OPR_FRAMES;
    res->delay_ms = (int)op_int(a, "delay");
    snprintf(res->title, sizeof res->title, "rehearsal %.0f mm", pl->length);
    return ERR_OK;
}

int
op_render_run(OpResult *res, const OpArgs *a, const OpIn *in, const VrenBricks *bricks,
              Progress *pg, Err *e)
{
    RenderJob j;
    int rc = op_render_setup(&j, a, in->vol, in->threads, e);
    if (rc) {
        return rc;
    }
    if (j.rehearse && !op_has(a, "show-step")) {
        return rehearse_all(res, a, &j, in->vol, pg, e);
    }
    return picture(res, a, &j, in->vol, bricks, pg, e);
}

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    return op_render_run(res, a, in, NULL, pg, e);
}

OP_DECLARE(render) = {
    .name = "render",
    .summary = "volume rendering: surface, transparent, mip, cut-aways, rehearsal",
    .usage = "IN",
    .details = "Ray casting after Levoy 1988: trilinear samples every --step mm along each\n"
               "pixel's ray, classified from value and gradient magnitude, Phong-shaded,\n"
               "composited front to back with opacity corrected for the step, early ray\n"
               "termination.  --json: seconds = the whole run; render_seconds the rendering\n"
               "alone, bricks_seconds the brick grid.  --rehearse writes PREFIX_001.png ...,\n"
               "or one animated PNG when -o ends in .apng, and prints each step's depth and\n"
               "the intensity profile along the path (every 1 mm).  doc/vren.md",
    .fields = render_fields,
    .n_fields = (int)(sizeof render_fields / sizeof render_fields[0]),
    .in = OPI_VOLUME,
    .res = OPR_IMAGE,
    .flags = OP_OUT | OP_OUT_REQ | OP_REPEAT | OP_THREADS | OP_LABELS,
    .run = run,
    .min_pos = 1,
    .max_pos = 1,
};
