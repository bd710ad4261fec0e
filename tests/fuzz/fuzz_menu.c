/* fuzz_menu.c - libFuzzer target: menu_parse against anamica's operation
 * table.  A script either parses or fails with errors; one that parses must
 * round-trip (menu.h: parse(dump(m)) equals m, and the second dump is the
 * same text).  The script has no file name, so `include` is an error rather
 * than a read of whatever file the input names (why: runs stay reproducible).
 * Built by tests/fuzz/run.sh. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/err.h"
#include "script/menu.h"
#include "script/optable.h"
#include "fuzz_tmp.h"

FUZZ_INIT_LIMIT

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    Menu *m = NULL;
    MenuErrors errs = { 0 };
    Err e = { 0 };
    int rc = menu_parse(&m, (const char *)data, size, NULL, optable_ops, optable_n_ops, &errs,
                        &e);
    if (rc != ERR_OK) {
        if (m || e.msg[0] == 0) {
            abort();
        }
        menu_errors_free(&errs);
        return 0;
    }
    size_t n1 = 0, n2 = 0;
    char *d1 = menu_dump(m, &n1, &e);
    if (!d1) {
        abort();
    }
    Menu *m2 = NULL;
    MenuErrors errs2 = { 0 };
    if (menu_parse(&m2, d1, n1, NULL, optable_ops, optable_n_ops, &errs2, &e) != ERR_OK) {
        abort();
    }
    if (!menu_equal(m, m2)) {
        abort();
    }
    char *d2 = menu_dump(m2, &n2, &e);
    if (!d2 || n1 != n2 || memcmp(d1, d2, n1) != 0) {
        abort();
    }
    free(d1);
    free(d2);
    menu_free(m);
    menu_free(m2);
    menu_errors_free(&errs);
    menu_errors_free(&errs2);
    return 0;
}
