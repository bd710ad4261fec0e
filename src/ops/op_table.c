/* op_table.c - the registry: every OP_DECLARE(name) in src/ops/op_*.c, listed
 * by the Makefile into ops.inc, in file-name order. */
#include <stdio.h>
#include <string.h>

#include "op.h"

#define OP_ENTRY(name) extern const Op opdecl_##name;
#include "ops.inc"
#undef OP_ENTRY

const Op *const op_table[] = {
#define OP_ENTRY(name) &opdecl_##name,
#include "ops.inc"
#undef OP_ENTRY
};
const int op_table_n = (int)(sizeof op_table / sizeof op_table[0]);

const Op *
op_find(const char *name)
{
    for (int i = 0; i < op_table_n; i++) {
        if (strcmp(op_table[i]->name, name) == 0) {
            return op_table[i];
        }
    }
    return NULL;
}

const Op *
op_find_argv(int argc, char **argv, int *used)
{
    if (argc >= 2 && argv[1][0] != '-') {
        char two[96];
        snprintf(two, sizeof two, "%s_%s", argv[0], argv[1]);
        const Op *op = op_find(two);
        if (op && (op->flags & OP_SUBCMD)) {
            *used = 2;
            return op;
        }
    }
    const Op *op = argc >= 1 ? op_find(argv[0]) : NULL;
    *used = 1;
    return op && !(op->flags & OP_UI) ? op : NULL;
}

const char *
op_cli_name(const Op *op, char *buf, size_t len)
{
    snprintf(buf, len, "%s", op->name);
    char *u = strchr(buf, '_');
    if (u && (op->flags & OP_SUBCMD)) {
        *u = ' ';
    }
    return buf;
}

const char *
op_kind_name(OpFieldKind k)
{
    static const char *const names[OPF_KIND_COUNT] = {
        "number", "integer", "choice", "flag", "point", "points", "roi", "range", "text", "path",
    };
    return (unsigned)k < OPF_KIND_COUNT ? names[k] : "?";
}

const char *
op_res_name(OpResKind k)
{
    static const char *const names[] = { "image", "volume", "mesh", "plot", "measures", "text",
                                         "none", "frames" };
    return (unsigned)k <= OPR_FRAMES ? names[k] : "?";
}

const char *
op_in_name(OpInKind k)
{
    static const char *const names[] = { "none", "image", "volume", "images" };
    return (unsigned)k <= OPI_IMAGES ? names[k] : "?";
}
