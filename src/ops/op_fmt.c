/* op_fmt.c - arguments back to a command line (the journal): what was given,
 * quoted for sh, so that the line replays to the same arguments. */
#include <stdlib.h>
#include <string.h>

#include "op.h"
#include "op_groups.h"

static void
put(char *buf, size_t len, size_t *n, const char *s)
{
    size_t k = strlen(s);
    if (*n + k + 1 <= len) {
        memcpy(buf + *n, s, k + 1);
    }
    *n += k; /* past len: the caller sees the overflow */
}

void
op_quote(char *buf, size_t len, size_t *n, const char *s)
{
    bool plain = s[0] != '\0';
    for (const char *c = s; *c; c++) {
        if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_@%+=:,./-",
                    *c)) {
            plain = false;
        }
    }
    if (plain) {
        put(buf, len, n, s);
        return;
    }
    put(buf, len, n, "'");
    for (const char *c = s; *c; c++) {
        char one[2] = { *c, '\0' };
        put(buf, len, n, *c == '\'' ? "'\\''" : one);
    }
    put(buf, len, n, "'");
}

char *
op_format(const OpArgs *a, Err *e)
{
    size_t len = 256;
    for (int i = 0; i < a->n; i++) {
        len += (a->val[i].text ? strlen(a->val[i].text) * 4 : 0) + 80;
    }
    for (int i = 0; i < a->n_pos; i++) {
        len += strlen(a->pos[i]) * 4 + 4;
    }
    char *buf = malloc(len);
    if (!buf) {
        err_set(e, ERR_NOMEM, "out of memory");
        return NULL;
    }
    size_t n = 0;
    char name[80];
    put(buf, len, &n, "anamica ");
    put(buf, len, &n, op_cli_name(a->op, name, sizeof name));
    /* an argument that starts with '-' would read as an option (a calc
     * expression '-a'): then every argument goes last, after "--" */
    bool dash = false;
    for (int i = 0; i < a->n_pos; i++) {
        dash = dash || (a->pos[i][0] == '-' && a->pos[i][1]);
    }
    for (int i = 0; i < a->n_pos && !dash; i++) {
        put(buf, len, &n, " ");
        op_quote(buf, len, &n, a->pos[i]);
    }
    /* the input's options next to it, then the op's own, then the output's */
    for (int k = 0; k < 3 * a->n; k++) {
        int pass = k / a->n, i = k % a->n;
        const OpField *f = a->f[i];
        const OpVal *v = &a->val[i];
        const char *g = op_field_group(f);
        int want = !g ? 1 : strcmp(g, "output") == 0 ? 2 : 0;
        if (want != pass || !v->set || (f->flags & OPF_NOFMT)) {
            continue;
        }
        if (f->kind == OPF_FLAG) {
            if (v->num != 0) {
                put(buf, len, &n, " --");
                put(buf, len, &n, f->name);
            }
            continue;
        }
        if (f->short_opt) {
            snprintf(name, sizeof name, " -%c ", f->short_opt);
        } else {
            snprintf(name, sizeof name, " --%s ", f->name);
        }
        if (!(f->flags & OPF_MULTI)) {
            put(buf, len, &n, name);
            op_quote(buf, len, &n, v->text);
            continue;
        }
        /* each value its own option again: --cut A --cut B */
        for (const char *p = v->text; *p;) {
            size_t l = strcspn(p, ";");
            char *one = strndup(p, l);
            if (!one) {
                free(buf);
                err_set(e, ERR_NOMEM, "out of memory");
                return NULL;
            }
            if (l > 0) {
                put(buf, len, &n, name);
                op_quote(buf, len, &n, one);
            }
            free(one);
            p += l + (p[l] == ';');
        }
    }
    if (dash) {
        put(buf, len, &n, " --");
    }
    for (int i = 0; i < a->n_pos && dash; i++) {
        put(buf, len, &n, " ");
        op_quote(buf, len, &n, a->pos[i]);
    }
    if (n >= len) {
        free(buf);
        err_set(e, ERR_RANGE, "the command line is too long");
        return NULL;
    }
    return buf;
}
