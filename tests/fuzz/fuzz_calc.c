/* fuzz_calc.c - libFuzzer target: calc_parse on hostile expressions and,
 * when one parses, calc_eval on two tiny images ("a" 5x4, "b" 5x4 with a
 * NaN and an Inf; "c" 3x3 for size mismatches).  Either a clean error or an
 * image.  Built by tests/fuzz/run.sh. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "alg/calc.h"
#include "core/err.h"
#include "core/img.h"
#include "fuzz_tmp.h"

static Img *g_img[3];
static char *g_src;

int
LLVMFuzzerInitialize(int *argc, char ***argv)
{
    Err e = { 0 };
    fuzz_limit();
    g_img[0] = img_new(5, 4, 1, &e);
    g_img[1] = img_new(5, 4, 1, &e);
    g_img[2] = img_new(3, 3, 1, &e);
    g_src = malloc(CALC_SRC_MAX + 2);
    if (!g_img[0] || !g_img[1] || !g_img[2] || !g_src) {
        abort();
    }
    for (int i = 0; i < 20; i++) {
        g_img[0]->data[i] = (float)(i * 7 % 11) - 3.0f;
        g_img[1]->data[i] = (float)i * 0.5f;
    }
    g_img[1]->data[3] = NAN;
    g_img[1]->data[7] = INFINITY;
    g_img[0]->spacing[0] = g_img[0]->spacing[1] = 0.5;
    return 0;
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > CALC_SRC_MAX + 1) {
        size = CALC_SRC_MAX + 1;
    }
    memcpy(g_src, data, size);
    g_src[size] = 0;
    CalcProg *p = NULL;
    Err e = { 0 };
    if (calc_parse(&p, g_src, &e) != ERR_OK) {
        if (p || e.msg[0] == 0) {
            abort();
        }
        return 0;
    }
    char dump[256];
    calc_dump(p, dump, sizeof dump);
    const char *names[3] = { "a", "b", "c" };
    Img *out = NULL;
    int rc = calc_eval(&out, p, names, (const Img *const *)g_img, 3, 1, &e);
    if (rc == ERR_OK) {
        if (!out || out->w < 1 || out->h < 1) {
            abort();
        }
        volatile float s = out->data[(size_t)out->w * out->h * out->nc - 1];
        (void)s;
    } else if (out || e.msg[0] == 0) {
        abort();
    }
    img_free(out);
    calc_free(p);
    return 0;
}
