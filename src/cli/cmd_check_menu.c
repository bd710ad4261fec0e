/* cmd_check_menu.c - `anamica check_menu FILE... [--dump]`: validate menu scripts. */
#include <stdlib.h>
#include <string.h>

#include "../script/menu.h"
#include "../script/optable.h"
#include "cli.h"

CLI_COMMAND(check_menu)
{
    bool dump = op_flag(a, "dump");
    int n = a->n_pos;
    char *const *files = a->pos;
    int status = CLI_OK;
    for (int f = 0; f < n; f++) {
        MenuErrors errs;
        memset(&errs, 0, sizeof errs);
        Menu *m = NULL;
        Err e;
        err_clear(&e);
        int rc = menu_load(&m, files[f], optable_ops, optable_n_ops, &errs, &e);
        if (rc) {
            status = CLI_ERROR;
            if (errs.n == 0) {
                fprintf(stderr, "anamica: %s\n", e.msg);
            }
            for (int i = 0; i < errs.n; i++) {
                fprintf(stderr, "%s\n", errs.v[i].text);
            }
            menu_errors_free(&errs);
            continue;
        }
        if (dump) {
            size_t len;
            char *text = menu_dump(m, &len, &e);
            if (!text) {
                menu_free(m);
                return cli_fail(&e);
            }
            fwrite(text, 1, len, stdout);
            free(text);
        } else {
            int items = 0;
            for (int i = 0; i < m->n_entries; i++) {
                items += m->entries[i].kind == MENU_ITEM;
            }
            printf("%s: ok (%d items, %d forms, %d bindings)\n", files[f], items, m->n_forms,
                   m->n_binds);
        }
        menu_free(m);
    }
    return status;
}
