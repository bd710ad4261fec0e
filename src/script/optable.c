/* optable.c - the menu scripts' view of the operation table (src/ops): each
 * Op becomes a MenuOp with the fields a dialog may show (command-line-only
 * fields left out). */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "../ops/op.h"
#include "optable.h"

static OpTable table;
static pthread_once_t table_once = PTHREAD_ONCE_INIT;

static MenuFieldKind
menu_kind(OpFieldKind k)
{
    switch (k) {
    case OPF_NUMBER:
    case OPF_INTEGER:
        return MENU_FIELD_NUMBER;
    case OPF_CHOICE:
    case OPF_FLAG:
        return MENU_FIELD_CHOICE;
    case OPF_POINT:
        return MENU_FIELD_POINT;
    case OPF_ROI:
        return MENU_FIELD_ROI;
    case OPF_PATH:
        return MENU_FIELD_FILE;
    default:
        return MENU_FIELD_TEXT;
    }
}

static void
table_build(void)
{
    int cap = op_table_n;
    MenuOp *ops = calloc((size_t)cap, sizeof *ops);
    if (!ops) {
        return; /* no table: every menu script fails to check, with a message */
    }
    int n = 0;
    for (int i = 0; i < op_table_n; i++) {
        const Op *op = op_table[i];
        MenuOpField *f = calloc((size_t)op->n_fields + 1, sizeof *f);
        int nf = 0;
        for (int k = 0; f && k < op->n_fields; k++) {
            const OpField *of = &op->fields[k];
            if (of->flags & OPF_CLI) {
                continue;
            }
            bool flag = of->kind == OPF_FLAG;
            f[nf++] = (MenuOpField){
                .name = of->name,
                .kind = menu_kind(of->kind),
                .min = of->min,
                .max = of->max,
                .integer = of->kind == OPF_INTEGER,
                .choices = flag ? "no|yes" : of->choices,
                .def = flag ? "no" : of->def,
                .help = of->help,
                .step = of->step,
            };
        }
        ops[n++] = (MenuOp){ op->name, op->summary, f, nf };
    }
    table.ops = ops;
    table.n = n;
}

const OpTable *
optable_get(void)
{
    pthread_once(&table_once, table_build);
    return &table;
}
