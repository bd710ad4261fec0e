/* main.c - `anamica SUBCOMMAND [options]`: dispatch and global help. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/alloc.h"
#include "cli.h"

int cmd_info(int argc, char **argv);
int cmd_slice(int argc, char **argv);
int cmd_convert(int argc, char **argv);
int cmd_phantom(int argc, char **argv);
int cmd_demo(int argc, char **argv);

const CliCmd cli_cmds[] = {
    { "info", cmd_info, "dimensions, spacing, datatype, range and orientation of a scan" },
    { "slice", cmd_slice, "an orthogonal slice (axial, coronal, sagittal) as PNG or sixel" },
    { "convert", cmd_convert, "convert between volume formats (NIfTI, MetaImage)" },
    { "phantom", cmd_phantom, "synthetic volumes with exact answers (sphere, torus, ...)" },
    { "demo", cmd_demo, "slices of the bundled sample, written as PNG and shown inline" },
};
const int cli_n_cmds = (int)(sizeof cli_cmds / sizeof cli_cmds[0]);

#define ANAMICA_VERSION "0.1.0"

static void
main_help(FILE *fp)
{
    fprintf(fp, "anamica %s - view and measure 3-D medical scans from a terminal\n\n"
            "usage: anamica COMMAND [options] ...\n\ncommands:\n", ANAMICA_VERSION);
    for (int i = 0; i < cli_n_cmds; i++) {
        fprintf(fp, "  %-9s %s\n", cli_cmds[i].name, cli_cmds[i].summary);
    }
    fprintf(fp, "\n'anamica COMMAND --help' describes a command.  Exit status: 0 success, "
            "1 error, 2 usage error.\nEnvironment: ANAMICA_MEM_LIMIT (bytes, or 512M, 8G) caps "
            "the memory one volume may take.\n");
}

int
main(int argc, char **argv)
{
    /* Keep the command line for the tEXt chunk of every PNG written. */
    static char line[4096];
    size_t n = 0;
    for (int i = 0; i < argc && n + 2 < sizeof line; i++) {
        int w = snprintf(line + n, sizeof line - n, "%s%s", i ? " " : "", argv[i]);
        n += w > 0 ? (size_t)w : 0;
    }
    cli_cmdline = line;
    if (argc < 2) {
        main_help(stderr);
        return CLI_USAGE;
    }
    if (cli_is_help(argv[1]) || strcmp(argv[1], "help") == 0) {
        main_help(stdout);
        return CLI_OK;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("anamica %s\n", ANAMICA_VERSION);
        return CLI_OK;
    }
    for (int i = 0; i < cli_n_cmds; i++) {
        if (strcmp(argv[1], cli_cmds[i].name) == 0) {
            return cli_cmds[i].run(argc - 1, argv + 1);
        }
    }
    fprintf(stderr, "anamica: unknown command '%s'\ntry 'anamica --help'\n", argv[1]);
    return CLI_USAGE;
}
