/* optable.h - anamica's table of operations: the single source for menus,
 * dialog forms, key bindings, command-line options and help.
 *
 * Layer: script, over ops (src/ops/op.h is the one table; this gives it the
 * shape menu.c checks scripts against).  Each MenuOp (menu.h) is one thing a user can do: its name is
 * the CLI subcommand where one exists (filter, calc, slice, ...) and each
 * field's name is that command's option without "--", so a menu item, a form
 * and a command line say the same thing in the same words; UI-only
 * operations (quit, jobs, move, ...) have no CLI command.  The TUI hands this
 * table to menu_parse(); `anamica check_menu` checks scripts against it.
 *
 * To add an operation: append a MenuOp (fields with kind, range, default and
 * a one-line help).  Choices are "a|b|c"; flags are choices "no|yes".
 */
#ifndef ANAMICA_OPTABLE_H
#define ANAMICA_OPTABLE_H

#include "menu.h"

typedef struct OpTable {
    const MenuOp *ops;
    int n;
} OpTable;

/* Built once, on first use, from src/ops' table; never freed. */
const OpTable *optable_get(void);
#define optable_ops (optable_get()->ops)
#define optable_n_ops (optable_get()->n)

#endif
