/* op_cutout.c - `cutout`: the isosurface (the template, e.g. the skin) with
 * the part in front of a plane, or inside a box, cut away, the cut face
 * showing the section's intensities (1993 Fig. 6); --template keeps the
 * surface and shows the whole textured plane through it (Fig. 4). */
#include <string.h>

#include "../alg/cutout.h"
#include "../alg/iso.h"
#include "../alg/pctl.h"
#include "op_vol.h"

static const OpField fields[] = {
    { .name = "level", .kind = OPF_NUMBER, .min = -1e30, .max = 1e30, .rule = ISO_LEVEL_RULE,
      .step = 10, .help = "the template's isovalue (the skin), in the scan's units" },
    { .name = "point", .kind = OPF_POINT, .dims = 3, .unit = "mm", .min = -1e6, .max = 1e6,
      .rule = "the crosshair; on the command line --point, --plane or --box is needed",
      .pick = OPP_CROSS_RAS, .help = "a point of the cutting plane X,Y,Z (patient mm, RAS+)" },
    { .name = "normal", .kind = OPF_POINT, .dims = 3, .min = -1e6, .max = 1e6, .def = "0,1,0",
      .help = "the plane's normal NX,NY,NZ: the side it points to is removed" },
    { .name = "plane", .kind = OPF_POINT, .dims = 6, .min = -1e6, .max = 1e6, .flags = OPF_CLI,
      .help = "X,Y,Z,NX,NY,NZ: --point and --normal in one" },
    { .name = "box", .kind = OPF_TEXT,
      .help = "cut away the box X0:X1,Y0:Y1,Z0:Z1 (patient mm) instead of a half-space" },
    { .name = "template", .kind = OPF_FLAG,
      .help = "keep the whole surface; show the whole plane, its cut line in yellow" },
    { .name = "az", .kind = OPF_NUMBER, .unit = "degrees", .min = -360, .max = 360,
      .def = OP_STR(CUTOUT_VIEW_AZ), .help = "view azimuth (as iso --render)" },
    { .name = "el", .kind = OPF_NUMBER, .unit = "degrees", .min = -90, .max = 90,
      .def = OP_STR(CUTOUT_VIEW_EL), .help = "view elevation" },
    { .name = "size", .kind = OPF_TEXT, .def = CUTOUT_VIEW_SIZE, .help = "picture size WxH" },
    { .name = "window", .kind = OPF_RANGE, .min = -1e30, .max = 1e30,
      .rule = "the 0.5 and 99.5 percentiles of the volume",
      .help = "LO:HI, the cut face's texture window" },
    { .name = "spacing", .kind = OPF_NUMBER, .unit = "mm", .min = 0, .max = 100, .step = 0.25,
      .flags = OPF_POSITIVE, .rule = "the finest voxel spacing",
      .help = "pixel spacing of the section on the cut" },
};

static int
texture_window(CutOpts *o, const OpArgs *a, Vol *v, Err *e)
{
    int n;
    const double *w = op_vec(a, "window", &n);
    if (!w || n != 2) {
        return pctl_vol(v, 0.5, 99.5, &o->lo, &o->hi, e);
    }
    o->lo = w[0];
    o->hi = w[1];
    return ERR_OK;
}

/* The cut: a plane (--plane, or --point and --normal) or a box. */
static int
cut(CutOpts *o, const OpArgs *a, Err *e)
{
    int n;
    const double *pl = op_vec(a, "plane", &n), *p = op_vec(a, "point", &n);
    bool box = op_has(a, "box");
    if (pl && (p || op_given(a, "normal"))) {
        return err_set(e, ERR_USAGE, "give --plane or --point and --normal, not both");
    }
    if (box == (pl || p)) {
        return err_set(e, ERR_USAGE, "give one of --point X,Y,Z (with --normal), "
                       "--plane X,Y,Z,NX,NY,NZ or --box X0:X1,Y0:Y1,Z0:Z1");
    }
    if (box) {
        if (op_flag(a, "template")) {
            return err_set(e, ERR_USAGE, "--template needs a plane, not --box");
        }
        if (op_vol_box(a, "box", o->box_min, o->box_max, e)) {
            return ERR_USAGE;
        }
        for (int k = 0; k < 3; k++) {
            if (!(o->box_min[k] < o->box_max[k])) {
                return err_set(e, ERR_USAGE, "--box '%s': X0 < X1 (mm)", op_str(a, "box"));
            }
        }
        o->use_box = true;
        return ERR_OK;
    }
    const double *nv = pl ? pl + 3 : op_vec(a, "normal", &n);
    return section_plane_normal(&o->plane, pl ? pl : p, nv, e);
}

static int
run(OpResult *res, const OpArgs *a, const OpIn *in, Progress *pg, Err *e)
{
    CutOpts o;
    cutout_opts_default(&o);
    int rc = cut(&o, a, e);
    if (rc || (rc = op_vol_size(a, "size", &o.view.w, &o.view.h, e)) != ERR_OK) {
        return rc;
    }
    o.mode = op_flag(a, "template") ? CUTOUT_TEMPLATE : CUTOUT_CUT;
    o.view.az = op_num(a, "az");
    o.view.el = op_num(a, "el");
    o.spacing = op_has(a, "spacing") ? op_num(a, "spacing") : 0;
    o.threads = in->threads;
    if (!vol_values(in->vol, e)) {
        return e->code;
    }
    if ((rc = texture_window(&o, a, in->vol, e)) != ERR_OK) {
        return rc;
    }
    if (op_has(a, "level")) {
        o.level = op_num(a, "level");
    } else if ((rc = iso_level_auto(in->vol, &o.level, e)) != ERR_OK) {
        return rc;
    }
    IsoOpts io;
    iso_opts_default(&io);
    io.level = o.level;
    io.threads = o.threads;
    Mesh m;
    mesh_init(&m);
    rc = iso_extract(&m, in->vol, &io, pg, e);
    if (!rc && m.n_tri == 0) {
        rc = err_set(e, ERR_RANGE, "level %g gives an empty surface (values do not cross it)",
                     o.level);
    }
    if (!rc) {
        rc = cutout_render(&res->img, in->vol, &m, &o, pg, e);
    }
    mesh_done(&m);
    if (rc) {
        return rc;
    }
    res->kind = OPR_IMAGE;
    res->window[0] = 0; /* an RGB picture */
    res->window[1] = 255;
    op_measure(res, "level", o.level, NULL);
    snprintf(res->title, sizeof res->title, "cutout");
    return ERR_OK;
}

OP_DECLARE(cutout) = {
    .name = "cutout",
    .summary = "cut-out views: isosurface cut by a plane or box, section on the cut face",
    .usage = "IN",
    .details = "The isosurface {value = level} with the part in front of the plane (the side\n"
               "the normal points to) or inside the box (patient mm) cut away exactly; the cut\n"
               "face shows the section's intensities where the volume is inside the surface.\n"
               "--template keeps the whole surface and shows the whole textured plane, the\n"
               "line where it cuts the surface in yellow.  doc/sections.md",
    .fields = fields,
    .n_fields = sizeof fields / sizeof fields[0],
    .in = OPI_VOLUME,
    .res = OPR_IMAGE,
    .flags = OP_OUT | OP_OUT_REQ | OP_THREADS,
    .run = run,
    .min_pos = 1,
    .max_pos = OP_MAX_POS,
};
