/* cli_mesh.c - mesh results on the command line: -o OUT.ply|.stl|.obj. */
#include "../io/meshio.h"
#include "cli.h"
#include "cli_op.h"

int
cli_emit_mesh(const OpArgs *a, const OpResult *res)
{
    Err e;
    err_clear(&e);
    const char *out = op_str(a, "output");
    if (out && meshio_write(out, &res->mesh, &e)) {
        return cli_fail(&e);
    }
    return cli_emit_measures(a, res);
}
