/* cli_mesh.c - mesh results on the command line: the mesh to -o/--mesh
 * (.ply .stl), a shaded picture of it to --render (or --surface) OUT.png|-
 * seen from --az --el at --size WxH, and its measures as text or --json.
 *
 * cli_mesh_picture also draws the surface an image result lies on (a curved
 * section with --surface), coloured by res->mesh_rgb. */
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

int
cli_mesh_picture(const char *path, const OpArgs *a, const OpResult *res)
{
    Err e;
    err_clear(&e);
    RastScene sc;
    rast_scene_default(&sc);
    float *rgb = res->mesh_rgb;
    sc.use_vert_rgb = rgb != NULL;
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
    return rc;
}

static void
json(FILE *fp, const OpArgs *a, const OpResult *res)
{
    fprintf(fp, "{\"op\": \"%s\"", a->op->name);
    if (a->n_pos > 0) {
        fprintf(fp, ", \"file\": ");
        text_json_put(fp, a->pos[0]);
    }
    for (int i = 0; i < res->n_m; i++) {
        double v = res->m[i].value;
        fprintf(fp, isfinite(v) ? ", \"%s\": %.17g" : ", \"%s\": null", res->m[i].name, v);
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
    int rc = CLI_OK;
    if (out && meshio_write(out, &res->mesh, &e)) {
        rc = cli_fail(&e);
    }
    if (rc == CLI_OK && pic) {
        rc = cli_mesh_picture(pic, a, res);
    }
    if (rc != CLI_OK) {
        return rc;
    }
    /* the terminal's picture on stdout: the numbers go to stderr */
    FILE *fp = pic && strcmp(pic, "-") == 0 ? stderr : stdout;
    if (op_flag(a, "json")) {
        json(fp, a, res);
    } else {
        fprintf(fp, "%sin %.3f s\n", res->text ? res->text : "", res->seconds);
    }
    return CLI_OK;
}
