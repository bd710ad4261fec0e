/* cmd_ops.c - `anamica ops [--json]` and `anamica completion bash|zsh`: the
 * operation table as data, and shell completion made from it. */
#include "../ops/op.h"
#include "cli.h"

CLI_COMMAND(ops)
{
    if (op_flag(a, "json")) {
        op_json(stdout);
        return CLI_OK;
    }
    for (int i = 0; i < op_table_n; i++) {
        char name[80];
        printf("%-18s %s%s\n", op_cli_name(op_table[i], name, sizeof name), op_table[i]->summary,
               (op_table[i]->flags & OP_UI) ? " (viewer)" : "");
    }
    return CLI_OK;
}

CLI_COMMAND(completion)
{
    Err e;
    err_clear(&e);
    if (op_completion(stdout, a->pos[0], &e)) {
        return cli_usage("completion", "%s", e.msg);
    }
    return CLI_OK;
}
