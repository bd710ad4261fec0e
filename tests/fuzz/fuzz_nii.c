/* fuzz_nii.c - libFuzzer target: nii_read on hostile bytes.  A read must
 * either fail with an error message or give a volume whose samples can all
 * be touched.  Built by tests/fuzz/run.sh. */
#include <stdint.h>
#include <stdlib.h>

#include "core/err.h"
#include "core/vol.h"
#include "io/nii.h"
#include "fuzz_tmp.h"

FUZZ_INIT_LIMIT

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *p = fuzz_tmp_write(0, ".nii", data, size);
    Err e = { 0 };
    Vol *v = NULL;
    int rc = nii_read(&v, p, 0, &e);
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
