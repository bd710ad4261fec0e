/* op_parse.c - a command line into an operation's arguments, strictly: every
 * option is a field of the table, every value is checked against it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "op.h"

/* The field argv[i] names ("--sigma", "--sigma=2", "-o"), or -1; *inl gets
 * the value after '=' when there is one. */
static int
field_of(const OpArgs *a, const char *arg, const char **inl)
{
    *inl = NULL;
    if (arg[0] == '-' && arg[1] && arg[1] != '-' && !arg[2]) {
        for (int i = 0; i < a->n; i++) {
            if (a->f[i]->short_opt == arg[1]) {
                return i;
            }
        }
        return -1;
    }
    if (strncmp(arg, "--", 2) != 0) {
        return -1;
    }
    char name[64];
    const char *eq = strchr(arg, '=');
    size_t len = eq ? (size_t)(eq - arg - 2) : strlen(arg + 2);
    if (len == 0 || len >= sizeof name) {
        return -1;
    }
    memcpy(name, arg + 2, len);
    name[len] = '\0';
    if (eq) {
        *inl = eq + 1;
    }
    return op_args_find(a, name);
}

int
op_parse(OpArgs *a, const Op *op, int argc, char **argv, bool *help, Err *e)
{
    int rc = op_parse_opts(a, op, argc, argv, help, e);
    return rc || *help ? rc : op_args_complete(a, e);
}

int
op_parse_opts(OpArgs *a, const Op *op, int argc, char **argv, bool *help, Err *e)
{
    op_args_init(a, op);
    *help = false;
    bool opts_done = false, seen[OP_MAX_FIELDS] = { false };
    for (int i = 1; i < argc; i++) {
        const char *arg = argv[i];
        if (!opts_done && (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0)) {
            *help = true;
            return ERR_OK;
        }
        if (!opts_done && strcmp(arg, "--") == 0) {
            opts_done = true;
            continue;
        }
        if (opts_done || arg[0] != '-' || arg[1] == '\0') {
            int rc = op_args_pos(a, arg, e);
            if (rc) {
                return rc;
            }
            continue;
        }
        const char *val;
        int k = field_of(a, arg, &val);
        if (k < 0) {
            return err_set(e, ERR_USAGE, "unknown option '%s'", arg);
        }
        const OpField *f = a->f[k];
        if (f->kind == OPF_FLAG) {
            if (val) {
                return err_set(e, ERR_USAGE, "--%s takes no value", f->name);
            }
            val = "yes";
        } else if (!val) {
            if (i + 1 >= argc) {
                return err_set(e, ERR_USAGE, "--%s needs a value", f->name);
            }
            val = argv[++i];
        }
        if (!val[0]) {
            return err_set(e, ERR_USAGE, "--%s: the value is empty", f->name);
        }
        /* given again: an OPF_MULTI field adds the value (joined by ';'); for
         * any other a second value would silently replace the first */
        char *joined = NULL;
        if (seen[k] && f->kind != OPF_FLAG) {
            if (!(f->flags & OPF_MULTI)) {
                return err_set(e, ERR_USAGE, "--%s given twice", f->name);
            }
            const char *old = a->val[k].text ? a->val[k].text : "";
            size_t n = strlen(old) + strlen(val) + 2;
            if (!(joined = malloc(n))) {
                return err_set(e, ERR_NOMEM, "out of memory");
            }
            snprintf(joined, n, "%s;%s", old, val);
        }
        seen[k] = true;
        int rc = op_args_set(a, f->name, joined ? joined : val, e);
        free(joined);
        if (rc) {
            return rc;
        }
    }
    return ERR_OK;
}
