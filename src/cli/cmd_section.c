/* cmd_section.c - `anamica section FILE ...`: oblique planar and curved sections. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../alg/csection.h"
#include "../alg/oslice.h"
#include "../alg/pctl.h"
#include "../alg/rast.h"
#include "../alg/section.h"
#include "../core/alloc.h"
#include "cli.h"

#define SEC_REPEAT_MAX 1000

static void
sec_help(void)
{
    printf("usage: anamica section FILE --point X,Y,Z (--normal NX,NY,NZ | --angles A1,A2,B1,B2)\n"
           "                       [--spacing MM] [--size WxH] [--window LO:HI] [--json]\n"
           "                       [--repeat N] [--threads N] -o OUT\n"
           "       anamica section FILE --curve --axis A --index N --points X,Y;X,Y;...\n"
           "                       [--depth MM] [--spacing MM] [--json] -o OUT\n"
           "                       [--surface OUT3D.png [--az A --el E --size WxH]]\n\n"
           "A planar section through the point X,Y,Z (patient mm, RAS+), sampled by\n"
           "trilinear interpolation; the image covers the plane's intersection with the\n"
           "box of voxel centres (outside: NaN, shown dark blue).  --angles: A1,A2 the\n"
           "template's azimuth and elevation (as iso --render's --az --el), B1,B2 the\n"
           "plane normal's azimuth and elevation in that screen frame (0,0: the plane\n"
           "faces the viewer).  --json prints the corners of the intersection (mm),\n"
           "the pixel geometry (pixel x,y at org + x*ux + y*uy) and seconds (the\n"
           "sampling alone; the median of --repeat N runs).\n\n"
           "--curve: the points X,Y are pixels of the orthogonal slice --axis A --index N\n"
           "(as `anamica slice` shows it); an open natural cubic spline through them is\n"
           "swept along the slice normal through --depth MM (centred; default the whole\n"
           "volume).  OUT: arc length (mm) along x, depth along y (R/A/S side up).\n"
           "--surface renders the curved surface in 3-D, textured.\n\n"
           "  --spacing MM   pixel spacing (default the finest voxel spacing)\n"
           "  --size WxH     exactly WxH pixels centred on the intersection (planes)\n"
           "  --window LO:HI display window (default the 0.5..99.5 percentiles)\n\n%s",
           cli_input_help);
}

static bool
sec_parse_vec(const char *s, double *out, int n)
{
    char *end;
    const char *p = s;
    for (int k = 0; k < n; k++) {
        out[k] = strtod(p, &end);
        if (end == p || !isfinite(out[k]) || *end != (k == n - 1 ? '\0' : ',')) {
            return false;
        }
        p = end + 1;
    }
    return true;
}

static bool
sec_parse_size(const char *s, int *w, int *h)
{
    char *end;
    long a = strtol(s, &end, 10), b;
    if (end == s || (*end != 'x' && *end != 'X')) {
        return false;
    }
    const char *q = end + 1;
    b = strtol(q, &end, 10);
    if (end == q || *end || a < 1 || b < 1 || a > 16384 || b > 16384) {
        return false;
    }
    *w = (int)a;
    *h = (int)b;
    return true;
}

/* "X,Y;X,Y;..." -> *xy (malloc'd), *n points. */
static bool
sec_parse_points(const char *s, double **xy, int *n)
{
    int cap = 1;
    for (const char *p = s; *p; p++) {
        cap += *p == ';';
    }
    if (cap > CSECTION_MAX_POINTS) {
        return false;
    }
    double *b = malloc(2 * (size_t)cap * sizeof *b);
    if (!b) {
        return false;
    }
    int m = 0;
    const char *p = s;
    char *end;
    while (*p) {
        b[2 * m] = strtod(p, &end);
        if (end == p || *end != ',') {
            free(b);
            return false;
        }
        p = end + 1;
        b[2 * m + 1] = strtod(p, &end);
        if (end == p || (*end != ';' && *end)) {
            free(b);
            return false;
        }
        m++;
        p = *end ? end + 1 : end;
    }
    *xy = b;
    *n = m;
    return true;
}

static double
sec_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + t.tv_nsec * 1e-9;
}

static int
sec_cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void
sec_json_vec(FILE *fp, const char *name, const double *v, bool comma)
{
    /* + 0.0 turns -0 into 0 */
    fprintf(fp, "\"%s\": [%.9g, %.9g, %.9g]%s", name, v[0] + 0.0, v[1] + 0.0, v[2] + 0.0,
            comma ? ", " : "");
}

static int
sec_surface(const char *path, const CSection *cs, double lo, double hi, double az, double el,
            int w, int h)
{
    Err e;
    err_clear(&e);
    Mesh m;
    mesh_init(&m);
    float *val = NULL, *rgb = NULL;
    int step = cs->img->w * cs->img->h > 1000000 ? 2 : 1;
    Img *im = NULL;
    int rc = CLI_OK;
    if (csection_mesh(&m, &val, cs, step, &e) || section_val_rgb(&rgb, val, m.n_vert, lo, hi,
                                                                  &e)) {
        rc = cli_fail(&e);
        goto done;
    }
    RastScene sc;
    rast_scene_default(&sc);
    RastMesh rm = { &m, { 255, 255, 255 }, rgb };
    sc.meshes = &rm;
    sc.n_meshes = 1;
    sc.use_vert_rgb = true;
    sc.view.az = az;
    sc.view.el = el;
    sc.view.w = w;
    sc.view.h = h;
    if (rast_render(&im, &sc, NULL, &e)) {
        rc = cli_fail(&e);
        goto done;
    }
    rc = cli_img_write(path, im, 0, 255, true);
done:
    img_free(im);
    mesh_done(&m);
    alloc_free(val);
    alloc_free(rgb);
    return rc;
}

CLI_COMMAND(section, "oblique planar and curved (B-spline) sections by trilinear interpolation")
{
    CliInput in;
    memset(&in, 0, sizeof in);
    const char *point_s = NULL, *normal_s = NULL, *angles_s = NULL, *spacing_s = NULL;
    const char *size_s = NULL, *out = NULL, *window_s = NULL, *repeat_s = NULL;
    const char *threads_s = NULL, *axis_s = NULL, *index_s = NULL, *points_s = NULL;
    const char *depth_s = NULL, *surface = NULL, *az_s = NULL, *el_s = NULL, *v;
    bool json = false, curve = false;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            sec_help();
            return CLI_OK;
        } else if (cli_opt(argv, argc, &i, "--point", &v)) {
            point_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--normal", &v)) {
            normal_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--angles", &v)) {
            angles_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--spacing", &v)) {
            /* SX,SY,SZ is the raw input's voxel size; one number the pixel spacing */
            if (v && strchr(v, ',')) {
                in.spacing = v;
            } else {
                spacing_s = v ? v : "";
            }
        } else if (cli_opt(argv, argc, &i, "--size", &v)) {
            size_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--window", &v)) {
            window_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--repeat", &v)) {
            repeat_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--threads", &v)) {
            threads_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--axis", &v)) {
            axis_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--index", &v)) {
            index_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--points", &v)) {
            points_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--depth", &v)) {
            depth_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--surface", &v)) {
            surface = v;
        } else if (cli_opt(argv, argc, &i, "--az", &v)) {
            az_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "--el", &v)) {
            el_s = v ? v : "";
        } else if (cli_opt(argv, argc, &i, "-o", &v)) {
            out = v;
        } else if (cli_flag(argv, &i, "--json")) {
            json = true;
        } else if (cli_flag(argv, &i, "--curve")) {
            curve = true;
        } else if (cli_input_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("section", "unknown option '%s'", argv[i]);
        } else if (in.n_paths < (int)(sizeof in.paths / sizeof in.paths[0])) {
            in.paths[in.n_paths++] = argv[i];
        }
    }
    if (in.n_paths == 0) {
        return cli_usage("section", "no input file given");
    }
    if (!out) {
        return cli_usage("section", "no output given (-o OUT.png, or -o - for the terminal)");
    }
    double sp = 0, lo = 0, hi = 0, depth = 0, az = 0, el = 0;
    if (spacing_s && (!cli_parse_double(spacing_s, &sp) || !(sp > 0) || !isfinite(sp))) {
        return cli_usage("section", "--spacing '%s' is not a positive number of mm", spacing_s);
    }
    if (window_s && !cli_parse_range(window_s, &lo, &hi)) {
        return cli_usage("section", "--window '%s' is not LO:HI with LO < HI", window_s);
    }
    int sw = 0, sh = 0;
    if (size_s && !sec_parse_size(size_s, &sw, &sh)) {
        return cli_usage("section", "--size '%s' is not WxH (pixels, 1 to 16384)", size_s);
    }
    long repeat = 1, threads = 0;
    if (repeat_s && (!cli_parse_long(repeat_s, &repeat) || repeat < 1 ||
                     repeat > SEC_REPEAT_MAX)) {
        return cli_usage("section", "--repeat '%s' is not a whole number from 1 to %d", repeat_s,
                         SEC_REPEAT_MAX);
    }
    if (threads_s && (!cli_parse_long(threads_s, &threads) || threads < 1 || threads > 64)) {
        return cli_usage("section", "--threads '%s' is not a whole number from 1 to 64",
                         threads_s);
    }
    if (az_s && !cli_parse_double(az_s, &az)) {
        return cli_usage("section", "--az '%s' is not a number of degrees", az_s);
    }
    if (el_s && !cli_parse_double(el_s, &el)) {
        return cli_usage("section", "--el '%s' is not a number of degrees", el_s);
    }
    double p[3], nv[4];
    double *xy = NULL;
    int npts = 0;
    OsliceAxis ax = OSLICE_AXIAL;
    long index = -1;
    if (curve) {
        if (point_s || normal_s || angles_s) {
            return cli_usage("section", "--curve takes --points, not --point/--normal/--angles");
        }
        if (!points_s || !sec_parse_points(points_s, &xy, &npts)) {
            return cli_usage("section", "--curve needs --points X,Y;X,Y;... (slice pixels)");
        }
        if (axis_s && (ax = oslice_axis_from_name(axis_s)) == OSLICE_COUNT) {
            free(xy);
            return cli_usage("section", "--axis '%s' is not axial, coronal or sagittal", axis_s);
        }
        if (index_s && !cli_parse_long(index_s, &index)) {
            free(xy);
            return cli_usage("section", "--index '%s' is not a whole number", index_s);
        }
        if (depth_s && (!cli_parse_double(depth_s, &depth) || !(depth > 0))) {
            free(xy);
            return cli_usage("section", "--depth '%s' is not a positive number of mm", depth_s);
        }
    } else {
        if (!point_s || !sec_parse_vec(point_s, p, 3)) {
            return cli_usage("section", "--point X,Y,Z (patient mm) is required");
        }
        if ((normal_s != NULL) == (angles_s != NULL)) {
            return cli_usage("section", "give one of --normal NX,NY,NZ or --angles A1,A2,B1,B2");
        }
        if (normal_s && !sec_parse_vec(normal_s, nv, 3)) {
            return cli_usage("section", "--normal '%s' is not NX,NY,NZ", normal_s);
        }
        if (angles_s && !sec_parse_vec(angles_s, nv, 4)) {
            return cli_usage("section", "--angles '%s' is not A1,A2,B1,B2 (degrees)", angles_s);
        }
        if (surface || points_s || depth_s) {
            return cli_usage("section", "--surface, --points and --depth need --curve");
        }
    }
    Vol *vol;
    int rc = cli_input_load(&in, &vol);
    if (rc) {
        free(xy);
        return rc;
    }
    Err e;
    err_clear(&e);
    Img *im = NULL, *slice = NULL;
    CSection *cs = NULL;
    SectInfo info;
    SectPlane pl;
    static double secs[SEC_REPEAT_MAX];
    if (!vol_values(vol, &e)) {
        rc = cli_fail(&e);
        goto done;
    }
    if (!window_s) {
        if (pctl_vol(vol, 0.5, 99.5, &lo, &hi, &e)) {
            rc = cli_fail(&e);
            goto done;
        }
        if (!(hi > lo)) {
            hi = lo + 1.0;
        }
    }
    if (curve) {
        if (!index_s) {
            index = oslice_count(vol, ax) / 2;
        }
        if (oslice_extract(&slice, vol, ax, index, OSLICE_RADIOLOGICAL, &e)) {
            err_wrap(&e, "%s", in.paths[0]);
            rc = cli_fail(&e);
            goto done;
        }
        CSectOpts co;
        csection_opts_default(&co);
        co.spacing = sp;
        co.depth = depth;
        for (long r = 0; r < repeat; r++) {
            csection_free(cs);
            cs = NULL;
            double t0 = sec_now();
            if (csection_extract(&cs, vol, slice, xy, npts, &co, NULL, &e)) {
                err_wrap(&e, "%s", in.paths[0]);
                rc = cli_fail(&e);
                goto done;
            }
            secs[r] = sec_now() - t0;
        }
        rc = cli_img_write(out, cs->img, lo, hi, true);
        if (rc == CLI_OK && surface) {
            int w = sw ? sw : 800, h = sh ? sh : 600;
            rc = sec_surface(surface, cs, lo, hi, az, el, w, h);
        }
        if (rc == CLI_OK && json) {
            qsort(secs, (size_t)repeat, sizeof *secs, sec_cmp_d);
            FILE *fp = strcmp(out, "-") == 0 ? stderr : stdout;
            fprintf(fp, "{\"curve\": true, \"points\": %d, \"length_mm\": %.9g, \"width\": %d, "
                    "\"height\": %d, \"spacing\": %.9g, \"depth_mm\": [%.9g, %.9g], ",
                    cs->n_points, cs->length_mm, cs->img->w, cs->img->h, cs->img->spacing[0],
                    cs->dmin, cs->dmax);
            sec_json_vec(fp, "sweep", cs->w, true);
            fprintf(fp, "\"folds\": %s, \"seconds\": %.9g}\n", csection_folds(cs) ? "true" :
                    "false", secs[repeat / 2]);
        }
        goto done;
    }
    if (normal_s) {
        rc = section_plane_normal(&pl, p, nv, &e);
    } else {
        rc = section_plane_angles(&pl, p, nv[0], nv[1], nv[2], nv[3], &e);
    }
    if (rc) {
        rc = cli_fail(&e);
        goto done;
    }
    SectOpts so;
    section_opts_default(&so);
    so.spacing = sp;
    so.w = sw;
    so.h = sh;
    so.threads = (int)threads;
    for (long r = 0; r < repeat; r++) {
        img_free(im);
        im = NULL;
        double t0 = sec_now();
        if (section_extract(&im, vol, &pl, &so, &info, NULL, &e)) {
            err_wrap(&e, "%s", in.paths[0]);
            rc = cli_fail(&e);
            goto done;
        }
        secs[r] = sec_now() - t0;
    }
    rc = cli_img_write(out, im, lo, hi, true);
    if (rc == CLI_OK && json) {
        qsort(secs, (size_t)repeat, sizeof *secs, sec_cmp_d);
        FILE *fp = strcmp(out, "-") == 0 ? stderr : stdout;
        fprintf(fp, "{\"width\": %d, \"height\": %d, \"spacing\": %.9g, ", im->w, im->h,
                im->spacing[0]);
        sec_json_vec(fp, "point", pl.p, true);
        sec_json_vec(fp, "normal", pl.n, true);
        sec_json_vec(fp, "org", im->org, true);
        sec_json_vec(fp, "ux", im->ux, true);
        sec_json_vec(fp, "uy", im->uy, true);
        fprintf(fp, "\"corners\": [");
        for (int k = 0; k < info.n_corners; k++) {
            fprintf(fp, "%s[%.9g, %.9g, %.9g]", k ? ", " : "", info.corner[k][0],
                    info.corner[k][1], info.corner[k][2]);
        }
        fprintf(fp, "], \"edges\": \"%s%s%s%s\", \"seconds\": %.9g}\n", im->edge[0],
                im->edge[1], im->edge[2], im->edge[3], secs[repeat / 2]);
    }
done:
    free(xy);
    img_free(im);
    img_free(slice);
    csection_free(cs);
    vol_unref(vol);
    return rc;
}
