/* fuzz_raw.c - libFuzzer target: the raw-volume flags.  The input is five
 * text lines (dims, type, endian, spacing, skip; an empty line = flag not
 * given) followed by the data bytes; raw_spec_parse checks the flags and
 * raw_read reads the data with them.  Built by tests/fuzz/run.sh. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/err.h"
#include "core/vol.h"
#include "io/raw.h"
#include "fuzz_tmp.h"

#define FUZZ_RAW_FLAG 128

FUZZ_INIT_LIMIT

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char flag[5][FUZZ_RAW_FLAG];
    const char *arg[5];
    size_t at = 0;
    for (int k = 0; k < 5; k++) {
        size_t n = 0;
        while (at < size && data[at] != '\n') {
            if (n + 1 < FUZZ_RAW_FLAG) {
                flag[k][n++] = (char)data[at];
            }
            at++;
        }
        if (at < size) {
            at++;
        }
        flag[k][n] = 0;
        arg[k] = (n > 0 || k == 0) ? flag[k] : NULL;
    }
    RawSpec spec;
    Err e = { 0 };
    if (raw_spec_parse(&spec, arg[0], arg[1], arg[2], arg[3], arg[4], &e) != ERR_OK) {
        if (e.msg[0] == 0) {
            abort();
        }
        return 0;
    }
    const char *p = fuzz_tmp_write(0, ".raw", data + at, size - at);
    Vol *v = NULL;
    int rc = raw_read(&v, p, &spec, &e);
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
