/* fuzz_contour.c - libFuzzer target: contour_parse (the contours file of
 * `measure volume`) on hostile JSON, from memory.  Either a clean error
 * (a message, nothing left allocated) or contours whose points all lie in
 * the one points array.  Built by tests/fuzz/run.sh. */
#include <stdint.h>
#include <stdlib.h>

#include "core/err.h"
#include "io/contour.h"
#include "fuzz_tmp.h"

FUZZ_INIT_LIMIT

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    Err e = { 0 };
    Contours ct;
    int rc = contour_parse(&ct, (const char *)data, size, "fuzz.json", &e);
    if (rc == ERR_OK) {
        if (ct.n < 1 || ct.n > CONTOUR_MAX || ct.axis < 0 || ct.axis > 2 || !ct.c) {
            abort();
        }
        size_t total = 0;
        for (int i = 0; i < ct.n; i++) {
            const ContourSlice *c = &ct.c[i];
            if (c->n < 0 || c->n > CONTOUR_MAX_ONE || (c->n && (c->xy < ct.pts
                || c->xy + 2 * (size_t)c->n > ct.pts + 2 * ct.n_pts))) {
                abort();
            }
            double s = 0;
            for (int k = 0; k < 2 * c->n; k++) {
                s += c->xy[k]; /* every point readable (the sanitizer checks) */
            }
            if (s != s && c->n) {
                abort(); /* the reader refuses non-finite numbers */
            }
            total += (size_t)c->n;
        }
        if (total != ct.n_pts) {
            abort();
        }
    } else if (e.msg[0] == 0 || ct.c || ct.pts || ct.n) {
        abort();
    }
    contour_free(&ct);
    return 0;
}
