/* fuzz_npy.c - libFuzzer target: npy_read on hostile .npy files and, when the
 * input starts like a zip ("PK"), .npz archives.  Built by tests/fuzz/run.sh. */
#include <stdint.h>
#include <stdlib.h>

#include "core/err.h"
#include "core/vol.h"
#include "io/npy.h"
#include "fuzz_tmp.h"

FUZZ_INIT_LIMIT

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    int zip = size >= 2 && data[0] == 'P' && data[1] == 'K';
    const char *p = fuzz_tmp_write(0, zip ? ".npz" : ".npy", data, size);
    Err e = { 0 };
    Vol *v = NULL;
    int rc = npy_read(&v, p, NULL, &e);
    if (rc == ERR_OK) {
        if (!v) {
            abort();
        }
        fuzz_touch(v);
    } else if (v || e.msg[0] == 0) {
        abort();
    }
    vol_unref(v);
    return 0;
}
