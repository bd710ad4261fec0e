/* cmd_rehearse.c - `anamica rehearse FILE --entry X,Y,Z --target X,Y,Z --rect W,H
 * [--steps N] [--delay MS] [--play] -o FRAMES_PREFIX|OUT.apng [--json]`: surgery
 * rehearsal, the same code as `anamica render --rehearse` (one implementation, two names). */
#include "../core/alloc.h"
#include "cli.h"

int cmd_render(int argc, char **argv); /* cmd_render.c */

CLI_COMMAND(rehearse, "surgery rehearsal: a channel cut in steps from an entry to a target")
{
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            printf("usage: anamica rehearse FILE --entry X,Y,Z --target X,Y,Z --rect W,H\n"
                   "                        [--steps N] [--delay MS] [--play] [--json]\n"
                   "                        -o FRAMES_PREFIX|OUT.apng\n\n"
                   "The same as 'anamica render FILE --rehearse ...' (see its --help): a\n"
                   "rectangular channel W x H mm oriented along entry -> target, deepened in N\n"
                   "steps from the skin to the target, one rendered frame per step written as\n"
                   "FRAMES_PREFIX_001.png ..., or, when -o ends in .apng, as the frames of one\n"
                   "animated PNG (looping, --delay MS a frame, default 500; a viewer without\n"
                   "APNG support shows step 1).  --play then shows the frames one after\n"
                   "another in place on the terminal (sixel where it draws it, else character\n"
                   "cells); it needs standard output to be a terminal and excludes --json.\n"
                   "Each step's depth and the intensity profile along the path (mm) are\n"
                   "printed.\n");
            return CLI_OK;
        }
    }
    Err e;
    char **av = alloc_array((size_t)argc + 2, sizeof *av, "arguments", &e);
    if (!av) {
        return cli_fail(&e);
    }
    av[0] = argv[0];
    av[1] = (char *)"--rehearse";
    for (int i = 1; i < argc; i++) {
        av[i + 1] = argv[i];
    }
    av[argc + 1] = NULL;
    int rc = cmd_render(argc + 1, av);
    alloc_free(av);
    return rc;
}
