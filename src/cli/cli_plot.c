/* cli_plot.c - plot results (OPR_PLOT) on the command line, for any op:
 * -o PLOT.png | PLOT.six | - draws res->x, y (and y2) in res->plot_style;
 * --json prints the measures, the extra members and the series; otherwise
 * the series are printed as text columns under '#' comment lines.
 *
 * Conventions the ops follow (OpResult has no fields for them):
 *   - PLOT_STEPS and PLOT_BARS: x holds n + 1 bin edges, y (and y2) n values;
 *   - an op's --log flag, when it has one, puts y on a log axis;
 *   - an op's --plot-size WxH, when it has one, sizes the picture;
 *   - two series are named "region 1" and "region 2" in the legend, as the
 *     viewer names them. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../core/pix.h"
#include "../io/rfile.h"
#include "../show/out_png.h"
#include "../show/out_sixel.h"
#include "../show/plot.h"
#include "cli.h"
#include "cli_op.h"

#define PLOT_W 480
#define PLOT_H 320

static bool
bins_style(int style)
{
    return style == PLOT_STEPS || style == PLOT_BARS;
}

static const char *
style_name(int style)
{
    static const char *const names[PLOT_STYLE_COUNT] = { "lines", "points", "linespoints",
                                                         "steps", "bars" };
    return style >= 0 && style < PLOT_STYLE_COUNT ? names[style] : "lines";
}

/* Whole numbers (counts) as integers, the rest to 17 digits (a double read back
 * bit for bit, so a replay compares exactly). */
static void
put_num(FILE *fp, double v, bool json)
{
    if (!isfinite(v)) {
        fputs(json ? "null" : "nan", fp);
    } else if (v == floor(v) && fabs(v) < 1e15) {
        fprintf(fp, "%.0f", v);
    } else {
        fprintf(fp, "%.17g", v);
    }
}

static void
json_array(FILE *fp, const char *key, const double *v, int n)
{
    fprintf(fp, ", \"%s\": [", key);
    for (int i = 0; i < n; i++) {
        fputs(i ? ", " : "", fp);
        put_num(fp, v[i], true);
    }
    fputc(']', fp);
}

static int
plot_write(const OpArgs *a, const OpResult *res, const char *out)
{
    char name[80];
    op_cli_name(a->op, name, sizeof name);
    bool sixel = strcmp(out, "-") == 0 || rfile_has_suffix(out, ".six")
              || rfile_has_suffix(out, ".sixel");
    if (!sixel && !rfile_has_suffix(out, ".png")) {
        return cli_usage(name, "%s: a plot is written as .png, .six or - (sixel)", out);
    }
    int w = PLOT_W, h = PLOT_H;
    const char *size = op_str(a, "plot-size");
    char extra;
    if (size && sscanf(size, "%dx%d%c", &w, &h, &extra) != 2) {
        return cli_usage(name, "--plot-size '%s' is not WxH", size);
    }
    Err e;
    err_clear(&e);
    Plot p;
    char ylabel[64];
    plot_init(&p);
    p.title = res->title;
    p.xlabel = res->xlabel;
    p.ylog = op_args_find(a, "log") >= 0 && op_flag(a, "log");
    snprintf(ylabel, sizeof ylabel, "%s%s", res->ylabel, p.ylog ? " (log)" : "");
    p.ylabel = ylabel;
    if (p.ylog && bins_style(res->plot_style)) {
        p.ymin = 0.5; /* bins holding one pixel stay visible */
    }
    Pix *pix = NULL;
    int rc = plot_add(&p, res->y2 ? "region 1" : NULL, res->x, res->y, res->n,
                      (PlotStyle)res->plot_style, &e);
    if (!rc && res->y2) {
        rc = plot_add(&p, "region 2", res->x, res->y2, res->n, (PlotStyle)res->plot_style, &e);
    }
    if (!rc) {
        rc = plot_render(&pix, &p, w, h, &e);
    }
    if (!rc) {
        rc = sixel ? out_sixel_write_path(out, pix, 64, &e)
                   : out_png_write(out, pix, cli_cmdline, &e);
    }
    pix_free(pix);
    return rc ? cli_fail(&e) : CLI_OK;
}

static void
emit_json(FILE *fp, const OpArgs *a, const OpResult *res)
{
    fprintf(fp, "{\"op\": \"%s\"", a->op->name);
    for (int i = 0; i < res->n_m; i++) {
        fprintf(fp, ", \"%s\": ", res->m[i].name);
        put_num(fp, res->m[i].value, true);
    }
    fprintf(fp, ", \"seconds\": %.9f%s%s, \"style\": \"%s\", \"xlabel\": ", res->seconds,
            res->json ? ", " : "", res->json ? res->json : "", style_name(res->plot_style));
    text_json_put(fp, res->xlabel);
    fprintf(fp, ", \"ylabel\": ");
    text_json_put(fp, res->ylabel);
    json_array(fp, "x", res->x, res->n + (bins_style(res->plot_style) ? 1 : 0));
    json_array(fp, "y", res->y, res->n);
    if (res->y2) {
        json_array(fp, "y2", res->y2, res->n);
    }
    fprintf(fp, "}\n");
}

/* '#' lines (the summary, the measures, the column names), then one row per
 * point: x y [y2], or bin_lo bin_hi y [y2]. */
static void
emit_text(FILE *fp, const OpResult *res)
{
    for (const char *t = res->text; t && *t;) {
        size_t len = strcspn(t, "\n");
        fprintf(fp, "# %.*s\n", (int)len, t);
        t += len + (t[len] == '\n');
    }
    for (int i = 0; i < res->n_m; i++) {
        fprintf(fp, "# %s: %.6g%s%s\n", res->m[i].name, res->m[i].value,
                res->m[i].unit ? " " : "", res->m[i].unit ? res->m[i].unit : "");
    }
    bool bins = bins_style(res->plot_style);
    fprintf(fp, "# %s y%s (x: %s; y: %s)\n", bins ? "bin_lo bin_hi" : "x", res->y2 ? " y2" : "",
            res->xlabel, res->ylabel);
    for (int i = 0; i < res->n; i++) {
        put_num(fp, res->x[i], false);
        if (bins) {
            fputc(' ', fp);
            put_num(fp, res->x[i + 1], false);
        }
        fputc(' ', fp);
        put_num(fp, res->y[i], false);
        if (res->y2) {
            fputc(' ', fp);
            put_num(fp, res->y2[i], false);
        }
        fputc('\n', fp);
    }
}

int
cli_emit_plot(const OpArgs *a, const OpResult *res)
{
    const char *out = op_str(a, "output");
    if (out) {
        int rc = plot_write(a, res, out);
        if (rc) {
            return rc;
        }
    }
    /* a plot on the terminal (-o -) keeps stdout for itself */
    FILE *fp = out && strcmp(out, "-") == 0 ? stderr : stdout;
    if (op_flag(a, "json")) {
        emit_json(fp, a, res);
    } else if (!out) {
        emit_text(fp, res);
    } else if (res->text) {
        fprintf(fp, "%s\n", res->text);
    }
    return CLI_OK;
}
