/* cmd_iso.c - `anamica iso FILE --level L [...]`: isosurface, measures, mesh, render. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <time.h>

#include "../alg/iso.h"
#include "../alg/meshm.h"
#include "../alg/rast.h"
#include "../core/alloc.h"
#include "../io/meshio.h"
#include "cli.h"

static void
iso_help(void)
{
    printf("usage: anamica iso FILE --level L [--box X0:X1,Y0:Y1,Z0:Z1] [--step K]\n"
           "                   [--threads N] [--mesh OUT.ply|OUT.stl] [--json] [--repeat N]\n"
           "                   [--render OUT.png|- [--az A] [--el E] [--size WxH]]\n\n"
           "The isosurface {value = L} by topologically correct marching cubes (the\n"
           "trilinear interpolant's topology in every cell; a closed, oriented manifold\n"
           "wherever it does not leave the box).  Samples >= L are inside.  Prints the\n"
           "triangles, vertices, area (mm2), enclosed volume of the closed components\n"
           "(mm3), components, Euler characteristic, genus, closed and manifold.\n\n"
           "  --level L      the isovalue, in the scan's units (required)\n"
           "  --box B        voxel index box X0:X1,Y0:Y1,Z0:Z1 (inclusive; default all)\n"
           "  --step K       use every K-th sample along each axis (preview; default 1)\n"
           "  --threads N    worker threads (default: all cores)\n"
           "  --mesh OUT     write the mesh: .ply (binary, with normals) or .stl (binary),\n"
           "                 in patient mm (RAS+)\n"
           "  --json         one JSON object; seconds = the extraction alone\n"
           "  --repeat N     extract N times and report the median seconds (benchmarks)\n"
           "  --render OUT   shaded picture of the surface: OUT.png or - (sixel)\n"
           "  --az A --el E  view azimuth and elevation in degrees (default 0 0: the eye\n"
           "                 anterior, looking at the face; el 90 from above)\n"
           "  --size WxH     picture size in pixels (default 800x600)\n\n%s",
           cli_input_help);
}

static bool
iso_parse_box(const char *s, IsoOpts *o)
{
    long v[6];
    char *end;
    const char *p = s;
    for (int k = 0; k < 6; k++) {
        v[k] = strtol(p, &end, 10);
        if (end == p || v[k] < 0 || v[k] > VOL_DIM_MAX) {
            return false;
        }
        char want = (k == 5) ? '\0' : (k % 2 == 0 ? ':' : ',');
        if (*end != want) {
            return false;
        }
        p = end + 1;
    }
    for (int a = 0; a < 3; a++) {
        if (v[2 * a] > v[2 * a + 1]) {
            return false;
        }
        o->box0[a] = (size_t)v[2 * a];
        o->box1[a] = (size_t)v[2 * a + 1];
    }
    /* box1 = 0,0,0 means "all" to iso_extract: a one-voxel box at the origin has no cells */
    return true;
}

static int
iso_cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double
iso_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + t.tv_nsec * 1e-9;
}

static int
iso_render(const char *path, const Mesh *m, double az, double el, int w, int h, int threads)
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
    sc.view.w = w;
    sc.view.h = h;
    sc.threads = threads;
    Img *im = NULL;
    if (rast_render(&im, &sc, NULL, &e)) {
        return cli_fail(&e);
    }
    int rc = cli_img_write(path, im, 0, 255, true);
    img_free(im);
    return rc;
}

CLI_COMMAND(iso, "isosurface by topologically correct marching cubes: measures, PLY/STL, render")
{
    CliInput in;
    memset(&in, 0, sizeof in);
    const char *level_s = NULL, *box_s = NULL, *step_s = NULL, *threads_s = NULL;
    const char *mesh_out = NULL, *repeat_s = NULL, *render = NULL, *az_s = NULL, *el_s = NULL;
    const char *size_s = NULL, *v;
    bool json = false;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            iso_help();
            return CLI_OK;
        } else if (cli_opt(argv, argc, &i, "--level", &v)) {
            level_s = v;
        } else if (cli_opt(argv, argc, &i, "--box", &v)) {
            box_s = v;
        } else if (cli_opt(argv, argc, &i, "--step", &v)) {
            step_s = v;
        } else if (cli_opt(argv, argc, &i, "--threads", &v)) {
            threads_s = v;
        } else if (cli_opt(argv, argc, &i, "--mesh", &v)) {
            mesh_out = v;
        } else if (cli_opt(argv, argc, &i, "--repeat", &v)) {
            repeat_s = v;
        } else if (cli_opt(argv, argc, &i, "--render", &v)) {
            render = v;
        } else if (cli_opt(argv, argc, &i, "--az", &v)) {
            az_s = v;
        } else if (cli_opt(argv, argc, &i, "--el", &v)) {
            el_s = v;
        } else if (cli_opt(argv, argc, &i, "--size", &v)) {
            size_s = v;
        } else if (cli_flag(argv, &i, "--json")) {
            json = true;
        } else if (cli_input_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("iso", "unknown option '%s'", argv[i]);
        } else if (in.n_paths < (int)(sizeof in.paths / sizeof in.paths[0])) {
            in.paths[in.n_paths++] = argv[i];
        }
    }
    if (in.n_paths == 0) {
        return cli_usage("iso", "no input file given");
    }
    IsoOpts o;
    iso_opts_default(&o);
    if (!level_s) {
        return cli_usage("iso", "--level L is required (the isovalue in the scan's units)");
    }
    if (!cli_parse_double(level_s, &o.level) || !isfinite(o.level)) {
        return cli_usage("iso", "--level '%s' is not a number", level_s);
    }
    if (box_s && !iso_parse_box(box_s, &o)) {
        return cli_usage("iso", "--box '%s' is not X0:X1,Y0:Y1,Z0:Z1 (voxel indices, X0 <= X1)",
                         box_s);
    }
    long n;
    if (step_s) {
        if (!cli_parse_long(step_s, &n) || n < 1 || n > 1024) {
            return cli_usage("iso", "--step '%s' is not a whole number from 1 to 1024", step_s);
        }
        o.step = (int)n;
    }
    if (threads_s) {
        if (!cli_parse_long(threads_s, &n) || n < 1 || n > 256) {
            return cli_usage("iso", "--threads '%s' is not a whole number from 1 to 256",
                             threads_s);
        }
        o.threads = (int)n;
    }
    int repeat = 1;
    if (repeat_s) {
        if (!cli_parse_long(repeat_s, &n) || n < 1 || n > 1000) {
            return cli_usage("iso", "--repeat '%s' is not a whole number from 1 to 1000",
                             repeat_s);
        }
        repeat = (int)n;
    }
    double az = 0, el = 0;
    long w = 800, h = 600;
    if (az_s && !cli_parse_double(az_s, &az)) {
        return cli_usage("iso", "--az '%s' is not a number of degrees", az_s);
    }
    if (el_s && !cli_parse_double(el_s, &el)) {
        return cli_usage("iso", "--el '%s' is not a number of degrees", el_s);
    }
    if (size_s) {
        char *end;
        w = strtol(size_s, &end, 10);
        if (end == size_s || (*end != 'x' && *end != 'X')) {
            w = -1;
        } else {
            const char *hp = end + 1;
            h = strtol(hp, &end, 10);
            if (end == hp || *end) {
                w = -1;
            }
        }
        if (w < 1 || h < 1 || w > 16384 || h > 16384) {
            return cli_usage("iso", "--size '%s' is not WxH (pixels, 1 to 16384)", size_s);
        }
    }
    if (mesh_out) {
        size_t ml = strlen(mesh_out);
        if (ml < 4 || (strcasecmp(mesh_out + ml - 4, ".ply") && strcasecmp(mesh_out + ml - 4,
                                                                           ".stl"))) {
            return cli_usage("iso", "--mesh '%s': the name must end in .ply or .stl", mesh_out);
        }
    }
    if ((az_s || el_s || size_s) && !render) {
        return cli_usage("iso", "--az, --el and --size need --render OUT");
    }
    Vol *vol;
    int rc = cli_input_load(&in, &vol);
    if (rc) {
        return rc;
    }
    Err e;
    err_clear(&e);
    if (!vol_values(vol, &e)) {
        vol_unref(vol);
        return cli_fail(&e);
    }
    Mesh m;
    mesh_init(&m);
    static double secs[1000];
    for (int r = 0; r < repeat; r++) {
        mesh_done(&m);
        double t0 = iso_now();
        rc = iso_extract(&m, vol, &o, NULL, &e);
        secs[r] = iso_now() - t0;
        if (rc) {
            break;
        }
    }
    if (rc) {
        vol_unref(vol);
        return cli_fail(&e);
    }
    qsort(secs, (size_t)repeat, sizeof *secs, iso_cmp_d);
    double sec = secs[repeat / 2];
    MeshMeasure mm;
    if (meshm_measure(&mm, &m, &e)) {
        mesh_done(&m);
        vol_unref(vol);
        return cli_fail(&e);
    }
    if (mesh_out && meshio_write(mesh_out, &m, &e)) {
        mesh_done(&m);
        vol_unref(vol);
        return cli_fail(&e);
    }
    FILE *fp = (render && strcmp(render, "-") == 0) ? stderr : stdout;
    if (json) {
        fprintf(fp, "{\"file\": ");
        cli_json_str(fp, in.paths[0]);
        fprintf(fp, ", \"level\": %.9g, \"step\": %d, \"triangles\": %zu, \"vertices\": %zu, "
                "\"area_mm2\": %.6f, \"volume_mm3\": %.6f, \"components\": %ld, "
                "\"closed_components\": %ld, \"euler\": %ld, \"genus\": %ld, \"closed\": %s, "
                "\"manifold\": %s, \"oriented\": %s, \"boundary_edges\": %ld, "
                "\"degenerate\": %ld, \"duplicate\": %ld, \"bbox_min\": [%.6g, %.6g, %.6g], "
                "\"bbox_max\": [%.6g, %.6g, %.6g], \"seconds\": %.6f, \"repeat\": %d}\n",
                o.level, o.step, m.n_tri, m.n_vert, mm.area_mm2, mm.volume_mm3, mm.components,
                mm.closed_components, mm.euler, mm.genus_total, mm.closed ? "true" : "false",
                mm.manifold ? "true" : "false", mm.oriented ? "true" : "false",
                mm.boundary_edges, mm.degenerate, mm.duplicate, mm.bbox_min[0], mm.bbox_min[1],
                mm.bbox_min[2], mm.bbox_max[0], mm.bbox_max[1], mm.bbox_max[2], sec, repeat);
    } else {
        fprintf(fp, "isosurface at %g: %zu triangles, %zu vertices in %.3f s\n", o.level,
                m.n_tri, m.n_vert, sec);
        fprintf(fp, "area %.2f mm2, enclosed volume %.2f mm3 (%ld of %ld components closed)\n",
                mm.area_mm2, mm.volume_mm3, mm.closed_components, mm.components);
        fprintf(fp, "euler %ld, genus %ld, %s, %s, %s\n", mm.euler, mm.genus_total,
                mm.closed ? "closed" : "open (leaves the box)",
                mm.manifold ? "manifold" : "not manifold",
                mm.oriented ? "consistently oriented" : "not consistently oriented");
        if (m.n_tri) {
            fprintf(fp, "box %.2f..%.2f, %.2f..%.2f, %.2f..%.2f mm (RAS)\n", mm.bbox_min[0],
                    mm.bbox_max[0], mm.bbox_min[1], mm.bbox_max[1], mm.bbox_min[2],
                    mm.bbox_max[2]);
        }
    }
    if (render) {
        rc = iso_render(render, &m, az, el, (int)w, (int)h, o.threads);
    }
    mesh_done(&m);
    vol_unref(vol);
    return rc;
}
