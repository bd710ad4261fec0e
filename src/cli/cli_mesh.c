/* cli_mesh.c - mesh results on the command line: the mesh to -o/--mesh
 * (.ply .stl), a shaded picture of it to --render (or --surface) OUT.png|-
 * seen from --az --el at --size WxH, and its measures as text or --json.
 *
 * A mesh result may carry an image too (a curved section with --surface:
 * the image is the section, the mesh its surface in 3-D, res->y its vertex
 * colours, 3 a vertex 0..255); then -o writes the image. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../alg/rast.h"
#include "../io/meshio.h"
#include "cli.h"
#include "cli_op.h"

/* The field's text when a has it (an op without the field gives NULL). */
static const char *
opt(const OpArgs *a, const char *name)
{
    return op_args_find(a, name) >= 0 ? op_str(a, name) : NULL;
}

static int
render(const char *path, const OpArgs *a, const OpResult *res)
{
    Err e;
    err_clear(&e);
    RastScene sc;
    rast_scene_default(&sc);
    float *rgb = NULL;
    size_t n = res->mesh.n_vert;
    if (res->y && res->n == (int)(3 * n)) {
        rgb = malloc(3 * n * sizeof *rgb + 1);
        if (!rgb) {
            fprintf(stderr, "anamica: out of memory\n");
            return CLI_ERROR;
        }
        for (size_t i = 0; i < 3 * n; i++) {
            rgb[i] = (float)res->y[i];
        }
        sc.use_vert_rgb = true;
    }
    RastMesh rm = { &res->mesh, { 230, 200, 170 }, rgb };
    if (rgb) {
        rm.rgb[0] = rm.rgb[1] = rm.rgb[2] = 255;
    }
    sc.meshes = &rm;
    sc.n_meshes = 1;
    sc.view.az = op_num(a, "az");
    sc.view.el = op_num(a, "el");
    const char *size = opt(a, "size");
    if (!size || sscanf(size, "%dx%d", &sc.view.w, &sc.view.h) != 2) {
        sc.view.w = 800; /* the run checked a given size */
        sc.view.h = 600;
    }
    sc.threads = cli_op_threads(a);
    Img *im = NULL;
    int rc = CLI_OK;
    if (rast_render(&im, &sc, NULL, &e)) {
        rc = cli_fail(&e);
    } else {
        rc = cli_img_write(path, im, 0, 255, true);
    }
    img_free(im);
    free(rgb);
    return rc;
}

static void
json(FILE *fp, const OpArgs *a, const OpResult *res, double lo, double hi)
{
    fprintf(fp, "{\"op\": \"%s\"", a->op->name);
    if (a->n_pos > 0) {
        fprintf(fp, ", \"file\": ");
        cli_json_str(fp, a->pos[0]);
    }
    const Img *im = res->img;
    if (im) {
        fprintf(fp, ", \"width\": %d, \"height\": %d, \"spacing\": [%.9g, %.9g], "
                "\"window\": [%.9g, %.9g]", im->w, im->h, im->spacing[0], im->spacing[1], lo,
                hi);
    }
    for (int i = 0; i < res->n_m; i++) {
        double v = res->m[i].value;
        fprintf(fp, isfinite(v) ? ", \"%s\": %.9g" : ", \"%s\": null", res->m[i].name, v);
    }
    int repeat = op_args_find(a, "repeat") >= 0 ? (int)op_int(a, "repeat") : 1;
    fprintf(fp, ", \"threads\": %d, \"repeat\": %d, \"seconds\": %.9f%s%s}\n",
            cli_op_threads(a), repeat, res->seconds, res->json ? ", " : "",
            res->json ? res->json : "");
}

int
cli_emit_mesh(const OpArgs *a, const OpResult *res)
{
    Err e;
    err_clear(&e);
    const char *out = opt(a, "output"), *pic = opt(a, "render");
    pic = pic ? pic : opt(a, "surface");
    double lo = 0, hi = 0;
    int rc = CLI_OK;
    if (res->img) {
        int n;
        const double *w = op_vec(a, "window", &n);
        if (w && op_given(a, "window")) {
            lo = w[0];
            hi = w[1];
        } else {
            lo = res->window[0];
            hi = res->window[1];
        }
        if (out) {
            rc = cli_img_write(out, res->img, lo, hi, !op_flag(a, "no-labels"));
        }
    } else if (out && meshio_write(out, &res->mesh, &e)) {
        rc = cli_fail(&e);
    }
    if (rc == CLI_OK && pic) {
        rc = render(pic, a, res);
    }
    if (rc != CLI_OK) {
        return rc;
    }
    /* the terminal's picture on stdout: the numbers go to stderr */
    bool term = (pic && strcmp(pic, "-") == 0) || (res->img && out && strcmp(out, "-") == 0);
    FILE *fp = term ? stderr : stdout;
    if (op_flag(a, "json")) {
        json(fp, a, res, lo, hi);
    } else if (!res->img) {
        fprintf(fp, "%sin %.3f s\n", res->text ? res->text : "", res->seconds);
    }
    return CLI_OK;
}
