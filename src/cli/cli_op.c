/* cli_op.c - the one command-line driver of every operation in the table. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../alg/pctl.h"
#include "../core/par.h"
#include "../core/alloc.h"
#include "../io/rfile.h"
#include "cli.h"
#include "cli_op.h"
#include "../ops/op_groups.h"

static double
now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

static int
cmp_dbl(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int
cli_op_threads(const OpArgs *a)
{
    /* --threads as given (its field caps it at 64), else the online cores, at most 64 */
    return par_threads(op_given(a, "threads") ? (int)op_int(a, "threads") : 0, 64);
}

static void
fill_input(const OpArgs *a, CliInput *ci)
{
    memset(ci, 0, sizeof *ci);
    ci->frame = op_str(a, "frame");
    ci->raw = op_given(a, "raw") ? op_str(a, "raw") : NULL;
    ci->type = op_str(a, "type");
    ci->endian = op_given(a, "endian") ? op_str(a, "endian") : NULL;
    /* section's --spacing is its pixel size, not the raw input's voxel size */
    int k = op_args_find(a, "spacing");
    ci->spacing = k >= 0 && op_field_shared(a->f[k]) ? op_str(a, "spacing") : NULL;
    ci->skip = op_str(a, "skip");
    ci->slice_mm = op_str(a, "slice-spacing");
}

void
cli_op_in_free(OpIn *in)
{
    img_free((Img *)in->img);
    vol_unref(in->vol);
    for (int i = 0; i < in->n_imgs; i++) {
        img_free((Img *)in->imgs[i]);
    }
    for (int i = 0; i < in->n_files; i++) {
        alloc_free(in->files[i].data);
    }
    memset(in, 0, sizeof *in);
}

/* The files of the OPF_INFILE fields given (gzip allowed). */
static int
load_files(const OpArgs *a, OpIn *in)
{
    for (int i = 0; i < a->n; i++) {
        const OpField *f = a->f[i];
        const char *path = a->val[i].has ? a->val[i].text : NULL;
        if (!(f->flags & OPF_INFILE) || !path || in->n_files >= OP_MAX_INFILES) {
            continue;
        }
        Err e;
        err_clear(&e);
        OpInFile *fl = &in->files[in->n_files];
        if (rfile_slurp(path, OP_INFILE_MAX, &fl->data, &fl->len, &e)) {
            return cli_fail(&e);
        }
        fl->field = f->name;
        fl->path = path;
        in->n_files++;
    }
    return CLI_OK;
}

static int load_input(const OpArgs *a, OpIn *in);

int
cli_op_load(const OpArgs *a, OpIn *in)
{
    int rc = load_input(a, in);
    rc = rc ? rc : load_files(a, in);
    if (rc) {
        cli_op_in_free(in);
    }
    return rc;
}

static int
load_input(const OpArgs *a, OpIn *in)
{
    memset(in, 0, sizeof *in);
    in->threads = cli_op_threads(a);
    const Op *op = a->op;
    CliImgIn ii;
    memset(&ii, 0, sizeof ii);
    fill_input(a, &ii.in);
    if (op->in == OPI_IMAGES) {
        /* NAME=FILE arguments: each its own image, read with the same options */
        for (int i = 0; i < a->n_pos && in->n_imgs < 16; i++) {
            /* NAME=FILE with NAME an identifier: not an expression ("b = a + c") */
            char *eq = strchr(a->pos[i], '=');
            size_t nl = strspn(a->pos[i], "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_"
                                          "0123456789");
            if (!eq || nl == 0 || a->pos[i] + nl != eq) {
                continue;
            }
            ii.in.paths[0] = eq + 1;
            ii.in.n_paths = 1;
            ii.axis = op_str(a, "axis");
            ii.index = op_str(a, "index");
            ii.neurological = op_flag(a, "neurological");
            Img *im;
            int rc = cli_img_load(&ii, &im);
            if (rc) {
                cli_op_in_free(in);
                return rc;
            }
            in->names[in->n_imgs] = a->pos[i];
            in->imgs[in->n_imgs++] = im;
        }
        return CLI_OK;
    }
    if (op->in == OPI_NONE) {
        return CLI_OK;
    }
    for (int i = 0; i < a->n_pos && ii.in.n_paths < 1024; i++) {
        ii.in.paths[ii.in.n_paths++] = a->pos[i];
    }
    if (op->in == OPI_VOLUME) {
        return cli_input_load(&ii.in, &in->vol);
    }
    ii.axis = op_str(a, "axis");
    ii.index = op_str(a, "index");
    ii.neurological = op_flag(a, "neurological");
    /* OP_IN2: IN1 [IN2] are two images, not a stack; the second (or IN1's
     * slice at --index2) goes to imgs[0] */
    bool two = (op->flags & OP_IN2) && (a->n_pos == 2 || op_given(a, "index2"));
    if (two) {
        ii.in.n_paths = 1;
    }
    Img *im;
    int rc = cli_img_load(&ii, &im);
    in->img = im;
    if (!rc && two) {
        ii.in.paths[0] = a->pos[a->n_pos - 1];
        ii.index = op_given(a, "index2") ? op_str(a, "index2") : ii.index;
        if ((rc = cli_img_load(&ii, &im))) {
            cli_op_in_free(in);
            return rc;
        }
        in->names[0] = a->pos[a->n_pos - 1];
        in->imgs[in->n_imgs++] = im;
    }
    return rc;
}

static void
json_measures(FILE *fp, const OpResult *res, bool comma)
{
    for (int i = 0; i < res->n_m; i++) {
        double v = res->m[i].value;
        if (isfinite(v)) {
            fprintf(fp, "%s\"%s\": %.17g", comma || i ? ", " : "", res->m[i].name, v);
        } else {
            fprintf(fp, "%s\"%s\": null", comma || i ? ", " : "", res->m[i].name);
        }
    }
}

static int
emit_image(const OpArgs *a, const OpResult *res, int repeat, int threads)
{
    const Img *im = res->img;
    double lo = 0, hi = 0;
    Err e;
    err_clear(&e);
    int n;
    const double *w = op_vec(a, "window", &n);
    /* --window is a display window of values: a colour picture (render,
     * cutout) is shown as the run made it, whatever --window meant to it */
    if (w && n == 2 && op_given(a, "window") && im->nc == 1) {
        lo = w[0];
        hi = w[1];
    } else if (res->window[1] > res->window[0]) {
        lo = res->window[0];
        hi = res->window[1];
    } else {
        if (pctl_img(im, 0.5, 99.5, &lo, &hi, &e)) {
            return cli_fail(&e);
        }
        if (!(hi > lo)) {
            hi = (isfinite(lo) ? lo : (lo = 0)) + 1.0; /* a constant result */
        }
    }
    const char *out = op_str(a, "output");
    int rc = out ? cli_img_write(out, im, lo, hi, !op_flag(a, "no-labels")) : CLI_OK;
    rc = rc ? rc : cli_emit_depth(a, res);
    /* the surface the image lies on (section --curve --surface OUT) */
    const char *surf = op_args_find(a, "surface") >= 0 ? op_str(a, "surface") : NULL;
    if (!rc && surf && res->mesh.n_tri > 0) {
        rc = cli_mesh_picture(surf, a, res);
    }
    if (rc) {
        return rc;
    }
    if (op_flag(a, "json")) {
        double mn, mx;
        img_range(im, &mn, &mx);
        /* a picture on the terminal: the numbers go to stderr */
        bool term = (out && strcmp(out, "-") == 0) || (surf && strcmp(surf, "-") == 0);
        FILE *fp = term ? stderr : stdout;
        fprintf(fp, "{\"op\": \"%s\", \"width\": %d, \"height\": %d, \"spacing\": [%.9g, %.9g], "
                "\"min\": %.9g, \"max\": %.9g, \"window\": [%.9g, %.9g], \"threads\": %d, "
                "\"repeat\": %d, \"seconds\": %.9f", res->title[0] ? res->title : a->op->name,
                im->w, im->h, im->spacing[0], im->spacing[1], isfinite(mn) ? mn : 0,
                isfinite(mx) ? mx : 0, lo, hi, threads, repeat, res->seconds);
        json_measures(fp, res, true);
        fprintf(fp, "%s%s}\n", res->json ? ", " : "", res->json ? res->json : "");
    }
    return CLI_OK;
}

int
cli_op_emit(const OpArgs *a, const OpResult *res, int repeat, int threads)
{
    Err e;
    err_clear(&e);
    const char *out = op_str(a, "output");
    switch (res->kind) {
    case OPR_IMAGE:
        return emit_image(a, res, repeat, threads);
    case OPR_VOLUME:
        if (out && vio_write(out, res->vol, &e)) {
            return cli_fail(&e);
        }
        break;
    case OPR_MESH:
        return cli_emit_mesh(a, res);
    case OPR_PLOT:
        return cli_emit_plot(a, res);
    case OPR_FRAMES:
        return cli_emit_frames(a, res);
    default:
        break;
    }
    return cli_emit_measures(a, res);
}

int
cli_emit_measures(const OpArgs *a, const OpResult *res)
{
    if (op_flag(a, "json")) {
        printf("{\"op\": \"%s\"", a->op->name);
        json_measures(stdout, res, true);
        printf(", \"seconds\": %.9f%s%s}\n", res->seconds, res->json ? ", " : "",
               res->json ? res->json : "");
    } else {
        if (res->text) {
            fputs(res->text, stdout);
        }
        for (int i = 0; i < res->n_m; i++) {
            printf("%s: %.6g%s%s\n", res->m[i].name, res->m[i].value, res->m[i].unit ? " " : "",
                   res->m[i].unit ? res->m[i].unit : "");
        }
    }
    return CLI_OK;
}

int
cli_op_main(const Op *op, int argc, char **argv)
{
    char name[80];
    op_cli_name(op, name, sizeof name);
    OpArgs a;
    bool help;
    Err e;
    err_clear(&e);
    if (op_parse(&a, op, argc, argv, &help, &e)) {
        op_args_free(&a);
        return e.code == ERR_USAGE ? cli_usage(name, "%s", e.msg) : cli_fail(&e);
    }
    if (help) {
        op_help(stdout, op);
        op_args_free(&a);
        return CLI_OK;
    }
    if ((op->flags & OP_POS_OUT) && !op_has(&a, "output")) {
        op_args_free(&a);
        return cli_usage(name, "give an input and an output file");
    }
    if ((op->flags & OP_OUT_REQ) && !op_has(&a, "output") && !op_flag(&a, "json")) {
        op_args_free(&a);
        return cli_usage(name, "no output given (-o OUT.png, -o - for the terminal, or --json)");
    }
    OpIn in;
    int rc = cli_frames_check(&a);
    if (rc) {
        op_args_free(&a);
        return rc;
    }
    rc = cli_op_load(&a, &in);
    if (rc) {
        op_args_free(&a);
        return rc;
    }
    int repeat = op_has(&a, "repeat") ? (int)op_int(&a, "repeat") : 1;
    double *t = calloc((size_t)repeat, sizeof *t);
    OpResult res;
    op_result_init(&res);
    if (!t) {
        rc = CLI_ERROR;
        fprintf(stderr, "anamica: out of memory\n");
    }
    for (int r = 0; t && r < repeat; r++) {
        op_result_free(&res);
        double t0 = now();
        if (op->run(&res, &a, &in, NULL, &e)) {
            rc = cli_fail(&e);
            break;
        }
        t[r] = now() - t0;
    }
    if (rc == CLI_OK) {
        qsort(t, (size_t)repeat, sizeof *t, cmp_dbl);
        res.seconds = t[repeat / 2];
        rc = cli_op_emit(&a, &res, repeat, in.threads);
    }
    free(t);
    op_result_free(&res);
    cli_op_in_free(&in);
    op_args_free(&a);
    return rc;
}
