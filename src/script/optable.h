/* optable.h - the operation table (src/ops/op.h) in the shape the menu
 * scripts are checked against.
 *
 * Layer: script, over ops.  Each MenuOp (menu.h) is one Op: its name, its
 * summary and the fields a dialog form may show (command-line-only fields
 * left out), with their kinds, ranges, steps, defaults and help copied from
 * the Op, so a menu item, a form and a command line say the same thing in the
 * same words.  The TUI hands this table to menu_parse(); `anamica check_menu`
 * checks scripts against it.  Nothing is declared here: an operation is added
 * in src/ops (doc/design.md).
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
