/* cmd_render.c - `anamica render FILE --mode M [...]`: ray-cast volume rendering,
 * cut-away blocks and surgery rehearsal (--rehearse). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "../alg/rehearse.h"
#include "../alg/tf.h"
#include "../alg/vren.h"
#include "../alg/vren_acc.h"
#include "../alg/zoom.h"
#include "../core/alloc.h"
#include "../core/pix.h"
#include "../io/rfile.h"
#include "../show/out_apng.h"
#include "../show/out_sixel.h"
#include "../show/out_text.h"
#include "../show/term.h"
#include "cli.h"

#define RENDER_CUTS_MAX 64

static void
render_help(void)
{
    printf("usage: anamica render FILE --mode surface|transparent|mip [--preset P]\n"
           "                      [--level L --width W] [--window LO:HI]\n"
           "                      [--az A --el E --roll R --zoom Z --perspective]\n"
           "                      [--size WxH] [--step MM] [--preview K] [--threads N]\n"
           "                      [--cut X0:X1,Y0:Y1,Z0:Z1 ...] [--no-shade] [--depth OUT]\n"
           "                      [--json] [--repeat N] -o OUT\n"
           "       anamica render FILE --rehearse --entry X,Y,Z --target X,Y,Z\n"
           "                      --cut-size WxH [--steps N] [--preset P] [--delay MS]\n"
           "                      [--play] -o PREFIX|OUT.apng\n\n"
           "Ray casting after Levoy 1988: trilinear samples every MM along each pixel's ray,\n"
           "classified from value and gradient magnitude, Phong-shaded, composited front to\n"
           "back with opacity corrected for the step, early ray termination.\n"
           "  surface        isovalue contour (--level L, transition --width W mm)\n"
           "  transparent    region boundaries, several tissues (presets brain, vessels)\n"
           "  mip            maximum intensity projection (--depth OUT: its depth, mm)\n"
           "  --preset P     bone, skin, vessels, brain (HU for CT, else fractions of the max)\n"
           "  --window LO:HI display window (mip) and grey of cut walls\n"
           "  --az/--el/--roll degrees (az 0 el 0: the eye anterior, facing the face)\n"
           "  --zoom Z       1 = the volume's bounding sphere fits; --perspective\n"
           "  --size WxH     output pixels (default 512x512)\n"
           "  --step MM      sample distance (default the smallest voxel spacing)\n"
           "  --max-error E  the largest step whose RMSE (8-bit levels) against a step-1/16\n"
           "                 reference is at most E, measured for this scene on 1/16 of its\n"
           "                 rays (0.3 is about the 8-bit floor; 1 hardly visible)\n"
           "  --preview K    one ray per KxK pixels\n"
           "  --cut B        cut away voxels X0:X1,Y0:Y1,Z0:Z1 (inclusive; repeatable); the\n"
           "                 walls are opaque and show the grey values inside\n"
           "  --json         one JSON object; seconds = the rendering alone (bricks apart)\n"
           "  --repeat N     render N times, report the median seconds\n"
           "  --rehearse     surgery rehearsal: a WxH mm channel from --entry toward --target\n"
           "                 (patient mm, RAS), deepened in --steps N (default 8) frames\n"
           "                 PREFIX_001.png ..., or one animated PNG when -o ends in .apng;\n"
           "                 prints each step's depth and the intensity profile along the\n"
           "                 path (every 1 mm)\n"
           "  --delay MS     APNG and --play: each frame shown MS ms (default 500)\n"
           "  --play         then play the frames in place on the terminal (sixel when it\n"
           "                 draws it, else character cells); stdout must be a terminal\n\n%s",
           cli_input_help);
}

static double
render_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int
render_cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static bool
render_parse3(const char *s, double out[3])
{
    char *end;
    const char *p = s;
    for (int k = 0; k < 3; k++) {
        out[k] = strtod(p, &end);
        if (end == p || !isfinite(out[k])) {
            return false;
        }
        if (*end != (k == 2 ? '\0' : ',')) {
            return false;
        }
        p = end + 1;
    }
    return true;
}

static bool
render_parse_box(const char *s, double lo[3], double hi[3])
{
    char *end;
    const char *p = s;
    for (int k = 0; k < 6; k++) {
        double v = strtod(p, &end);
        if (end == p || !isfinite(v)) {
            return false;
        }
        char want = (k == 5) ? '\0' : (k % 2 == 0 ? ':' : ',');
        if (*end != want) {
            return false;
        }
        if (k % 2 == 0) {
            lo[k / 2] = v;
        } else {
            hi[k / 2] = v;
        }
        p = end + 1;
    }
    return lo[0] <= hi[0] && lo[1] <= hi[1] && lo[2] <= hi[2];
}

static bool
render_parse_wxh(const char *s, double *w, double *h)
{
    char *end;
    *w = strtod(s, &end);
    if (end == s || (*end != 'x' && *end != 'X' && *end != ',')) {
        return false;
    }
    const char *p = end + 1;
    *h = strtod(p, &end);
    return end != p && !*end && isfinite(*w) && isfinite(*h);
}

/* Missed rays (NaN) of a mip picture become the window's low end for display. */
static void
render_nan_to(Img *im, float v)
{
    size_t n = (size_t)im->w * (size_t)im->h * (size_t)im->nc;
    for (size_t i = 0; i < n; i++) {
        if (isnan(im->data[i])) {
            im->data[i] = v;
        }
    }
}

/* The rehearsal's options, as given. */
typedef struct RenderReh {
    const char *entry, *target, *rect, *steps, *delay, *out;
    bool json, play;
} RenderReh;

/* Frames kept for --play, already encoded for the terminal. */
typedef struct RenderPlay {
    TermCaps tc;
    char **buf;
    size_t *len;
    int n, lines;   /* lines: the most text lines one frame takes */
} RenderPlay;

static void
render_play_free(RenderPlay *pl)
{
    for (int i = 0; i < pl->n; i++) {
        free(pl->buf[i]);   /* open_memstream's buffers come from malloc */
    }
    alloc_free(pl->buf);
    alloc_free(pl->len);
}

/* Encodes one frame (a caption line, then sixel or character cells) sized to
 * two thirds of the terminal, so the frames can be redrawn in place. */
static int
render_play_add(RenderPlay *pl, const Img *im, int step, int steps, double depth, Err *e)
{
    TermCaps *tc = &pl->tc;
    int rows = tc->rows * 2 / 3 > 3 ? tc->rows * 2 / 3 : 3;
    char *b = NULL;
    size_t n = 0;
    FILE *fp = open_memstream(&b, &n);
    if (!fp) {
        return err_set(e, ERR_NOMEM, "--play: no memory for frame %d", step);
    }
    fprintf(fp, "\033[2Kstep %d/%d  depth %.2f mm\n", step, steps, depth);
    int rc = ERR_OK, lines = 1;
    if (tc->sixel) {
        /* within xterm's 1000 px sixel limit */
        int pw = tc->cell_w * tc->cols, ph = tc->cell_h * (rows - 1);
        pw = pw > 1000 ? 1000 : pw;
        ph = ph > 1000 ? 1000 : ph;
        double s = fmin((double)pw / im->w, (double)ph / im->h);
        int fw = (int)fmax(1, floor(im->w * s)), fh = (int)fmax(1, floor(im->h * s));
        Img *fit = NULL;
        Pix *p = NULL;
        rc = zoom_bilinear(&fit, im, fw, fh, e);
        if (!rc && !(p = pix_from_img(fit, 0, 255, e))) {
            rc = e->code ? (int)e->code : ERR_NOMEM;
        }
        rc = rc ? rc : out_sixel_write(fp, p, 256, e);
        lines += (fh + tc->cell_h - 1) / tc->cell_h;
        pix_free(p);
        img_free(fit);
    } else {
        Pix *p = pix_from_img(im, 0, 255, e);
        rc = p ? out_text_write(fp, p, tc->cols - 1, rows - 1, tc->color256, e)
               : (e->code ? (int)e->code : ERR_NOMEM);
        pix_free(p);
    }
    fclose(fp);
    if (!rc && !tc->sixel) {
        lines = 0;
        for (size_t i = 0; i < n; i++) {
            lines += b[i] == '\n';
        }
    }
    if (rc) {
        free(b);
        return rc;
    }
    pl->buf[pl->n] = b;
    pl->len[pl->n] = n;
    pl->n++;
    pl->lines = lines > pl->lines ? lines : pl->lines;
    return ERR_OK;
}

/* Shows the frames one after another in the same place: space is made
 * first (so nothing scrolls), the cursor saved there and restored for each
 * frame. */
static void
render_play_show(const RenderPlay *pl, int delay_ms)
{
    int L = pl->lines;
    for (int i = 0; i < L; i++) {
        fputc('\n', stdout);
    }
    printf("\033[%dA\0337", L);
    for (int i = 0; i < pl->n; i++) {
        printf("\0338");
        fwrite(pl->buf[i], 1, pl->len[i], stdout);
        fflush(stdout);
        if (i + 1 < pl->n) {
            struct timespec ts = { delay_ms / 1000, (long)(delay_ms % 1000) * 1000000L };
            nanosleep(&ts, NULL);
        }
    }
    printf("\0338\033[%dB", L);   /* the line below the frames */
    fflush(stdout);
}

static int
render_rehearse(Vol *vol, VrenOpts *o, const RenderReh *r)
{
    double en[3], ta[3], rw, rh;
    if (!r->entry || !render_parse3(r->entry, en)) {
        return cli_usage("render", "--rehearse needs --entry X,Y,Z (mm)");
    }
    if (!r->target || !render_parse3(r->target, ta)) {
        return cli_usage("render", "--rehearse needs --target X,Y,Z (mm)");
    }
    if (!r->rect || !render_parse_wxh(r->rect, &rw, &rh)) {
        return cli_usage("render", "--rehearse needs --cut-size WxH (mm)");
    }
    long steps = 8, delay = 500;
    if (r->steps && (!cli_parse_long(r->steps, &steps) || steps < 1 || steps > 1000)) {
        return cli_usage("render", "--steps '%s' is not a whole number from 1 to 1000", r->steps);
    }
    if (r->delay && (!cli_parse_long(r->delay, &delay) || delay < 0 || delay > 65535)) {
        return cli_usage("render", "--delay '%s' is not a whole number of ms from 0 to 65535",
                         r->delay);
    }
    bool apng = rfile_has_suffix(r->out, ".apng");
    if (r->play && r->json) {
        return cli_usage("render", "--play and --json both use standard output: give one");
    }
    if (r->play && !isatty(STDOUT_FILENO)) {
        return cli_usage("render", "--play needs standard output to be a terminal; leave it "
                         "out to write the frames only");
    }
    Err e;
    err_clear(&e);
    RehearsePlan pl;
    if (rehearse_plan(&pl, vol, en, ta, rw, rh, (int)steps, &e)) {
        return cli_fail(&e);
    }
    rehearse_view(&o->view, &pl);
    VrenCut cut;
    o->cuts = &cut;
    o->n_cuts = 1;
    RenderPlay play;
    memset(&play, 0, sizeof play);
    if (r->play) {
        term_probe(&play.tc, STDIN_FILENO, STDOUT_FILENO, 300);
        play.buf = alloc_zero((size_t)pl.steps, sizeof *play.buf, "--play frames", &e);
        play.len = alloc_zero((size_t)pl.steps, sizeof *play.len, "--play frames", &e);
        if (!play.buf || !play.len) {
            render_play_free(&play);
            return cli_fail(&e);
        }
    }
    OutApng *an = NULL;
    int rc = CLI_OK;
    if (r->json) {
        printf("{\"steps\": [");
    }
    for (int s = 1; s <= pl.steps && !rc; s++) {
        Img *im = NULL;
        if (rehearse_cut(&cut, &pl, s, &e) || vren_render(&im, NULL, vol, o, NULL, &e)) {
            rc = cli_fail(&e);
            break;
        }
        double d = rehearse_depth(&pl, s);
        char path[4096];
        if (apng) {
            /* frames are RGB (a mip frame's grey is expanded), so all match */
            Pix *p = pix_from_img(im, 0, 255, &e);
            if (!p || (!an && out_apng_open(&an, r->out, p->w, p->h, 3, pl.steps, (int)delay,
                                            cli_cmdline, &e))
                || out_apng_add(an, p, &e)) {
                rc = cli_fail(&e);
            }
            pix_free(p);
            snprintf(path, sizeof path, "%s", r->out);
        } else {
            snprintf(path, sizeof path, "%s_%03d.png", r->out, s);
            rc = cli_img_write(path, im, 0, 255, false);
        }
        if (!rc && r->play && render_play_add(&play, im, s, pl.steps, d, &e)) {
            rc = cli_fail(&e);
        }
        img_free(im);
        if (rc) {
            break;
        }
        if (r->json) {
            printf("%s{\"step\": %d, \"depth_mm\": %.3f, \"frame\": ", s > 1 ? ", " : "", s, d);
            cli_json_str(stdout, path);
            if (apng) {
                printf(", \"index\": %d", s);
            }
            printf("}");
        } else if (apng) {
            printf("step %d depth %.2f mm %s frame %d\n", s, d, path, s);
        } else {
            printf("step %d depth %.2f mm %s\n", s, d, path);
        }
    }
    if (an && rc) {
        out_apng_abort(an);   /* nothing is left at -o */
    } else if (an && out_apng_close(an, &e)) {
        rc = cli_fail(&e);
    }
    if (rc) {
        render_play_free(&play);
        return rc;
    }
    double *dist = NULL, *val = NULL;
    int n = 0;
    if (rehearse_profile(&dist, &val, &n, vol, &pl, 1.0, &e)) {
        render_play_free(&play);
        return cli_fail(&e);
    }
    if (r->json) {
        printf("], \"length_mm\": %.3f, ", pl.length);
        if (apng) {
            printf("\"delay_ms\": %ld, ", delay);
        }
        printf("\"profile\": [");
        for (int i = 0; i < n; i++) {
            if (isnan(val[i])) {
                printf("%s[%.3f, null]", i ? ", " : "", dist[i]);
            } else {
                printf("%s[%.3f, %.6g]", i ? ", " : "", dist[i], val[i]);
            }
        }
        printf("]}\n");
    } else {
        printf("path length %.2f mm; profile (mm value):\n", pl.length);
        for (int i = 0; i < n; i++) {
            printf("%.2f %.6g\n", dist[i], val[i]);
        }
    }
    alloc_free(dist);
    alloc_free(val);
    if (r->play) {
        render_play_show(&play, (int)delay);
    }
    render_play_free(&play);
    return CLI_OK;
}

CLI_COMMAND(render, "volume rendering: surface, transparent, mip, cut-aways, rehearsal")
{
    CliInput in;
    memset(&in, 0, sizeof in);
    const char *mode_s = NULL, *preset = NULL, *level_s = NULL, *width_s = NULL, *win_s = NULL;
    const char *az_s = NULL, *el_s = NULL, *roll_s = NULL, *zoom_s = NULL, *size_s = NULL;
    const char *step_s = NULL, *prev_s = NULL, *th_s = NULL, *rep_s = NULL, *out = NULL;
    const char *depth_out = NULL, *entry_s = NULL, *target_s = NULL, *rect_s = NULL;
    const char *steps_s = NULL, *delay_s = NULL, *maxerr_s = NULL;
    const char *cut_s[RENDER_CUTS_MAX];
    int n_cut = 0;
    bool json = false, persp = false, noshade = false, rehearse = false, play = false;
    for (int i = 1; i < argc; i++) {
        const char *v;
        if (cli_is_help(argv[i])) {
            render_help();
            return CLI_OK;
        } else if (cli_opt(argv, argc, &i, "--mode", &v)) {
            mode_s = v;
        } else if (cli_opt(argv, argc, &i, "--preset", &v)) {
            preset = v;
        } else if (cli_opt(argv, argc, &i, "--level", &v)) {
            level_s = v;
        } else if (cli_opt(argv, argc, &i, "--width", &v)) {
            width_s = v;
        } else if (cli_opt(argv, argc, &i, "--window", &v)) {
            win_s = v;
        } else if (cli_opt(argv, argc, &i, "--az", &v)) {
            az_s = v;
        } else if (cli_opt(argv, argc, &i, "--el", &v)) {
            el_s = v;
        } else if (cli_opt(argv, argc, &i, "--roll", &v)) {
            roll_s = v;
        } else if (cli_opt(argv, argc, &i, "--zoom", &v)) {
            zoom_s = v;
        } else if (cli_opt(argv, argc, &i, "--size", &v)) {
            size_s = v;
        } else if (cli_opt(argv, argc, &i, "--step", &v)) {
            step_s = v;
        } else if (cli_opt(argv, argc, &i, "--max-error", &v)) {
            maxerr_s = v;
        } else if (cli_opt(argv, argc, &i, "--preview", &v)) {
            prev_s = v;
        } else if (cli_opt(argv, argc, &i, "--threads", &v)) {
            th_s = v;
        } else if (cli_opt(argv, argc, &i, "--repeat", &v)) {
            rep_s = v;
        } else if (cli_opt(argv, argc, &i, "--depth", &v)) {
            depth_out = v;
        } else if (cli_opt(argv, argc, &i, "--entry", &v)) {
            entry_s = v;
        } else if (cli_opt(argv, argc, &i, "--target", &v)) {
            target_s = v;
        } else if (cli_opt(argv, argc, &i, "--cut-size", &v) ||
                   cli_opt(argv, argc, &i, "--rect", &v)) {
            rect_s = v;
        } else if (cli_opt(argv, argc, &i, "--steps", &v)) {
            steps_s = v;
        } else if (cli_opt(argv, argc, &i, "--delay", &v)) {
            delay_s = v;
        } else if (cli_flag(argv, &i, "--play")) {
            play = true;
        } else if (cli_opt(argv, argc, &i, "--cut", &v)) {
            if (n_cut >= RENDER_CUTS_MAX) {
                return cli_usage("render", "at most %d --cut blocks", RENDER_CUTS_MAX);
            }
            cut_s[n_cut++] = v;
        } else if (cli_opt(argv, argc, &i, "-o", &v)) {
            out = v;
        } else if (cli_flag(argv, &i, "--perspective")) {
            persp = true;
        } else if (cli_flag(argv, &i, "--no-shade")) {
            noshade = true;
        } else if (cli_flag(argv, &i, "--rehearse")) {
            rehearse = true;
        } else if (cli_flag(argv, &i, "--json")) {
            json = true;
        } else if (cli_input_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] != '-' && in.n_paths < (int)(sizeof in.paths / sizeof in.paths[0])) {
            in.paths[in.n_paths++] = argv[i];
        } else {
            return cli_usage("render", "unknown option '%s'", argv[i]);
        }
    }
    if (in.n_paths == 0) {
        return cli_usage("render", "no input file given");
    }
    if (!out) {
        return cli_usage("render", "-o OUT is required");
    }
    if (!rehearse && (delay_s || play)) {
        return cli_usage("render", "--delay and --play are for --rehearse");
    }
    TfMode mode = TF_SURFACE;
    bool mode_set = mode_s != NULL;
    if (mode_s) {
        if (!strcmp(mode_s, "surface")) {
            mode = TF_SURFACE;
        } else if (!strcmp(mode_s, "transparent")) {
            mode = TF_TRANSPARENT;
        } else if (!strcmp(mode_s, "mip")) {
            mode = TF_MIP;
        } else {
            return cli_usage("render", "--mode '%s': want surface, transparent or mip", mode_s);
        }
    } else if (!preset && !rehearse) {
        return cli_usage("render", "--mode surface|transparent|mip (or --preset P) is required");
    }
    VrenOpts o;
    vren_opts_default(&o);
    double d;
    long n;
    struct {
        const char *s, *name;
        double *dst;
    } nums[] = {
        { az_s, "--az", &o.view.az }, { el_s, "--el", &o.view.el },
        { roll_s, "--roll", &o.view.roll }, { zoom_s, "--zoom", &o.view.zoom },
        { step_s, "--step", &o.step },
    };
    for (size_t k = 0; k < sizeof nums / sizeof nums[0]; k++) {
        if (nums[k].s) {
            if (!cli_parse_double(nums[k].s, &d) || !isfinite(d)) {
                return cli_usage("render", "%s '%s' is not a number", nums[k].name, nums[k].s);
            }
            *nums[k].dst = d;
        }
    }
    if (step_s && !(o.step > 0)) {
        return cli_usage("render", "--step '%s' must be > 0 (mm)", step_s);
    }
    double maxerr = 0;
    if (maxerr_s) {
        if (step_s) {
            return cli_usage("render", "--step and --max-error both choose the step: give one");
        }
        if (!cli_parse_double(maxerr_s, &maxerr) || !(maxerr > 0) || !isfinite(maxerr)) {
            return cli_usage("render", "--max-error '%s' is not a number > 0 (RMSE, 8-bit "
                             "levels)", maxerr_s);
        }
    }
    o.view.perspective = persp;
    o.shading = !noshade;
    if (size_s) {
        double w, h;
        if (!render_parse_wxh(size_s, &w, &h) || w < 1 || h < 1 || w > 16384 || h > 16384 ||
            w != floor(w) || h != floor(h)) {
            return cli_usage("render", "--size '%s' is not WxH (pixels, 1 to 16384)", size_s);
        }
        o.view.w = (int)w;
        o.view.h = (int)h;
    }
    if (prev_s) {
        if (!cli_parse_long(prev_s, &n) || n < 1 || n > 64) {
            return cli_usage("render", "--preview '%s' is not a whole number from 1 to 64",
                             prev_s);
        }
        o.preview = (int)n;
    }
    if (th_s) {
        if (!cli_parse_long(th_s, &n) || n < 0 || n > 256) {
            return cli_usage("render", "--threads '%s' is not a whole number from 0 to 256",
                             th_s);
        }
        o.threads = (int)n;
    }
    int repeat = 1;
    if (rep_s) {
        if (!cli_parse_long(rep_s, &n) || n < 1 || n > 1000) {
            return cli_usage("render", "--repeat '%s' is not a whole number from 1 to 1000",
                             rep_s);
        }
        repeat = (int)n;
    }
    double cut_lo[RENDER_CUTS_MAX][3], cut_hi[RENDER_CUTS_MAX][3];
    for (int k = 0; k < n_cut; k++) {
        if (!render_parse_box(cut_s[k], cut_lo[k], cut_hi[k])) {
            return cli_usage("render", "--cut '%s' is not X0:X1,Y0:Y1,Z0:Z1 (voxels, X0 <= X1)",
                             cut_s[k]);
        }
    }
    double wlo = 0, whi = 0, level = 0, width = 1.5;
    if (win_s && (!cli_parse_range(win_s, &wlo, &whi) || !(wlo < whi))) {
        return cli_usage("render", "--window '%s' is not LO:HI with LO < HI", win_s);
    }
    if (level_s && (!cli_parse_double(level_s, &level) || !isfinite(level))) {
        return cli_usage("render", "--level '%s' is not a number", level_s);
    }
    if (width_s && (!cli_parse_double(width_s, &width) || !(width > 0))) {
        return cli_usage("render", "--width '%s' is not a number > 0 (mm)", width_s);
    }

    Vol *vol = NULL;
    int rc = cli_input_load(&in, &vol);
    if (rc) {
        return rc;
    }
    Err e;
    err_clear(&e);
    double vmin, vmax;
    vol_range(vol, &vmin, &vmax);
    bool ct = isfinite(vmin) && vmin < -500;
    if (preset) {
        if (tf_preset(&o.tf, preset, ct, vmin, vmax, &e)) {
            vol_unref(vol);
            return cli_usage("render", "%s", e.msg);
        }
        if (mode_set && mode != o.tf.mode) {
            /* the preset's tissues in another mode */
            o.tf.mode = mode;
            if (mode == TF_SURFACE) {
                int best = 0;
                for (int i = 0; i < o.tf.n; i++) {
                    best = o.tf.t[i].opacity > o.tf.t[best].opacity ? i : best;
                }
                o.tf.t[0] = o.tf.t[best];
                o.tf.t[0].opacity = 1;
                o.tf.t[0].width = 1.5;
                o.tf.n = 1;
            }
        }
    } else if (mode == TF_SURFACE) {
        static const float rgb[3] = { 230, 210, 190 };
        if (!level_s) {
            level = vmin + 0.16 * (vmax - vmin);
        }
        tf_surface(&o.tf, level, width, 1.0, rgb);
        o.tf.lo = vmin;
        o.tf.hi = vmax > vmin ? vmax : vmin + 1;
    } else if (mode == TF_TRANSPARENT) {
        tf_preset(&o.tf, "brain", ct, vmin, vmax, &e);
    } else {
        o.tf.mode = TF_MIP;
        o.tf.lo = vmin;
        o.tf.hi = vmax > vmin ? vmax : vmin + 1;
    }
    if (level_s && o.tf.mode == TF_SURFACE) {
        o.tf.t[0].value = level;
        o.tf.t[0].width = width;
    }
    if (win_s) {
        o.tf.lo = wlo;
        o.tf.hi = whi;
    }
    VrenCut cuts[RENDER_CUTS_MAX];
    for (int k = 0; k < n_cut; k++) {
        vren_cut_voxels(&cuts[k], vol, cut_lo[k], cut_hi[k]);
    }
    o.cuts = cuts;
    o.n_cuts = n_cut;
    if (rehearse) {
        RenderReh r = { entry_s, target_s, rect_s, steps_s, delay_s, out, json, play };
        rc = render_rehearse(vol, &o, &r);
        vol_unref(vol);
        return rc;
    }
    VrenBricks *br = NULL;
    double *secs = alloc_array((size_t)repeat, sizeof *secs, "timings", &e);
    Img *im = NULL, *dp = NULL;
    if (!secs) {
        vol_unref(vol);
        return cli_fail(&e);
    }
    /* vol_values once, outside the timing: it is kept with the volume */
    if (!vol_values(vol, &e)) {
        goto fail;
    }
    /* the bricks belong to the volume (made once, as the TUI keeps them) */
    double tb = render_now();
    if (vren_bricks_new(&br, vol, &e)) {
        goto fail;
    }
    double bsec = render_now() - tb;
    o.bricks = br;
    VrenAcc acc;
    double asec = 0;
    if (maxerr_s) {
        double ta = render_now();
        if (vren_step_for_error(&acc, vol, &o, maxerr, NULL, &e)) {
            goto fail;
        }
        asec = render_now() - ta;
        o.step = acc.step;
        if (!json) {
            printf("step %.4g mm: estimated error %.3f %s %.3g (rays 1 in %dx%d, "
                   "reference step %.4g mm, %.2f s)\n", acc.step, acc.rmse,
                   acc.met ? "<=" : "above the target", maxerr, acc.rays_k, acc.rays_k,
                   acc.ref_step, asec);
        }
    }
    for (int r = 0; r < repeat; r++) {
        img_free(im);
        img_free(dp);
        im = dp = NULL;
        double t0 = render_now();
        if (vren_render(&im, depth_out ? &dp : NULL, vol, &o, NULL, &e)) {
            goto fail;
        }
        secs[r] = render_now() - t0;
    }
    qsort(secs, (size_t)repeat, sizeof *secs, render_cmp_d);
    double sec = secs[repeat / 2];
    if (o.tf.mode == TF_MIP) {
        render_nan_to(im, (float)o.tf.lo);
        rc = cli_img_write(out, im, o.tf.lo, o.tf.hi, false);
    } else {
        rc = cli_img_write(out, im, 0, 255, false);
    }
    if (!rc && depth_out && dp) {
        double c0 = INFINITY, c1 = -INFINITY;
        for (size_t i = 0; i < (size_t)dp->w * (size_t)dp->h; i++) {
            double z = dp->data[i];
            if (isfinite(z)) {
                c0 = z < c0 ? z : c0;
                c1 = z > c1 ? z : c1;
            }
        }
        /* near is bright; background (NaN) shows as the no-data colour in a PNG */
        rc = cli_img_write(depth_out, dp, c0 < c1 ? c1 : 1, c0 < c1 ? c0 : 0, false);
    }
    if (!rc && json) {
        printf("{\"file\": ");
        cli_json_str(stdout, in.paths[0]);
        const char *mn[] = { "surface", "transparent", "mip" };
        printf(", \"mode\": \"%s\", \"w\": %d, \"h\": %d, \"step_mm\": %.6g, "
               "\"window\": [%.6g, %.6g], \"cuts\": %d, \"seconds\": %.6f, \"repeat\": %d, "
               "\"bricks_seconds\": %.6f",
               mn[o.tf.mode], im->w, im->h, o.step > 0 ? o.step : 0.0, o.tf.lo, o.tf.hi,
               n_cut, sec, repeat, bsec);
        if (maxerr_s) {
            printf(", \"max_error\": %.6g, \"error_estimate\": %.6g, \"error_met\": %s, "
                   "\"error_seconds\": %.6f, \"error_curve\": [", maxerr, acc.rmse,
                   acc.met ? "true" : "false", asec);
            for (int k = 0; k < acc.n; k++) {
                printf("%s[%.6g, %.6g]", k ? ", " : "", acc.steps[k], acc.errs[k]);
            }
            printf("]");
        }
        printf("}\n");
    }
    img_free(im);
    img_free(dp);
    vren_bricks_free(br);
    alloc_free(secs);
    vol_unref(vol);
    return rc;
fail:
    img_free(im);
    img_free(dp);
    vren_bricks_free(br);
    alloc_free(secs);
    vol_unref(vol);
    return cli_fail(&e);
}
