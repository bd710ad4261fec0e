/* cmd_check_menu.c - `anamica check_menu FILE... [--dump]`: validate menu scripts. */
#include <stdlib.h>
#include <string.h>

#include "../script/menu.h"
#include "../script/optable.h"
#include "cli.h"

static void
check_menu_help(void)
{
    printf("usage: anamica check_menu FILE... [--dump]\n\n"
           "Checks TUI menu/keymap scripts (keymaps/anamica.menu, keymaps/vi.menu, or a\n"
           "copy in ~/.config/anamica/) against anamica's operation table and prints\n"
           "every error as FILE:LINE:COL: message.  Exits 1 when any file has errors,\n"
           "0 when all are clean.  The format is described in doc/menu.md.\n\n"
           "  --dump   print each clean script in canonical form (comments dropped,\n"
           "           every value explicit) on stdout\n");
}

CLI_COMMAND(check_menu, "check TUI menu/keymap scripts; print every error as file:line:col")
{
    const char *files[256];
    int n = 0;
    bool dump = false;
    for (int i = 1; i < argc; i++) {
        if (cli_is_help(argv[i])) {
            check_menu_help();
            return CLI_OK;
        } else if (cli_flag(argv, &i, "--dump")) {
            dump = true;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            return cli_usage("check_menu", "unknown option '%s'", argv[i]);
        } else if (n < (int)(sizeof files / sizeof files[0])) {
            files[n++] = argv[i];
        } else {
            return cli_usage("check_menu", "too many files (at most 256)");
        }
    }
    if (n == 0) {
        return cli_usage("check_menu", "give the menu script(s) to check");
    }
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
