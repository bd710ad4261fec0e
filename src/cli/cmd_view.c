/* cmd_view.c - `anamica view [FILE] [--graphics sixel|cells|none]`: the TUI. */
#include <string.h>
#include <unistd.h>

#include "../ui/ui.h"
#include "cli.h"

CLI_COMMAND(view, "the interactive viewer (the TUI) on a scan")
{
    UiOpts o = { NULL, UI_GFX_COUNT, NULL, NULL, NULL };
    const char *v;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            printf("usage: anamica view [FILE] [--graphics sixel|cells|none] [--journal FILE]\n"
                   "                   [--keymap anamica|vi|FILE.menu] [--results DIR]\n"
                   "       anamica [--graphics ...] FILE\n\n"
                   "The interactive viewer: axial, coronal and sagittal views of FILE with a\n"
                   "linked crosshair, result windows, inline images.  --graphics overrides\n"
                   "what the terminal probe found.  --journal appends every operation as an\n"
                   "anamica command line, to rerun in batch.  --keymap picks the menu script\n"
                   "(the user's ~/.config/anamica/NAME.menu overrides the shipped one).\n"
                   "--results DIR keeps what each journalled operation showed in DIR, under\n"
                   "the names its journal line writes (images, renders) or in measures.txt\n"
                   "(numbers), to check a replay of the journal against.\n"
                   "F10 opens the menus; ? lists the keys.\n");
            return CLI_OK;
        } else if (cli_opt(argv, argc, &i, "--graphics", &v)) {
            o.gfx = ui_gfx_from_name(v);
            if (o.gfx == UI_GFX_COUNT) {
                return cli_usage("view", "--graphics '%s' is not sixel, cells or none",
                                 v ? v : "");
            }
        } else if (cli_opt(argv, argc, &i, "--journal", &v)) {
            o.journal = v;
        } else if (cli_opt(argv, argc, &i, "--results", &v)) {
            o.results = v;
        } else if (cli_opt(argv, argc, &i, "--keymap", &v)) {
            o.keymap = v;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("view", "unknown option '%s'", argv[i]);
        } else {
            o.path = argv[i];
        }
    }
    if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
        fprintf(stderr, "anamica: the viewer needs a terminal; for scripts use the batch "
                "commands (anamica --help)\n");
        return CLI_ERROR;
    }
    return ui_run(&o);
}
