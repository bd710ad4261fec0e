/* cmd_rehearse.c - `anamica rehearse FILE --entry X,Y,Z --target X,Y,Z --rect W,H
 * [--steps N] -o FRAMES_PREFIX [--json]`: surgery rehearsal, the same code as
 * `anamica render --rehearse` (one implementation, two names). */
#include <string.h>

#include "../core/alloc.h"
#include "cli.h"

int cmd_render(int argc, char **argv); /* cmd_render.c */

CLI_COMMAND(rehearse, "surgery rehearsal: a channel cut in steps from an entry to a target")
{
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            printf("usage: anamica rehearse FILE --entry X,Y,Z --target X,Y,Z --rect W,H\n"
                   "                        [--steps N] [--json] -o FRAMES_PREFIX\n\n"
                   "The same as 'anamica render FILE --rehearse ...' (see its --help): a\n"
                   "rectangular channel W x H mm oriented along entry -> target, deepened in N\n"
                   "steps from the skin to the target, one rendered frame per step written as\n"
                   "FRAMES_PREFIX_001.png ...; each step's depth and the intensity profile\n"
                   "along the path (mm) are printed.  Animated PNG output is not available:\n"
                   "give a prefix.\n");
            return CLI_OK;
        }
        size_t n = strlen(argv[i]);
        if (n > 5 && strcmp(argv[i] + n - 5, ".apng") == 0) {
            return cli_usage("rehearse", "animated PNG is not written yet; give a frame prefix "
                             "(frames PREFIX_001.png, ...)");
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
