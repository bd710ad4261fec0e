/* cmd_measure.c - bare `anamica measure [--help]`: the sub-commands (each
 * `measure NAME` is an operation of the table, run by cli_op.c); main.c
 * reaches this only when no sub-command of the table matched. */
#include <string.h>

#include "../ops/op.h"
#include "cli.h"

CLI_COMMAND(measure, "areas, volumes (stacked contours, voxels), distances and angles in mm")
{
    bool help = argc >= 2 && cli_is_help(argv[1]);
    if (!help) {
        return cli_usage("measure", argc < 2 ? "give a measure: area, volume, voxels, distance, "
                         "angle" : "unknown measure '%s' (area, volume, voxels, distance, "
                         "angle)", argc < 2 ? "" : argv[1]);
    }
    for (int i = 0; i < op_table_n; i++) {
        if (strncmp(op_table[i]->name, "measure_", 8) == 0) {
            op_help(stdout, op_table[i]);
            printf("\n");
        }
    }
    return CLI_OK;
}
