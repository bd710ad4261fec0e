/* cmd_phantom.c - `anamica phantom NAME [--size N] [--spacing MM] -o FILE [--json]`. */
#include <string.h>

#include "../alg/phantom.h"
#include "cli.h"

CLI_COMMAND(phantom, "synthetic volumes with exact answers (sphere, torus, ...)")
{
    const char *name = NULL, *out = NULL, *v;
    long size = 64;
    double spacing = 1.0;
    bool json = false;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            printf("usage: anamica phantom sphere|torus|shepp-logan|ramp [--size N]\n"
                   "                        [--spacing MM] [--json] -o FILE\n\n"
                   "Synthetic float32 volumes of N^3 voxels (default 64) centred on the\n"
                   "origin, with exact answers (--json prints them):\n"
                   "  sphere       f = R - |p|, R = 0.35 N mm: surface f = 0 has area\n"
                   "               4 pi R^2 and volume 4/3 pi R^3\n"
                   "  torus        f = r - distance to a ring of radius R = 0.28 N around z,\n"
                   "               r = 0.1 N: area 4 pi^2 R r, volume 2 pi^2 R r^2\n"
                   "  shepp-logan  the 3-D Shepp-Logan head (nose anterior, top superior)\n"
                   "  ramp         f = x + 2y + 3z in mm (orientation checks)\n"
                   "FILE: .nii, .nii.gz, .hdr, .mha or .mhd.\n");
            return CLI_OK;
        } else if (cli_opt(argv, argc, &i, "--size", &v)) {
            if (!cli_parse_long(v, &size)) {
                return cli_usage("phantom", "--size '%s' is not a whole number", v ? v : "");
            }
        } else if (cli_opt(argv, argc, &i, "--spacing", &v)) {
            if (!cli_parse_double(v, &spacing)) {
                return cli_usage("phantom", "--spacing '%s' is not a number", v ? v : "");
            }
        } else if (cli_opt(argv, argc, &i, "-o", &v) || cli_opt(argv, argc, &i, "--output", &v)) {
            out = v;
        } else if (cli_flag(argv, &i, "--json")) {
            json = true;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("phantom", "unknown option '%s'", argv[i]);
        } else if (!name) {
            name = argv[i];
        } else {
            return cli_usage("phantom", "give one phantom name");
        }
    }
    PhantomKind k = phantom_from_name(name);
    if (k == PHANTOM_COUNT) {
        return cli_usage("phantom", "'%s' is not sphere, torus, shepp-logan or ramp",
                         name ? name : "");
    }
    if (!out || !vio_is_volume_name(out)) {
        return cli_usage("phantom", "give -o FILE ending in .nii, .nii.gz, .hdr, .mha or .mhd");
    }
    if (size < 2 || size > 1024) {
        return cli_usage("phantom", "--size %ld is out of range (2..1024)", size);
    }
    Err e;
    err_clear(&e);
    Vol *vol;
    PhantomInfo info;
    if (phantom_make(&vol, k, (int)size, spacing, &info, &e)) {
        return cli_fail(&e);
    }
    int rc = vio_write(out, vol, &e) ? cli_fail(&e) : CLI_OK;
    if (rc == CLI_OK && json) {
        printf("{\"phantom\": \"%s\", \"size\": %ld, \"spacing\": %.9g, \"file\": ",
               phantom_name(k), size, spacing);
        cli_json_str(stdout, out);
        printf(", \"level\": %.9g, \"area_mm2\": %.9g, \"volume_mm3\": %.9g, "
               "\"radius_mm\": [%.9g, %.9g]}\n", info.level, info.area_mm2, info.volume_mm3,
               info.radius_mm[0], info.radius_mm[1]);
    }
    vol_unref(vol);
    return rc;
}
