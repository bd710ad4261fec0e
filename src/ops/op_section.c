/* op_section.c - `section`: an oblique planar section through a point (by its
 * normal, or by the 1993 template and plane angles), or with --curve a curved
 * section swept from a spline through points placed on a slice. */
#include <string.h>

#include "../alg/csection.h"
#include "../alg/oslice.h"
#include "../alg/pctl.h"
#include "../alg/section.h"
#include "../core/alloc.h"
#include "op_vol.h"

#define PLANE "curve=no"

/* One list for both ops: section_curve takes the tail from "size" on, so no
 * field is written twice; section takes it all (--curve for the old spelling). */
static const OpField fields[] = {
    { .name = "point", .kind = OPF_POINT, .dims = 3, .unit = "mm", .min = -1e6, .max = 1e6,
      .rule = "the crosshair; required on the command line", .pick = OPP_CROSS_RAS,
      .when = PLANE, .help = "a point of the plane X,Y,Z (patient mm, RAS+)" },
    { .name = "normal", .kind = OPF_POINT, .dims = 3, .min = -1e6, .max = 1e6,
      .rule = "none: give --normal or --angles", .when = PLANE,
      .help = "the plane's normal NX,NY,NZ (patient RAS)" },
    { .name = "angles", .kind = OPF_POINT, .dims = 4, .unit = "degrees", .min = -360,
      .max = 360, .when = PLANE,
      .help = "A1,A2,B1,B2 instead of a normal: the template's azimuth and elevation, then "
              "the normal's in that screen frame (0,0,0,0: coronal, facing the viewer)" },
    { .name = "curve", .kind = OPF_FLAG, .flags = OPF_CLI,
      .help = "a curved section (as section_curve) through --points on the slice --axis "
              "--index" },
#define CURVE_FIELDS 4 /* section_curve's fields start here */
    { .name = "size", .kind = OPF_TEXT, .rule = "cover the intersection; 800x600 for --surface",
      .help = "exactly WxH pixels, centred on the intersection; with --surface, its size" },
    { .name = "spacing", .kind = OPF_NUMBER, .unit = "mm", .min = 0, .max = 100, .step = 0.25,
      .flags = OPF_POSITIVE, .rule = "the finest voxel spacing", .help = "pixel spacing" },
    { .name = "axis", .kind = OPF_CHOICE, .choices = "axial|coronal|sagittal", .def = "axial",
      .help = "curved: the plane of the slice the points lie on" },
    { .name = "index", .kind = OPF_INTEGER, .min = 0, .max = 65535, .rule = "the middle slice",
      .help = "curved: that slice's voxel index" },
    { .name = "points", .kind = OPF_POINTS, .dims = 2, .unit = "pixels", .min = -65536,
      .max = 65536, .pick = OPP_PICKS_PX,
      .help = "curved: X,Y;X,Y;... pixels of that slice as `anamica slice` shows it "
              "(radiological)" },
    { .name = "depth", .kind = OPF_NUMBER, .unit = "mm", .min = 0, .max = 10000, .step = 5,
      .flags = OPF_POSITIVE, .rule = "the whole volume",
      .help = "curved: swept along the slice normal, centred on the slice" },
    { .name = "surface", .kind = OPF_PATH, .flags = OPF_CLI,
      .help = "curved: also render the surface in 3-D, textured: OUT3D.png or -" },
    { .name = "az", .kind = OPF_NUMBER, .unit = "degrees", .min = -360, .max = 360, .def = "0",
      .flags = OPF_CLI, .help = "--surface: view azimuth (as iso --render)" },
    { .name = "el", .kind = OPF_NUMBER, .unit = "degrees", .min = -90, .max = 90, .def = "0",
      .flags = OPF_CLI, .help = "--surface: view elevation" },
};

/* "[x, y, z]" (+ 0.0 turns -0 into 0). */
#define V3(v) (v)[0] + 0.0, (v)[1] + 0.0, (v)[2] + 0.0

static int
window(OpResult *res, const OpArgs *a, Vol *v, Err *e)
{
    int n;
    const double *w = op_vec(a, "window", &n);
    if (w && op_given(a, "window")) {
        res->window[0] = w[0];
        res->window[1] = w[1];
        return ERR_OK;
    }
    /* the volume's window, not the section's: sections of one scan compare */
    int rc = pctl_vol(v, 0.5, 99.5, &res->window[0], &res->window[1], e);
    if (!rc && !(res->window[1] > res->window[0])) {
        res->window[1] = res->window[0] + 1.0;
    }
    return rc;
}

static int
planar(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    int n;
    const double *p = op_vec(a, "point", &n), *nv = op_vec(a, "normal", &n);
    const double *ang = op_vec(a, "angles", &n);
    if (!p) {
        return err_set(e, ERR_USAGE, "--point X,Y,Z (patient mm) is required");
    }
    if (!nv == !ang) {
        return err_set(e, ERR_USAGE, "give one of --normal NX,NY,NZ or --angles A1,A2,B1,B2");
    }
    SectOpts so;
    section_opts_default(&so);
    if (op_has(a, "size") && op_vol_size(a, "size", &so.w, &so.h, e)) {
        return ERR_USAGE;
    }
    so.spacing = op_has(a, "spacing") ? op_num(a, "spacing") : 0;
    so.threads = in->threads;
    SectPlane pl;
    int rc = nv ? section_plane_normal(&pl, p, nv, e)
                : section_plane_angles(&pl, p, ang[0], ang[1], ang[2], ang[3], e);
    SectInfo info;
    if (rc || (rc = section_extract(&res->img, in->vol, &pl, &so, &info, pg, e)) != ERR_OK) {
        return rc;
    }
    const Img *im = res->img;
    char corners[6 * 64 + 8] = "";
    size_t k = 0;
    for (int i = 0; i < info.n_corners && k < sizeof corners; i++) {
        k += (size_t)snprintf(corners + k, sizeof corners - k, "%s[%.9g, %.9g, %.9g]",
                              i ? ", " : "", V3(info.corner[i]));
    }
    res->json = text_printf("\"point\": [%.9g, %.9g, %.9g], \"normal\": [%.9g, %.9g, %.9g], "
                            "\"org\": [%.9g, %.9g, %.9g], \"ux\": [%.9g, %.9g, %.9g], "
                            "\"uy\": [%.9g, %.9g, %.9g], \"corners\": [%s], "
                            "\"edges\": \"%s%s%s%s\"", V3(pl.p), V3(pl.n), V3(im->org),
                            V3(im->ux), V3(im->uy), corners, im->edge[0], im->edge[1],
                            im->edge[2], im->edge[3]);
    snprintf(res->title, sizeof res->title, "section");
    return res->json ? ERR_OK : err_set(e, ERR_NOMEM, "out of memory");
}

/* The curved surface for --surface: the image result carries its surface in
 * 3-D too (res->mesh), coloured by the section's values (res->mesh_rgb). */
static int
surface(OpResult *res, const CSection *cs, Err *e)
{
    float *val = NULL, *rgb = NULL;
    int step = cs->img->w * cs->img->h > 1000000 ? 2 : 1; /* a picture needs no more */
    int rc = csection_mesh(&res->mesh, &val, cs, step, e);
    size_t n = res->mesh.n_vert;
    if (!rc) {
        rc = section_val_rgb(&rgb, val, n, res->window[0], res->window[1], e);
    }
    if (!rc && !(res->mesh_rgb = malloc(3 * n * sizeof *res->mesh_rgb + 1))) {
        rc = err_set(e, ERR_NOMEM, "out of memory");
    }
    if (!rc) {
        memcpy(res->mesh_rgb, rgb, 3 * n * sizeof *res->mesh_rgb);
    }
    alloc_free(val);
    alloc_free(rgb);
    return rc;
}

static int
curved(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    int n;
    const double *xy = op_vec(a, "points", &n);
    if (op_has(a, "point") || op_has(a, "normal") || op_has(a, "angles")) {
        return err_set(e, ERR_USAGE, "--curve takes --points, not --point/--normal/--angles");
    }
    int w, h;
    if (op_has(a, "size") && (!op_has(a, "surface") || op_vol_size(a, "size", &w, &h, e))) {
        return op_has(a, "surface") ? ERR_USAGE
                                    : err_set(e, ERR_USAGE, "--curve: --size needs --surface");
    }
    if (!xy) {
        return err_set(e, ERR_USAGE, "--curve needs --points X,Y;X,Y;... (slice pixels)");
    }
    OsliceAxis ax = (OsliceAxis)op_choice(a, "axis");
    long index = op_has(a, "index") ? op_int(a, "index") : oslice_count(in->vol, ax) / 2;
    Img *slice = NULL;
    CSection *cs = NULL;
    int rc = oslice_extract(&slice, in->vol, ax, index, OSLICE_RADIOLOGICAL, e);
    CSectOpts co;
    csection_opts_default(&co);
    co.spacing = op_has(a, "spacing") ? op_num(a, "spacing") : 0;
    co.depth = op_has(a, "depth") ? op_num(a, "depth") : 0;
    if (!rc) {
        rc = csection_extract(&cs, in->vol, slice, xy, n / 2, &co, pg, e);
    }
    if (!rc) {
        op_measure(res, "points", cs->n_points, NULL);
        op_measure(res, "length_mm", cs->length_mm, "mm");
        res->json = text_printf("\"curve\": true, \"depth_mm\": [%.9g, %.9g], "
                                "\"sweep\": [%.9g, %.9g, %.9g], \"folds\": %s", cs->dmin,
                                cs->dmax, V3(cs->w), csection_folds(cs) ? "true" : "false");
        rc = res->json ? ERR_OK : err_set(e, ERR_NOMEM, "out of memory");
    }
    if (!rc && op_has(a, "surface")) {
        rc = surface(res, cs, e);
    }
    if (!rc) {
        res->img = cs->img;
        cs->img = NULL;
        snprintf(res->title, sizeof res->title, "section_curve");
    }
    csection_free(cs);
    img_free(slice);
    return rc;
}

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    bool curve = op_flag(a, "curve") || strcmp(a->op->name, "section_curve") == 0;
    if (!curve && (op_has(a, "surface") || op_has(a, "points") || op_has(a, "depth")
                   || op_given(a, "axis") || op_has(a, "index"))) {
        return err_set(e, ERR_USAGE, "--surface, --points, --depth, --axis and --index need "
                       "--curve (or section_curve)");
    }
    if ((op_given(a, "az") || op_given(a, "el")) && !op_has(a, "surface")) {
        return err_set(e, ERR_USAGE, "--az and --el need --curve --surface OUT");
    }
    if (!vol_values(in->vol, e)) {
        return e->code;
    }
    int rc = window(res, a, in->vol, e);
    if (rc) {
        return rc;
    }
    res->kind = OPR_IMAGE;
    return curve ? curved(res, a, in, pg, e) : planar(res, a, in, pg, e);
}

OP_DECLARE(section) = {
    .name = "section",
    .summary = "oblique planar and curved (B-spline) sections by trilinear interpolation",
    .usage = "IN",
    .details = "A planar section through --point by --normal or --angles; the image covers the\n"
               "plane's intersection with the box of voxel centres (outside: NaN, dark blue).\n"
               "--json gives the corners of the intersection (mm) and the pixel geometry\n"
               "(pixel x,y at org + x*ux + y*uy).  --curve: an open natural cubic spline through\n"
               "--points (pixels of the slice --axis --index) swept along the slice normal;\n"
               "the image has the arc length (mm) along x, the depth along y.  doc/sections.md",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_VOLUME,
    .res = OPR_IMAGE,
    .flags = OP_OUT | OP_OUT_REQ | OP_WINDOW | OP_REPEAT | OP_THREADS | OP_LABELS,
    .run = run,
    .min_pos = 1,
    .max_pos = OP_MAX_POS,
};

OP_DECLARE(section_curve) = {
    .name = "section_curve",
    .summary = "a curved section through the points placed on a slice (section --curve)",
    .usage = "IN",
    .details = "An open natural cubic spline through --points (pixels of the slice --axis\n"
               "--index, radiological as `anamica slice` shows it) swept along the slice normal\n"
               "through --depth mm; the image has the arc length (mm) along x, the depth along\n"
               "y.  --surface renders the curved surface in 3-D.  doc/sections.md",
    .fields = fields + CURVE_FIELDS,
    .n_fields = sizeof fields / sizeof fields[0] - CURVE_FIELDS,
    .in = OPI_VOLUME,
    .res = OPR_IMAGE,
    .flags = OP_OUT | OP_OUT_REQ | OP_WINDOW | OP_REPEAT | OP_THREADS | OP_LABELS,
    .run = run,
    .min_pos = 1,
    .max_pos = OP_MAX_POS,
};
