/* cmd_measure.c - `anamica measure area|volume|voxels|distance|angle ...`.
 *
 * The contours file of `measure volume` (doc/volumetrics.md):
 *   { "axis": "z",
 *     "contours": [ { "slice": 40, "points": [[x, y], [x, y], ...] }, ... ] }
 * "axis" (optional, default "z") is the voxel axis the slices are taken
 * along ("x", "y" or "z", i.e. index i, j or k); "slice" is the index along
 * it, and the points are voxel indices along the two other axes in order
 * (axis z: i, j; axis y: i, k; axis x: j, k), fractions allowed.  Other keys
 * are ignored.  Limits: MEAS_CLI_MAX_FILE bytes, MEAS_MAX_CONTOURS contours,
 * BSPLINE_MAX_POINTS points per contour, MEAS_CLI_MAX_POINTS in all, values
 * nested at most MEAS_CLI_MAX_DEPTH deep.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../alg/meas.h"
#include "../alg/meshm.h"
#include "../alg/rast.h"
#include "../alg/roi.h"
#include "../core/alloc.h"
#include "../io/meshio.h"
#include "../io/rfile.h"
#include "cli.h"

#define MEAS_CLI_MAX_FILE (64u << 20)
#define MEAS_CLI_MAX_POINTS 4000000
#define MEAS_CLI_MAX_DEPTH 32

/* ---- the contours reader ------------------------------------------------ */

typedef struct Js {
    const char *start, *p, *end, *path;
    Err *e;
} Js;

typedef struct Contours {
    int axis;
    int n;
    MeasContour *c;     /* n (xy set once parsing is done) */
    size_t *off;        /* n: offset of each contour's points in pts */
    double *pts;
    size_t n_pts, cap_pts;
} Contours;

static int
js_fail(Js *j, const char *what)
{
    int line = 1;
    for (const char *q = j->start; q < j->p && q < j->end; q++) {
        line += *q == '\n';
    }
    return err_set(j->e, ERR_FORMAT, "%s: line %d: %s", j->path, line, what);
}

static void
js_ws(Js *j)
{
    while (j->p < j->end && (*j->p == ' ' || *j->p == '\t' || *j->p == '\n' || *j->p == '\r')) {
        j->p++;
    }
}

static bool
js_peek(Js *j, char c)
{
    js_ws(j);
    return j->p < j->end && *j->p == c;
}

static int
js_expect(Js *j, char c, const char *what)
{
    if (!js_peek(j, c)) {
        return js_fail(j, what);
    }
    j->p++;
    return ERR_OK;
}

/* A string; its first cap-1 bytes (no escapes decoded) into buf. */
static int
js_string(Js *j, char *buf, size_t cap)
{
    if (js_expect(j, '"', "expected a string")) {
        return ERR_FORMAT;
    }
    size_t k = 0;
    while (j->p < j->end && *j->p != '"') {
        if ((unsigned char)*j->p < 0x20) {
            return js_fail(j, "control character inside a string");
        }
        if (*j->p == '\\') {
            j->p++;
            if (j->p >= j->end) {
                break;
            }
        }
        if (k + 1 < cap) {
            buf[k++] = *j->p;
        }
        j->p++;
    }
    if (j->p >= j->end) {
        return js_fail(j, "the file ends inside a string");
    }
    j->p++;
    if (cap) {
        buf[k] = 0;
    }
    return ERR_OK;
}

static int
js_number(Js *j, double *v)
{
    js_ws(j);
    if (j->p >= j->end || !(*j->p == '-' || (*j->p >= '0' && *j->p <= '9'))) {
        return js_fail(j, "expected a number");
    }
    char tmp[64];
    size_t k = 0;
    while (j->p + k < j->end && k < sizeof tmp - 1 && strchr("+-.eE0123456789", j->p[k])) {
        tmp[k] = j->p[k];
        k++;
    }
    tmp[k] = 0;
    char *endp;
    *v = strtod(tmp, &endp);
    if (endp != tmp + k || !isfinite(*v)) {
        return js_fail(j, "malformed number");
    }
    j->p += k;
    return ERR_OK;
}

static int
js_skip(Js *j, int depth)
{
    if (depth > MEAS_CLI_MAX_DEPTH) {
        return js_fail(j, "values nested too deep");
    }
    js_ws(j);
    if (j->p >= j->end) {
        return js_fail(j, "the file ends where a value should be");
    }
    char c = *j->p;
    if (c == '"') {
        return js_string(j, NULL, 0);
    }
    if (c == '{' || c == '[') {
        char close = c == '{' ? '}' : ']';
        j->p++;
        if (js_peek(j, close)) {
            j->p++;
            return ERR_OK;
        }
        for (;;) {
            if (c == '{' && (js_string(j, NULL, 0) || js_expect(j, ':', "expected ':'"))) {
                return ERR_FORMAT;
            }
            if (js_skip(j, depth + 1)) {
                return ERR_FORMAT;
            }
            if (js_peek(j, ',')) {
                j->p++;
                continue;
            }
            return js_expect(j, close, c == '{' ? "expected ',' or '}'" : "expected ',' or ']'");
        }
    }
    static const char *const words[] = { "true", "false", "null" };
    for (int w = 0; w < 3; w++) {
        size_t L = strlen(words[w]);
        if ((size_t)(j->end - j->p) >= L && memcmp(j->p, words[w], L) == 0) {
            j->p += L;
            return ERR_OK;
        }
    }
    double v;
    return js_number(j, &v);
}

static int
ct_push(Contours *ct, Js *j, double x, double y)
{
    if (ct->n_pts >= MEAS_CLI_MAX_POINTS) {
        return js_fail(j, "more than 4000000 points in all");
    }
    if (ct->n_pts == ct->cap_pts) {
        size_t cap = ct->cap_pts ? 2 * ct->cap_pts : 1024;
        double *np = alloc_array(cap, 2 * sizeof *np, "contour points", j->e);
        if (!np) {
            return ERR_NOMEM;
        }
        if (ct->n_pts) {
            memcpy(np, ct->pts, ct->n_pts * 2 * sizeof *np);
        }
        alloc_free(ct->pts);
        ct->pts = np;
        ct->cap_pts = cap;
    }
    ct->pts[2 * ct->n_pts] = x;
    ct->pts[2 * ct->n_pts + 1] = y;
    ct->n_pts++;
    return ERR_OK;
}

static int
ct_contour(Contours *ct, Js *j)
{
    if (ct->n >= MEAS_MAX_CONTOURS) {
        return js_fail(j, "more than 4096 contours");
    }
    MeasContour *c = &ct->c[ct->n];
    bool have_slice = false, have_pts = false;
    ct->off[ct->n] = ct->n_pts;
    c->n = 0;
    if (js_expect(j, '{', "a contour must be an object {\"slice\": K, \"points\": [...]}")) {
        return ERR_FORMAT;
    }
    if (js_peek(j, '}')) {
        return js_fail(j, "a contour needs \"slice\" and \"points\"");
    }
    for (;;) {
        char key[32];
        if (js_string(j, key, sizeof key) || js_expect(j, ':', "expected ':'")) {
            return ERR_FORMAT;
        }
        if (strcmp(key, "slice") == 0) {
            double v;
            if (js_number(j, &v)) {
                return ERR_FORMAT;
            }
            if (v != floor(v) || fabs(v) > VOL_DIM_MAX) {
                return js_fail(j, "\"slice\" must be a whole slice index");
            }
            c->slice = (int)v;
            have_slice = true;
        } else if (strcmp(key, "points") == 0) {
            if (have_pts) {
                return js_fail(j, "\"points\" given twice");
            }
            have_pts = true;
            if (js_expect(j, '[', "\"points\" must be a list of [x, y] pairs")) {
                return ERR_FORMAT;
            }
            while (!js_peek(j, ']')) {
                double x, y;
                if (js_expect(j, '[', "expected a point [x, y]") || js_number(j, &x)
                    || js_expect(j, ',', "a point is [x, y]") || js_number(j, &y)
                    || js_expect(j, ']', "a point is [x, y] (two numbers)")) {
                    return ERR_FORMAT;
                }
                if (c->n >= BSPLINE_MAX_POINTS) {
                    return js_fail(j, "more than 65536 points in one contour");
                }
                if (ct_push(ct, j, x, y)) {
                    return j->e ? j->e->code : ERR_NOMEM;
                }
                c->n++;
                if (!js_peek(j, ',')) {
                    break;
                }
                j->p++;
            }
            if (js_expect(j, ']', "expected ',' or ']' after a point")) {
                return ERR_FORMAT;
            }
        } else if (js_skip(j, 2)) {
            return ERR_FORMAT;
        }
        if (js_peek(j, ',')) {
            j->p++;
            continue;
        }
        if (js_expect(j, '}', "expected ',' or '}' in a contour")) {
            return ERR_FORMAT;
        }
        break;
    }
    if (!have_slice || !have_pts) {
        return js_fail(j, have_slice ? "a contour has no \"points\""
                                     : "a contour has no \"slice\"");
    }
    ct->n++;
    return ERR_OK;
}

static void
ct_free(Contours *ct)
{
    alloc_free(ct->c);
    alloc_free(ct->off);
    alloc_free(ct->pts);
    memset(ct, 0, sizeof *ct);
}

static int
ct_read(Contours *ct, const char *path, Err *e)
{
    memset(ct, 0, sizeof *ct);
    ct->axis = 2;
    char *buf;
    size_t len;
    int rc = rfile_slurp(path, MEAS_CLI_MAX_FILE, &buf, &len, e);
    if (rc) {
        return rc;
    }
    Js j = { buf, buf, buf + len, path, e };
    ct->c = alloc_zero(MEAS_MAX_CONTOURS, sizeof *ct->c, "contours", e);
    ct->off = alloc_zero(MEAS_MAX_CONTOURS, sizeof *ct->off, "contours", e);
    bool have = false;
    if (!ct->c || !ct->off) {
        rc = ERR_NOMEM;
        goto done;
    }
    if ((rc = js_expect(&j, '{', "the contours file must be a JSON object"))) {
        goto done;
    }
    while (!js_peek(&j, '}')) {
        char key[32];
        if ((rc = js_string(&j, key, sizeof key)) || (rc = js_expect(&j, ':', "expected ':'"))) {
            goto done;
        }
        if (strcmp(key, "axis") == 0) {
            char ax[8];
            if ((rc = js_string(&j, ax, sizeof ax))) {
                goto done;
            }
            if (strlen(ax) != 1 || !strchr("xyz", ax[0])) {
                rc = js_fail(&j, "\"axis\" must be \"x\", \"y\" or \"z\"");
                goto done;
            }
            ct->axis = ax[0] - 'x';
        } else if (strcmp(key, "contours") == 0) {
            if (have) {
                rc = js_fail(&j, "\"contours\" given twice");
                goto done;
            }
            have = true;
            if ((rc = js_expect(&j, '[', "\"contours\" must be a list"))) {
                goto done;
            }
            while (!js_peek(&j, ']')) {
                if ((rc = ct_contour(ct, &j))) {
                    goto done;
                }
                if (!js_peek(&j, ',')) {
                    break;
                }
                j.p++;
            }
            if ((rc = js_expect(&j, ']', "expected ',' or ']' after a contour"))) {
                goto done;
            }
        } else if ((rc = js_skip(&j, 1))) {
            goto done;
        }
        if (!js_peek(&j, ',')) {
            break;
        }
        j.p++;
    }
    if ((rc = js_expect(&j, '}', "expected ',' or '}'"))) {
        goto done;
    }
    js_ws(&j);
    if (j.p != j.end) {
        rc = js_fail(&j, "text after the closing '}'");
        goto done;
    }
    if (!have || ct->n == 0) {
        rc = err_set(e, ERR_FORMAT, "%s: no contours (give \"contours\": [{\"slice\": K, "
                     "\"points\": [[x, y], ...]}, ...])", path);
        goto done;
    }
    for (int i = 0; i < ct->n; i++) {
        ct->c[i].xy = ct->pts + 2 * ct->off[i];
    }
done:
    alloc_free(buf);
    if (rc) {
        ct_free(ct);
    }
    return rc;
}

/* ---- helpers -------------------------------------------------------------- */

static bool
parse3(const char *s, double v[3])
{
    if (!s) {
        return false;
    }
    char *end;
    const char *p = s;
    for (int i = 0; i < 3; i++) {
        v[i] = strtod(p, &end);
        if (end == p || !isfinite(v[i])) {
            return false;
        }
        p = end;
        while (*p == ' ') {
            p++;
        }
        if (i < 2) {
            if (*p != ',') {
                return false;
            }
            p++;
        }
    }
    return *p == 0;
}

static void
json_vec(FILE *fp, const double v[3])
{
    fprintf(fp, "[%.6g, %.6g, %.6g]", v[0], v[1], v[2]);
}

/* Axes of the slice plane for a stack along `axis`: (a, b) = the in-plane
 * index axes in order. */
static void
plane_axes(int axis, int *a, int *b)
{
    *a = axis == 0 ? 1 : 0;
    *b = axis == 2 ? 1 : 2;
}

typedef struct MapCtx {
    const Vol *v;
    int axis, a, b;
} MapCtx;

static void
map_ras(void *ctx, double x, double y, double z, float out[3])
{
    const MapCtx *m = ctx;
    double ijk[3], ras[3];
    ijk[m->a] = x;
    ijk[m->b] = y;
    ijk[m->axis] = z;
    vol_index_to_ras(m->v, ijk, ras);
    out[0] = (float)ras[0];
    out[1] = (float)ras[1];
    out[2] = (float)ras[2];
}

static int
loft_render(const char *path, const Mesh *m, double az, double el)
{
    Err e;
    err_clear(&e);
    RastScene sc;
    rast_scene_default(&sc);
    RastMesh rm = { m, { 230, 200, 170 }, NULL };
    sc.meshes = &rm;
    sc.n_meshes = 1;
    sc.view.az = az;
    sc.view.el = el;
    sc.view.w = 640;
    sc.view.h = 480;
    Img *im = NULL;
    if (rast_render(&im, &sc, NULL, &e)) {
        return cli_fail(&e);
    }
    int rc = cli_img_write(path, im, 0, 255, true);
    img_free(im);
    return rc;
}

static void
measure_help(void)
{
    printf("usage: anamica measure area IN --bspline 'X,Y;X,Y;...' [--json]\n"
           "       anamica measure volume FILE --contours CONTOURS.json [--gap MM]\n"
           "                      [--threshold LO:HI] [--mesh OUT.ply] [--json]\n"
           "                      [--render OUT.png|- [--az A] [--el E]]\n"
           "       anamica measure voxels FILE --threshold LO:HI [--json]\n"
           "       anamica measure distance FILE --from X,Y,Z --to X,Y,Z [--ras] [--json]\n"
           "       anamica measure angle FILE --at X,Y,Z --a X,Y,Z --b X,Y,Z [--ras] [--json]\n\n"
           "Volumetrics (formulas and accuracy: doc/volumetrics.md).\n"
           "  area      the area inside the closed cubic B-spline through the points\n"
           "            (pixels of IN as displayed, as for `anamica roi`), integrated\n"
           "            exactly by Green's formula, in mm^2 from the pixel spacing; also\n"
           "            the pixel count of the ROI mask.  A curve that crosses itself is\n"
           "            an error.\n"
           "  volume    B-spline contours on consecutive slices (the JSON file below):\n"
           "            V = d sum (A_i + A_i+1)/2 + T/2 (A_first + A_last), with d the\n"
           "            slice spacing of FILE along the axis and T = d - gap the slice\n"
           "            thickness.  --mesh writes the lofted closed surface (.ply/.stl,\n"
           "            patient mm); --threshold also counts the voxels inside the\n"
           "            contours with LO <= value <= HI; --render draws the lofted\n"
           "            surface (view angles as in `anamica iso`).\n"
           "  voxels    the volume of all voxels with LO <= value <= HI.\n"
           "  distance  in mm between two voxel positions (indices i,j,k, fractions\n"
           "            allowed; with --ras, patient RAS mm).\n"
           "  angle     at --at between the rays to --a and --b, in degrees.\n\n"
           "Contours file: {\"axis\": \"z\", \"contours\": [{\"slice\": K, \"points\": [[x, y],\n"
           "  ...]}, ...]}: axis x, y or z (default z) is the voxel axis the slices run\n"
           "  along; points are voxel indices along the other two axes in order (z: i, j;\n"
           "  y: i, k; x: j, k).  One contour per slice, no slice missing.\n\n"
           "  --json   print the results as one JSON object\n\n%s", cli_img_help);
}

/* ---- subcommands ------------------------------------------------------------ */

static int
measure_area(int argc, char **argv)
{
    CliImgIn in;
    memset(&in, 0, sizeof in);
    const char *spec = NULL, *v;
    bool json = false;
    for (int i = 2; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            measure_help();
            return CLI_OK;
        } else if (cli_opt(argv, argc, &i, "--bspline", &v)) {
            spec = v ? v : "";
        } else if (cli_flag(argv, &i, "--json")) {
            json = true;
        } else if (cli_img_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("measure", "unknown option '%s'", argv[i]);
        } else if (in.in.n_paths < 1) {
            in.in.paths[in.in.n_paths++] = argv[i];
        } else {
            return cli_usage("measure", "measure area takes one IN ('%s' too)", argv[i]);
        }
    }
    if (in.in.n_paths == 0 || !spec) {
        return cli_usage("measure", "measure area needs IN and --bspline 'X,Y;X,Y;...'");
    }
    Err e;
    err_clear(&e);
    Roi *pts = NULL, *roi = NULL;
    Img *im = NULL;
    int rc = roi_parse(&pts, ROI_POLY, spec, &e);
    if (rc) {
        err_wrap(&e, "measure area: --bspline");
        return rc == ERR_USAGE ? cli_usage("measure", "%s", e.msg) : cli_fail(&e);
    }
    if ((rc = cli_img_load(&in, &im)) != CLI_OK) {
        goto done;
    }
    bool known = im->spacing[0] > 0 && im->spacing[1] > 0;
    double sx = known ? im->spacing[0] : 1.0, sy = known ? im->spacing[1] : 1.0;
    double px2, mm2;
    if (meas_area(&px2, &mm2, pts->poly, pts->n_poly, sx, sy, &e)) {
        err_wrap(&e, "measure area");
        rc = cli_fail(&e);
        goto done;
    }
    uint8_t *mask = NULL;
    size_t count = 0;
    if (roi_new(&roi, ROI_BSPLINE, pts->poly, pts->n_poly, &e)
        || roi_mask(&mask, &count, roi, im->w, im->h, &e)) {
        err_wrap(&e, "measure area");
        rc = cli_fail(&e);
        goto done;
    }
    alloc_free(mask);
    if (json) {
        printf("{\"points\": %d, \"area_px2\": %.10g, ", pts->n_poly, px2);
        if (known) {
            printf("\"area_mm2\": %.10g, \"spacing_mm\": [%.6g, %.6g], ", mm2, sx, sy);
        } else {
            printf("\"area_mm2\": null, \"spacing_mm\": null, ");
        }
        printf("\"mask_pixels\": %zu, \"mask_mm2\": ", count);
        if (known) {
            printf("%.10g}\n", (double)count * sx * sy);
        } else {
            printf("null}\n");
        }
    } else if (known) {
        printf("area %.6g mm2 (%.6g px2 at %g x %g mm; the ROI mask holds %zu pixels = "
               "%.6g mm2)\n", mm2, px2, sx, sy, count, (double)count * sx * sy);
    } else {
        printf("area %.6g px2 (pixel spacing unknown; the ROI mask holds %zu pixels)\n", px2,
               count);
    }
    rc = CLI_OK;
done:
    roi_free(pts);
    roi_free(roi);
    img_free(im);
    return rc;
}

/* Voxels inside the contours (pixel centres inside each slice's spline)
 * with lo <= value <= hi. */
static int
contour_voxels(size_t *inside, size_t *in_range, Vol *vol, const Contours *ct, double lo,
               double hi, Err *e)
{
    int a, b;
    plane_axes(ct->axis, &a, &b);
    const float *f = vol_values(vol, e);
    if (!f) {
        return e->code;
    }
    int w = (int)vol->dim[a], h = (int)vol->dim[b];
    *inside = *in_range = 0;
    for (int i = 0; i < ct->n; i++) {
        const MeasContour *c = &ct->c[i];
        if (c->slice < 0 || (size_t)c->slice >= vol->dim[ct->axis]) {
            return err_set(e, ERR_RANGE, "slice %d is outside the volume (0..%zu along %c)",
                           c->slice, vol->dim[ct->axis] - 1, 'x' + ct->axis);
        }
        Roi *r;
        uint8_t *mask;
        size_t cnt;
        if (roi_new(&r, ROI_BSPLINE, c->xy, c->n, e)) {
            return err_wrap(e, "slice %d", c->slice);
        }
        int rc = roi_mask(&mask, &cnt, r, w, h, e);
        roi_free(r);
        if (rc) {
            return rc;
        }
        for (int y = 0; y < h; y++) {
            for (int x = 0; x < w; x++) {
                if (!mask[(size_t)y * w + x]) {
                    continue;
                }
                size_t ijk[3];
                ijk[a] = (size_t)x;
                ijk[b] = (size_t)y;
                ijk[ct->axis] = (size_t)c->slice;
                float val = f[vol_index(vol, ijk[0], ijk[1], ijk[2])];
                (*inside)++;
                *in_range += val >= lo && val <= hi;
            }
        }
        alloc_free(mask);
    }
    return ERR_OK;
}

static int
measure_volume(int argc, char **argv, bool voxels_only)
{
    CliInput in;
    memset(&in, 0, sizeof in);
    const char *cpath = NULL, *gap_s = NULL, *mesh_out = NULL, *thr_s = NULL, *v;
    const char *render = NULL, *az_s = NULL, *el_s = NULL;
    bool json = false;
    const char *sub = voxels_only ? "voxels" : "volume";
    for (int i = 2; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            measure_help();
            return CLI_OK;
        } else if (!voxels_only && cli_opt(argv, argc, &i, "--contours", &v)) {
            cpath = v ? v : "";
        } else if (!voxels_only && cli_opt(argv, argc, &i, "--gap", &v)) {
            gap_s = v ? v : "";
        } else if (!voxels_only && cli_opt(argv, argc, &i, "--mesh", &v)) {
            mesh_out = v ? v : "";
        } else if (!voxels_only && cli_opt(argv, argc, &i, "--render", &v)) {
            render = v ? v : "";
        } else if (!voxels_only && cli_opt(argv, argc, &i, "--az", &v)) {
            az_s = v ? v : "";
        } else if (!voxels_only && cli_opt(argv, argc, &i, "--el", &v)) {
            el_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--threshold", &v)) {
            thr_s = v ? v : "";
        } else if (cli_flag(argv, &i, "--json")) {
            json = true;
        } else if (cli_input_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("measure", "unknown option '%s'", argv[i]);
        } else if (in.n_paths < (int)(sizeof in.paths / sizeof in.paths[0])) {
            in.paths[in.n_paths++] = argv[i];
        }
    }
    if (in.n_paths == 0) {
        return cli_usage("measure", "measure %s needs FILE", sub);
    }
    if (!voxels_only && !cpath) {
        return cli_usage("measure", "measure volume needs --contours CONTOURS.json");
    }
    if (voxels_only && !thr_s) {
        return cli_usage("measure", "measure voxels needs --threshold LO:HI");
    }
    double gap = 0.0, lo = 0, hi = 0;
    if (gap_s && (!cli_parse_double(gap_s, &gap) || !(gap >= 0))) {
        return cli_usage("measure", "--gap '%s' is not a number of mm >= 0", gap_s);
    }
    if (thr_s && !cli_parse_range(thr_s, &lo, &hi)) {
        return cli_usage("measure", "--threshold '%s' is not LO:HI with LO < HI", thr_s);
    }
    double az = 0, el = 0;
    if ((az_s && !cli_parse_double(az_s, &az)) || (el_s && !cli_parse_double(el_s, &el))) {
        return cli_usage("measure", "--az and --el take degrees");
    }
    if (mesh_out && !rfile_has_suffix(mesh_out, ".ply") && !rfile_has_suffix(mesh_out, ".stl")) {
        return cli_usage("measure", "--mesh '%s': give a .ply or .stl name", mesh_out);
    }
    Err e;
    err_clear(&e);
    Contours ct;
    memset(&ct, 0, sizeof ct);
    if (!voxels_only && ct_read(&ct, cpath, &e)) {
        return cli_fail(&e);
    }
    Vol *vol = NULL;
    Mesh m;
    mesh_init(&m);
    MeasVolume mv;
    memset(&mv, 0, sizeof mv);
    int rc = cli_input_load(&in, &vol);
    if (rc != CLI_OK) {
        goto done;
    }
    if (voxels_only) {
        size_t n;
        double mm3;
        if (meas_voxel_volume(&n, &mm3, vol, lo, hi, &e)) {
            rc = cli_fail(&e);
            goto done;
        }
        if (json) {
            printf("{\"file\": ");
            cli_json_str(stdout, in.paths[0]);
            printf(", \"threshold\": [%.10g, %.10g], \"voxels\": %zu, \"volume_mm3\": %.10g}\n",
                   lo, hi, n, mm3);
        } else {
            printf("%zu voxels in %g..%g: %.6g mm3\n", n, lo, hi, mm3);
        }
        rc = CLI_OK;
        goto done;
    }
    int a, b;
    plane_axes(ct.axis, &a, &b);
    double d = vol->spacing[ct.axis];
    if (!(gap < d)) {
        rc = cli_usage("measure", "--gap %g mm must be less than the slice spacing %g mm", gap,
                       d);
        goto done;
    }
    for (int i = 0; i < ct.n; i++) {
        if (ct.c[i].slice < 0 || (size_t)ct.c[i].slice >= vol->dim[ct.axis]) {
            err_set(&e, ERR_RANGE, "%s: slice %d is outside %s (0..%zu along %c)", cpath,
                    ct.c[i].slice, in.paths[0], vol->dim[ct.axis] - 1, 'x' + ct.axis);
            rc = cli_fail(&e);
            goto done;
        }
    }
    MeasStack st = { ct.c, ct.n, vol->spacing[a], vol->spacing[b], d - gap, gap };
    if (meas_stack_volume(&mv, &st, &e)) {
        err_wrap(&e, "%s", cpath);
        rc = cli_fail(&e);
        goto done;
    }
    MeshMeasure mm;
    memset(&mm, 0, sizeof mm);
    if (mesh_out || render) {
        MapCtx mc = { vol, ct.axis, a, b };
        if (meas_loft(&m, &st, 0, map_ras, &mc, &e) || meshm_measure(&mm, &m, &e)
            || (mesh_out && meshio_write(mesh_out, &m, &e))) {
            err_wrap(&e, "%s", cpath);
            rc = cli_fail(&e);
            goto done;
        }
        if (render && (rc = loft_render(render, &m, az, el)) != CLI_OK) {
            goto done;
        }
    }
    size_t inside = 0, in_range = 0;
    double vox_mm3 = vol->spacing[0] * vol->spacing[1] * vol->spacing[2];
    if (thr_s && contour_voxels(&inside, &in_range, vol, &ct, lo, hi, &e)) {
        err_wrap(&e, "%s", cpath);
        rc = cli_fail(&e);
        goto done;
    }
    /* a sixel picture on stdout: the numbers go to stderr */
    FILE *fp = render && strcmp(render, "-") == 0 ? stderr : stdout;
    if (json) {
        fprintf(fp, "{\"file\": ");
        cli_json_str(fp, in.paths[0]);
        fprintf(fp, ", \"axis\": \"%c\", \"slices\": %d, \"first_slice\": %d, \"last_slice\": %d, "
                "\"spacing_mm\": %.6g, \"thickness_mm\": %.6g, \"gap_mm\": %.6g, "
                "\"volume_mm3\": %.10g, \"areas_mm2\": [", 'x' + ct.axis, mv.n_slices,
                mv.first_slice, mv.last_slice, d, d - gap, gap, mv.volume_mm3);
        for (int i = 0; i < mv.n_slices; i++) {
            fprintf(fp, "%s%.8g", i ? ", " : "", mv.area_mm2[i]);
        }
        fprintf(fp, "]");
        if (thr_s) {
            fprintf(fp, ", \"threshold\": [%.10g, %.10g], \"voxels_inside\": %zu, "
                    "\"voxels_in_range\": %zu, \"voxel_volume_mm3\": %.10g", lo, hi, inside,
                    in_range, (double)in_range * vox_mm3);
        }
        if (mesh_out || render) {
            fprintf(fp, ", \"mesh\": {\"path\": ");
            cli_json_str(fp, mesh_out ? mesh_out : "");
            fprintf(fp, ", \"vertices\": %zu, \"triangles\": %zu, \"volume_mm3\": %.10g, "
                    "\"area_mm2\": %.10g, \"closed\": %s, \"oriented\": %s, \"genus\": %ld}",
                    m.n_vert, m.n_tri, mm.volume_mm3, mm.area_mm2, mm.closed ? "true" : "false",
                    mm.oriented ? "true" : "false", mm.genus_total);
        }
        fprintf(fp, "}\n");
    } else {
        fprintf(fp, "volume %.6g mm3 (%d slices %d..%d along %c, spacing %g mm, thickness %g mm, "
                "gap %g mm)\n", mv.volume_mm3, mv.n_slices, mv.first_slice, mv.last_slice,
                'x' + ct.axis, d, d - gap, gap);
        if (thr_s) {
            fprintf(fp, "voxels inside the contours: %zu, in %g..%g: %zu = %.6g mm3\n", inside, lo,
                    hi, in_range, (double)in_range * vox_mm3);
        }
        if (mesh_out || render) {
            fprintf(fp, "mesh %s: %zu triangles, enclosed volume %.6g mm3, %s\n",
                    mesh_out ? mesh_out : "(not written)", m.n_tri,
                    mm.volume_mm3, mm.closed ? "closed" : "NOT closed");
        }
    }
    rc = CLI_OK;
done:
    meas_volume_free(&mv);
    mesh_done(&m);
    vol_unref(vol);
    ct_free(&ct);
    return rc;
}

static int
measure_points(int argc, char **argv, bool angle)
{
    CliInput in;
    memset(&in, 0, sizeof in);
    const char *ps[3] = { NULL, NULL, NULL }, *v;
    static const char *const names[2][3] = { { "--from", "--to", NULL },
                                             { "--at", "--a", "--b" } };
    bool json = false, ras = false;
    int np = angle ? 3 : 2;
    for (int i = 2; i < argc; i++) {
        bool got = false;
        if (cli_is_help(argv[i])) {
            measure_help();
            return CLI_OK;
        }
        for (int k = 0; k < np && !got; k++) {
            if (cli_opt(argv, argc, &i, names[angle][k], &v)) {
                ps[k] = v ? v : "";
                got = true;
            }
        }
        if (got) {
            continue;
        } else if (cli_flag(argv, &i, "--json")) {
            json = true;
        } else if (cli_flag(argv, &i, "--ras")) {
            ras = true;
        } else if (cli_input_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1] && !(argv[i][1] >= '0' && argv[i][1] <= '9')) {
            return cli_usage("measure", "unknown option '%s'", argv[i]);
        } else if (in.n_paths < (int)(sizeof in.paths / sizeof in.paths[0])) {
            in.paths[in.n_paths++] = argv[i];
        }
    }
    if (in.n_paths == 0) {
        return cli_usage("measure", "measure %s needs FILE", angle ? "angle" : "distance");
    }
    double ijk[3][3], p[3][3];
    for (int k = 0; k < np; k++) {
        if (!ps[k]) {
            return cli_usage("measure", "measure %s needs %s X,Y,Z", angle ? "angle" : "distance",
                             names[angle][k]);
        }
        if (!parse3(ps[k], ijk[k])) {
            return cli_usage("measure", "%s '%s' is not X,Y,Z", names[angle][k], ps[k]);
        }
    }
    Vol *vol = NULL;
    int rc = cli_input_load(&in, &vol);
    if (rc != CLI_OK) {
        return rc;
    }
    for (int k = 0; k < np; k++) {
        if (ras) {
            memcpy(p[k], ijk[k], sizeof p[k]);
        } else {
            vol_index_to_ras(vol, ijk[k], p[k]);
        }
    }
    vol_unref(vol);
    if (!angle) {
        double dmm = meas_distance(p[0], p[1]);
        if (json) {
            printf("{\"distance_mm\": %.10g, \"from_ras\": ", dmm);
            json_vec(stdout, p[0]);
            printf(", \"to_ras\": ");
            json_vec(stdout, p[1]);
            printf("}\n");
        } else {
            printf("distance %.6g mm\n", dmm);
        }
        return CLI_OK;
    }
    double deg;
    Err e;
    err_clear(&e);
    if (meas_angle(&deg, p[0], p[1], p[2], &e)) {
        err_wrap(&e, "measure angle");
        return cli_fail(&e);
    }
    if (json) {
        printf("{\"angle_deg\": %.10g, \"at_ras\": ", deg);
        json_vec(stdout, p[0]);
        printf(", \"a_ras\": ");
        json_vec(stdout, p[1]);
        printf(", \"b_ras\": ");
        json_vec(stdout, p[2]);
        printf(", \"a_mm\": %.10g, \"b_mm\": %.10g}\n", meas_distance(p[0], p[1]),
               meas_distance(p[0], p[2]));
    } else {
        printf("angle %.6g degrees\n", deg);
    }
    return CLI_OK;
}

CLI_COMMAND(measure, "areas, volumes (stacked contours, voxels), distances and angles in mm")
{
    if (argc < 2 || cli_is_help(argv[1])) {
        measure_help();
        return argc < 2 ? CLI_USAGE : CLI_OK;
    }
    const char *sub = argv[1];
    if (strcmp(sub, "area") == 0) {
        return measure_area(argc, argv);
    } else if (strcmp(sub, "volume") == 0) {
        return measure_volume(argc, argv, false);
    } else if (strcmp(sub, "voxels") == 0) {
        return measure_volume(argc, argv, true);
    } else if (strcmp(sub, "distance") == 0) {
        return measure_points(argc, argv, false);
    } else if (strcmp(sub, "angle") == 0) {
        return measure_points(argc, argv, true);
    }
    return cli_usage("measure", "unknown measure '%s' (area, volume, voxels, distance, angle)",
                     sub);
}
