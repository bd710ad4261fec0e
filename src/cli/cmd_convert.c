/* cmd_convert.c - `anamica convert IN OUT`. */
#include <string.h>

#include "cli.h"

CLI_COMMAND(convert, "convert between volume formats (NIfTI, MetaImage)")
{
    CliInput in;
    memset(&in, 0, sizeof in);
    const char *names[2] = { NULL, NULL };
    int n = 0;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            printf("usage: anamica convert IN OUT [input options]\n\n"
                   "Reads any scan anamica reads and writes it as NIfTI (.nii, .nii.gz,\n"
                   ".hdr/.img) or MetaImage (.mha, .mhd + .raw), keeping the datatype, the\n"
                   "samples bit for bit, the value scaling and the orientation.  MetaImage\n"
                   "has no value scaling: scaled volumes are written as float there.\n\n%s",
                   cli_input_help);
            return CLI_OK;
        } else if (cli_input_opt(&in, argv, argc, &i)) {
            continue;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("convert", "unknown option '%s'", argv[i]);
        } else if (n < 2) {
            names[n++] = argv[i];
        } else {
            return cli_usage("convert", "too many file names (give IN and OUT)");
        }
    }
    if (n != 2) {
        return cli_usage("convert", "give an input and an output file");
    }
    if (!vio_is_volume_name(names[1])) {
        return cli_usage("convert", "%s: the output must end in .nii, .nii.gz, .hdr, .mha or "
                         ".mhd", names[1]);
    }
    in.paths[0] = names[0];
    in.n_paths = 1;
    Vol *v;
    int rc = cli_input_load(&in, &v);
    if (rc) {
        return rc;
    }
    Err e;
    err_clear(&e);
    rc = vio_write(names[1], v, &e) ? cli_fail(&e) : CLI_OK;
    vol_unref(v);
    return rc;
}
