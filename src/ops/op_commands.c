/* op_commands.c - the command line's own commands: the viewer, the demo, the
 * menu checker and the table's own outputs.  Declared here like every other
 * operation, so that their parsing, --help, completion and the man page come
 * from the table; they have no run function (OP_CMD): src/cli/cmd_NAME.c
 * does each with the parsed arguments. */
#include "op.h"

#define N(a) ((int)(sizeof a / sizeof a[0]))

static const OpField f_view[] = {
    { .name = "graphics", .kind = OPF_CHOICE, .choices = "sixel|cells|none",
      .rule = "what the terminal answers to the probe",
      .help = "how images are drawn: sixel, coloured half-block cells, or not at all" },
    { .name = "journal", .kind = OPF_PATH,
      .help = "append every operation as an anamica command line that replays in batch" },
    { .name = "results", .kind = OPF_PATH,
      .help = "keep what each journalled operation showed in this folder, under the names "
              "its journal line writes (numbers in measures.txt), to check a replay against" },
    { .name = "keymap", .kind = OPF_TEXT, .def = "anamica",
      .help = "the menu script: anamica, vi, or a FILE.menu (a copy in ~/.config/anamica/ "
              "overrides the shipped one)" },
};

OP_DECLARE(view) = {
    .name = "view",
    .summary = "the interactive viewer (the TUI) on a scan",
    .usage = "[FILE]",
    .details = "Axial, coronal and sagittal views with a linked crosshair, result windows,\n"
               "inline images (also `anamica FILE`).  F10 opens the menus, F5 the focused\n"
               "window's pop-up menu, ? lists the keys in force, : takes any command line of\n"
               "the operations and runs it on the focused image or volume.",
    .fields = f_view,
    .n_fields = N(f_view),
    .res = OPR_NONE,
    .flags = OP_CMD | OP_NOUI,
    .min_pos = 0,
    .max_pos = 1,
};

static const OpField f_demo[] = {
    { .name = "out", .kind = OPF_PATH, .def = "build/demo",
      .help = "the folder the three PNGs are written to" },
    { .name = "text", .kind = OPF_FLAG,
      .help = "show character cells even where the terminal draws sixel" },
};

OP_DECLARE(demo) = {
    .name = "demo",
    .summary = "slices of the bundled sample, written as PNG and shown inline",
    .usage = "[FILE]",
    .details = "Writes DIR/axial.png, coronal.png and sagittal.png from FILE (default\n"
               "samples/ch2.nii.gz) and shows them in the terminal.",
    .fields = f_demo,
    .n_fields = N(f_demo),
    .res = OPR_NONE,
    .flags = OP_CMD | OP_NOUI,
    .min_pos = 0,
    .max_pos = 1,
};

static const OpField f_check_menu[] = {
    { .name = "dump", .kind = OPF_FLAG,
      .help = "print each clean script in canonical form (comments dropped, every value "
              "explicit)" },
};

OP_DECLARE(check_menu) = {
    .name = "check_menu",
    .summary = "check TUI menu/keymap scripts; print every error as file:line:col",
    .usage = "FILE...",
    .details = "Checks menu and keymap scripts (keymaps/anamica.menu, keymaps/vi.menu, or a\n"
               "copy in ~/.config/anamica/) against the operation table.  Exits 1 when any\n"
               "file has errors.  The format: doc/menu.md.",
    .fields = f_check_menu,
    .n_fields = N(f_check_menu),
    .res = OPR_NONE,
    .flags = OP_CMD | OP_NOUI,
    .min_pos = 1,
    .max_pos = OP_MAX_POS,
};

static const OpField f_ops[] = {
    { .name = "json", .kind = OPF_FLAG,
      .help = "each operation with its typed fields (name, option, kind, unit, range, "
              "default, help)" },
};

OP_DECLARE(ops) = {
    .name = "ops",
    .summary = "every operation with its typed fields (--json)",
    .fields = f_ops,
    .n_fields = N(f_ops),
    .res = OPR_NONE,
    .flags = OP_CMD | OP_NOUI,
    .min_pos = 0,
    .max_pos = 0,
};

OP_DECLARE(completion) = {
    .name = "completion",
    .summary = "shell completion of commands, options and values: bash or zsh",
    .usage = "bash|zsh",
    .details = "Prints a completion script: eval \"$(anamica completion bash)\".",
    .res = OPR_NONE,
    .flags = OP_CMD | OP_NOUI,
    .min_pos = 1,
    .max_pos = 1,
};
