/* cmd_cutout.c - `anamica cutout FILE --level L (--plane ... | --box ...)`: cut-out views. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../alg/cutout.h"
#include "../alg/iso.h"
#include "../alg/pctl.h"
#include "cli.h"

static void
cut_help(void)
{
    printf("usage: anamica cutout FILE --level L "
           "(--plane X,Y,Z,NX,NY,NZ | --box X0:X1,Y0:Y1,Z0:Z1)\n"
           "                      [--template] [--az A --el E --size WxH] [--window LO:HI]\n"
           "                      [--spacing MM] [--threads N] -o OUT\n\n"
           "The isosurface {value = L} (the template, e.g. the skin) with the part in\n"
           "front of the plane (the side the normal points to) or inside the box (patient\n"
           "mm, RAS+) cut away exactly, the cut face showing the section's intensities\n"
           "where the volume is inside the surface (as the 1993 Fig. 6).  --template\n"
           "keeps the whole surface and shows the whole textured plane through it, with\n"
           "the line where the plane cuts the surface drawn in yellow (Fig. 4).\n\n"
           "  --az A --el E  view azimuth and elevation, degrees (as iso --render)\n"
           "  --size WxH     picture size (default 800x600)\n"
           "  --window LO:HI texture window (default the 0.5..99.5 percentiles)\n\n%s",
           cli_input_help);
}

static bool
cut_parse_box(const char *s, double lo[3], double hi[3])
{
    const char *p = s;
    char *end;
    for (int a = 0; a < 3; a++) {
        lo[a] = strtod(p, &end);
        if (end == p || *end != ':') {
            return false;
        }
        p = end + 1;
        hi[a] = strtod(p, &end);
        if (end == p || *end != (a == 2 ? '\0' : ',') || !(lo[a] < hi[a]) || !isfinite(hi[a])) {
            return false;
        }
        p = end + 1;
    }
    return true;
}

CLI_COMMAND(cutout, "cut-out views: isosurface cut by a plane or box, section on the cut face")
{
    CliInput in;
    memset(&in, 0, sizeof in);
    const char *level_s = NULL, *plane_s = NULL, *box_s = NULL, *az_s = NULL, *el_s = NULL;
    const char *size_s = NULL, *window_s = NULL, *out = NULL, *spacing_s = NULL;
    const char *threads_s = NULL, *v;
    bool templ = false;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            cut_help();
            return CLI_OK;
        } else if (cli_opt(argv, argc, &i, "--level", &v)) {
            level_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--plane", &v)) {
            plane_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--box", &v)) {
            box_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--az", &v)) {
            az_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--el", &v)) {
            el_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--size", &v)) {
            size_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--window", &v)) {
            window_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--threads", &v)) {
            threads_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--spacing", &v)) {
            if (v && strchr(v, ',')) {
                in.spacing = v;
            } else {
                spacing_s = v ? v : "";
            }
        } else if (cli_opt(argv, argc, &i, "-o", &v)) {
            out = v;
        } else if (cli_flag(argv, &i, "--template")) {
            templ = true;
        } else if (cli_input_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("cutout", "unknown option '%s'", argv[i]);
        } else if (in.n_paths < (int)(sizeof in.paths / sizeof in.paths[0])) {
            in.paths[in.n_paths++] = argv[i];
        }
    }
    if (in.n_paths == 0) {
        return cli_usage("cutout", "no input file given");
    }
    if (!out) {
        return cli_usage("cutout", "no output given (-o OUT.png, or -o - for the terminal)");
    }
    CutOpts o;
    cutout_opts_default(&o);
    if (!level_s || !cli_parse_double(level_s, &o.level) || !isfinite(o.level)) {
        return cli_usage("cutout", "--level L (the template's isovalue) is required");
    }
    if ((plane_s != NULL) == (box_s != NULL)) {
        return cli_usage("cutout", "give one of --plane X,Y,Z,NX,NY,NZ or --box X0:X1,Y0:Y1,Z0:Z1");
    }
    Err e;
    err_clear(&e);
    if (plane_s) {
        double q[6];
        char *end;
        const char *p = plane_s;
        for (int k = 0; k < 6; k++) {
            q[k] = strtod(p, &end);
            if (end == p || *end != (k == 5 ? '\0' : ',') || !isfinite(q[k])) {
                return cli_usage("cutout", "--plane '%s' is not X,Y,Z,NX,NY,NZ", plane_s);
            }
            p = end + 1;
        }
        if (section_plane_normal(&o.plane, q, q + 3, &e)) {
            return cli_fail(&e);
        }
    } else {
        if (templ) {
            return cli_usage("cutout", "--template needs --plane");
        }
        if (!cut_parse_box(box_s, o.box_min, o.box_max)) {
            return cli_usage("cutout", "--box '%s' is not X0:X1,Y0:Y1,Z0:Z1 (mm, X0 < X1)",
                             box_s);
        }
        o.use_box = true;
    }
    o.mode = templ ? CUTOUT_TEMPLATE : CUTOUT_CUT;
    o.view.w = 800;
    o.view.h = 600;
    if (az_s && !cli_parse_double(az_s, &o.view.az)) {
        return cli_usage("cutout", "--az '%s' is not a number of degrees", az_s);
    }
    if (el_s && !cli_parse_double(el_s, &o.view.el)) {
        return cli_usage("cutout", "--el '%s' is not a number of degrees", el_s);
    }
    if (size_s) {
        char *end;
        long w = strtol(size_s, &end, 10), h = 0;
        if (end != size_s && (*end == 'x' || *end == 'X')) {
            const char *hp = end + 1;
            h = strtol(hp, &end, 10);
            if (end == hp || *end) {
                h = 0;
            }
        }
        if (w < 1 || h < 1 || w > 16384 || h > 16384) {
            return cli_usage("cutout", "--size '%s' is not WxH (pixels, 1 to 16384)", size_s);
        }
        o.view.w = (int)w;
        o.view.h = (int)h;
    }
    if (window_s && !cli_parse_range(window_s, &o.lo, &o.hi)) {
        return cli_usage("cutout", "--window '%s' is not LO:HI with LO < HI", window_s);
    }
    if (spacing_s && (!cli_parse_double(spacing_s, &o.spacing) || !(o.spacing > 0))) {
        return cli_usage("cutout", "--spacing '%s' is not a positive number of mm", spacing_s);
    }
    long th = 0;
    if (threads_s && (!cli_parse_long(threads_s, &th) || th < 1 || th > 256)) {
        return cli_usage("cutout", "--threads '%s' is not a whole number from 1 to 256",
                         threads_s);
    }
    o.threads = (int)th;
    Vol *vol;
    int rc = cli_input_load(&in, &vol);
    if (rc) {
        return rc;
    }
    Mesh m;
    mesh_init(&m);
    Img *im = NULL;
    if (!vol_values(vol, &e)) {
        rc = cli_fail(&e);
        goto done;
    }
    if (!window_s && pctl_vol(vol, 0.5, 99.5, &o.lo, &o.hi, &e)) {
        rc = cli_fail(&e);
        goto done;
    }
    IsoOpts io;
    iso_opts_default(&io);
    io.level = o.level;
    io.threads = o.threads;
    if (iso_extract(&m, vol, &io, NULL, &e)) {
        err_wrap(&e, "%s", in.paths[0]);
        rc = cli_fail(&e);
        goto done;
    }
    if (m.n_tri == 0) {
        err_set(&e, ERR_RANGE, "%s: level %g gives an empty surface (values %s)", in.paths[0],
                o.level, "do not cross it");
        rc = cli_fail(&e);
        goto done;
    }
    if (cutout_render(&im, vol, &m, &o, NULL, &e)) {
        err_wrap(&e, "%s", in.paths[0]);
        rc = cli_fail(&e);
        goto done;
    }
    rc = cli_img_write(out, im, 0, 255, true);
done:
    img_free(im);
    mesh_done(&m);
    vol_unref(vol);
    return rc;
}
