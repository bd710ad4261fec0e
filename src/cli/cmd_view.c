/* cmd_view.c - `anamica view [FILE]`: the TUI (its options: src/ops/op_commands.c). */
#include <unistd.h>

#include "../ui/ui.h"
#include "cli.h"

CLI_COMMAND(view)
{
    UiOpts o = { NULL, UI_GFX_COUNT, NULL, NULL, NULL };
    o.path = a->n_pos > 0 ? a->pos[0] : NULL;
    if (op_has(a, "graphics")) {
        o.gfx = ui_gfx_from_name(op_str(a, "graphics"));
    }
    o.journal = op_str(a, "journal");
    o.results = op_str(a, "results");
    o.keymap = op_str(a, "keymap");
    if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
        fprintf(stderr, "anamica: the viewer needs a terminal; for scripts use the batch "
                "commands (anamica --help)\n");
        return CLI_ERROR;
    }
    return ui_run(&o);
}
