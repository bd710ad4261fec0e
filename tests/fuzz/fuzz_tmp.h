/* fuzz_tmp.h - shared by the libFuzzer targets: the readers take paths, so
 * each input is written to one temp file per process (in /dev/shm when it
 * exists), reused for every run.  Not part of the library or `make check`. */
#ifndef ANAMICA_FUZZ_TMP_H
#define ANAMICA_FUZZ_TMP_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/alloc.h"
#include "core/vol.h"

/* Writes data to a per-process file named with suffix (".nii", ".mha"...)
 * and returns its path (static storage, one per suffix slot). */
static inline const char *
fuzz_tmp_write(int slot, const char *suffix, const uint8_t *data, size_t size)
{
    static char paths[4][256];
    char *p = paths[slot & 3];
    const char *dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    snprintf(p, sizeof paths[0], "%s/anamica_fuzz_%ld_%d%s", dir, (long)getpid(), slot, suffix);
    FILE *f = fopen(p, "wb");
    if (!f) {
        abort();
    }
    if (size > 0 && fwrite(data, 1, size, f) != size) {
        abort();
    }
    fclose(f);
    return p;
}

/* The libFuzzer entry points: every target defines TestOneInput, and most
 * Initialize as FUZZ_INIT_LIMIT (the allocation limit alone). */
int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
#define FUZZ_INIT_LIMIT                                                                         \
    int LLVMFuzzerInitialize(int *argc, char ***argv)                                           \
    {                                                                                           \
        fuzz_limit();                                                                           \
        return 0;                                                                               \
    }

/* Keep every allocation small so that libFuzzer's RSS limit measures our
 * checks, not the machine: a hostile header must be refused, not served. */
static inline void
fuzz_limit(void)
{
    alloc_limit_set((size_t)64 << 20);
}

/* Reads every sample (ASan sees any short buffer) and the float view. */
static inline void
fuzz_touch(Vol *v)
{
    double lo, hi;
    size_t n = vol_count(v);
    if (n == 0 || !v->data) {
        abort();
    }
    vol_range(v, &lo, &hi);
    volatile double s = vol_value_at(v, 0) + vol_value_at(v, n - 1);
    (void)s;
    Err e = { 0 };
    (void)vol_values(v, &e);
}

#endif
