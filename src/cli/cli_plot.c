/* cli_plot.c - plot results on the command line. */
#include "cli.h"
#include "cli_op.h"

int
cli_emit_plot(const OpArgs *a, const OpResult *res)
{
    return cli_emit_measures(a, res);
}
