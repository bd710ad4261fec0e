/* cmd_ops.c - `anamica ops --json` and `anamica completion bash|zsh`: the
 * operation table as data, and shell completion made from it. */
#include <string.h>

#include "../ops/op.h"
#include "cli.h"

CLI_COMMAND(ops, "every operation with its typed fields (--json)")
{
    bool json = false;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            printf("usage: anamica ops [--json]\n\nLists every operation; --json gives each "
                   "with its fields (name, option,\nkind, unit, range, default, help).\n");
            return CLI_OK;
        } else if (strcmp(argv[i], "--json") == 0) {
            json = true;
        } else {
            return cli_usage("ops", "unknown option '%s'", argv[i]);
        }
    }
    if (json) {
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

CLI_COMMAND(completion, "shell completion of commands, options and values: bash or zsh")
{
    if (argc != 2 || cli_is_help(argv[1])) {
        printf("usage: anamica completion bash|zsh\n\n"
               "Prints a completion script: eval \"$(anamica completion bash)\".\n");
        return argc == 2 ? CLI_OK : CLI_USAGE;
    }
    Err e;
    err_clear(&e);
    if (op_completion(stdout, argv[1], &e)) {
        return cli_usage("completion", "%s", e.msg);
    }
    return CLI_OK;
}
