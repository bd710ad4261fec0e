/* fuzz_pipeline.c - libFuzzer target past the readers (issue 14): the input
 * is a small volume and numeric options (pipeline.h); the table's slice,
 * iso, render, section, rehearse, measure and compare run on it.  A run that
 * crashes, leaks, spins or fails without a message stops the fuzzer.
 * Built by tests/fuzz/run.sh. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "fuzz_tmp.h"
#include "pipeline.h"

FUZZ_INIT_LIMIT

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    PlIn s = { .p = data, .n = size };
    if (pl_pipeline(&s) != 0) {
        fprintf(stderr, "fuzz_pipeline: %s\n", s.why);
        abort();
    }
    return 0;
}
