/* Hostile input (issue 9).  Resource limits: volumes over the memory limit
 * refused before allocating, compressed streams bounded by the size the
 * header promises (limits of the calc and menu parsers, depth and length,
 * are tested in t_calc.c and t_menu.c).  The seed corpora of the libFuzzer
 * targets (tests/fuzz/corpus/) cut and mutated here, so make check fuzzes a
 * little without clang.  Inputs that crashed a libFuzzer target go to
 * tests/data/fuzzcrash/TARGET/ and are fed through the same entry point by
 * kept_crash_inputs_fail_cleanly; the menu script fuzz_menu broke (undefined
 * behaviour: a NULL arena string when a line held many quoted strings) is
 * kept for kept_menu_inputs_parse_cleanly. */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <zlib.h>

#include "core/alloc.h"
#include "core/err.h"
#include "core/vol.h"
#include "io/dcm.h"
#include "io/img2d.h"
#include "io/mha.h"
#include "io/nii.h"
#include "io/npy.h"
#include "io/raw.h"
#include "script/menu.h"
#include "script/optable.h"
#include "t.h"

#define FUZZCRASH_LIMIT ((size_t)1 << 20)   /* 1 MiB while a test runs */

/* A NIfTI-1 header for an nx x ny x nz volume of datatype dt (bitpix bp),
 * data at 352. */
static void
fuzzcrash_nii_hdr(uint8_t *b, int16_t nx, int16_t ny, int16_t nz, int16_t dt, int16_t bp)
{
    memset(b, 0, 352);
    int32_t sz = 348;
    int16_t dim[8] = { 3, nx, ny, nz, 1, 1, 1, 1 };
    float pix[8] = { 1, 1, 1, 1, 1, 1, 1, 1 };
    float vo = 352;
    memcpy(b, &sz, 4);
    memcpy(b + 40, dim, sizeof dim);
    memcpy(b + 70, &dt, 2);
    memcpy(b + 72, &bp, 2);
    memcpy(b + 76, pix, sizeof pix);
    memcpy(b + 108, &vo, 4);
    memcpy(b + 344, "n+1", 4);
}

/* Appends a little-endian implicit-VR element to b at *n. */
static void
fuzzcrash_dcm_el(uint8_t *b, size_t *n, uint16_t g, uint16_t el, const void *val, uint32_t len)
{
    memcpy(b + *n, &g, 2);
    memcpy(b + *n + 2, &el, 2);
    memcpy(b + *n + 4, &len, 4);
    memcpy(b + *n + 8, val, len);
    *n += 8 + len;
}

/* A volume whose header asks for more than the memory limit is refused
 * with the size it would need, for every reader, before any allocation
 * (the files hold a few bytes of data: reading them first would be a
 * truncation error instead). */
static void
over_limit_refused_before_allocating(void)
{
    Err e;
    Vol *v = NULL;
    size_t old = alloc_limit_get();
    alloc_limit_set(FUZZCRASH_LIMIT);

    uint8_t nii[360];
    fuzzcrash_nii_hdr(nii, 1000, 1000, 1000, 4, 16);   /* int16: 2 GB */
    const char *p = t_write_file(t_tmp("fuzzcrash_big.nii"), nii, sizeof nii);
    T_EQ(nii_read(&v, p, 0, &e), ERR_NOMEM);
    T_CHECK(v == NULL);
    T_CONTAINS(e.msg, "fuzzcrash_big.nii");
    T_CONTAINS(e.msg, "would need 1.9 GiB");

    const char *mh = "ObjectType = Image\nNDims = 3\nDimSize = 1024 1024 512\n"
                     "ElementType = MET_FLOAT\nElementDataFile = LOCAL\nabcd";
    p = t_write_file(t_tmp("fuzzcrash_big.mha"), mh, strlen(mh));
    T_EQ(mha_read(&v, p, -1, &e), ERR_NOMEM);
    T_CHECK(v == NULL);
    T_CONTAINS(e.msg, "fuzzcrash_big.mha");
    T_CONTAINS(e.msg, "would need 2.0 GiB");

    RawSpec rs;
    T_EQ(raw_spec_parse(&rs, "2048,2048,100", "float64", NULL, NULL, NULL, &e), ERR_OK);
    p = t_write_file(t_tmp("fuzzcrash_big.raw"), "12345678", 8);
    T_EQ(raw_read(&v, p, &rs, &e), ERR_NOMEM);
    T_CHECK(v == NULL);
    T_CONTAINS(e.msg, "fuzzcrash_big.raw");
    T_CONTAINS(e.msg, "would need 3.1 GiB");

    char npy[128];
    const char *dict = "{'descr': '<f4', 'fortran_order': False, 'shape': (400, 1000, 1000), }";
    size_t hl = 118;
    memset(npy, ' ', sizeof npy);
    memcpy(npy, "\x93NUMPY\x01\x00", 8);
    npy[8] = (char)hl;
    npy[9] = 0;
    memcpy(npy + 10, dict, strlen(dict));
    npy[127] = '\n';
    p = t_write_file(t_tmp("fuzzcrash_big.npy"), npy, sizeof npy);
    T_EQ(npy_read(&v, p, NULL, &e), ERR_NOMEM);
    T_CHECK(v == NULL);
    T_CONTAINS(e.msg, "fuzzcrash_big.npy");
    T_CONTAINS(e.msg, "would need 1.5 GiB");

    /* DICOM without a meta header: 30000 x 30000 uint16 in 2 frames, the
     * Pixel Data element claiming its 3.6 GB but the file ending after 8 */
    uint8_t dcm[256];
    size_t n = 0;
    uint16_t one = 1, rows = 30000, bits = 16, zero = 0;
    fuzzcrash_dcm_el(dcm, &n, 0x0008, 0x0060, "CT", 2);
    fuzzcrash_dcm_el(dcm, &n, 0x0028, 0x0002, &one, 2);
    fuzzcrash_dcm_el(dcm, &n, 0x0028, 0x0004, "MONOCHROME2 ", 12);
    fuzzcrash_dcm_el(dcm, &n, 0x0028, 0x0008, "2 ", 2);
    fuzzcrash_dcm_el(dcm, &n, 0x0028, 0x0010, &rows, 2);
    fuzzcrash_dcm_el(dcm, &n, 0x0028, 0x0011, &rows, 2);
    fuzzcrash_dcm_el(dcm, &n, 0x0028, 0x0100, &bits, 2);
    fuzzcrash_dcm_el(dcm, &n, 0x0028, 0x0101, &bits, 2);
    fuzzcrash_dcm_el(dcm, &n, 0x0028, 0x0102, "\x0f\x00", 2);
    fuzzcrash_dcm_el(dcm, &n, 0x0028, 0x0103, &zero, 2);
    fuzzcrash_dcm_el(dcm, &n, 0x7FE0, 0x0010, "\0\0\0\0\0\0\0\0", 8);
    uint32_t vl = 3600000000u;
    memcpy(dcm + n - 12, &vl, 4);
    p = t_write_file(t_tmp("fuzzcrash_big.dcm"), dcm, n);
    /* DICOM checks each element's length against the file first, so a
     * claim the file cannot back is a format error before any allocation */
    T_EQ(dcm_read_file(&v, p, &e), ERR_FORMAT);
    T_CHECK(v == NULL);
    T_CONTAINS(e.msg, "fuzzcrash_big.dcm: element (7FE0,0010) at byte 110 has length 3600000000 "
               "but only 8 bytes remain in the file");

    alloc_limit_set(old);
}

/* gzip: a .nii.gz whose stream inflates to 8 MiB while the header promises
 * 8 samples reads those 8 under a 1 MiB limit: the reader never pulls more
 * than the header promised. */
static void
gzip_bounded_by_header(void)
{
    Err e;
    Vol *v = NULL;
    uint8_t b[360];
    fuzzcrash_nii_hdr(b, 2, 2, 2, 2, 8);
    for (int i = 0; i < 8; i++) {
        b[352 + i] = (uint8_t)(10 * i + 1);
    }
    const char *p = t_tmp("fuzzcrash_bomb.nii.gz");
    gzFile g = gzopen(p, "wb9");
    T_CHECK(g != NULL);
    if (!g) {
        return;
    }
    T_EQ(gzwrite(g, b, sizeof b), (int)sizeof b);
    static uint8_t zeros[1 << 16];
    for (int i = 0; i < 128; i++) {
        T_EQ(gzwrite(g, zeros, sizeof zeros), (int)sizeof zeros);
    }
    T_EQ(gzclose(g), Z_OK);
    size_t old = alloc_limit_get();
    alloc_limit_set(FUZZCRASH_LIMIT);
    T_EQ(nii_read(&v, p, 0, &e), ERR_OK);
    alloc_limit_set(old);
    if (!v) {
        return;
    }
    T_EQ(vol_count(v), 8);
    T_NEAR(vol_value_at(v, 0), 1, 0);
    T_NEAR(vol_value_at(v, 7), 71, 0);
    vol_unref(v);
}

/* zlib in MetaImage: CompressedData whose stream inflates to 4 MiB for a
 * 2x2x2 uint8 image.  Refused (more data than DimSize) or read as 8
 * samples, never inflated past what DimSize promises (1 MiB limit). */
static void
zlib_bounded_by_header(void)
{
    Err e;
    Vol *v = NULL;
    size_t raw_n = (size_t)4 << 20;
    uint8_t *raw = calloc(raw_n, 1);
    uLongf zn = compressBound(raw_n);
    uint8_t *z = malloc(zn + 256);
    T_CHECK(raw && z);
    if (!raw || !z) {
        free(raw);
        free(z);
        return;
    }
    for (int i = 0; i < 8; i++) {
        raw[i] = (uint8_t)(i + 5);
    }
    char hdr[256];
    T_EQ(compress2(z + 0, &zn, raw, raw_n, 9), Z_OK);
    int hn = snprintf(hdr, sizeof hdr, "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\n"
                      "CompressedData = True\nCompressedDataSize = %lu\n"
                      "ElementDataFile = LOCAL\n", (unsigned long)zn);
    uint8_t *file = malloc((size_t)hn + zn);
    T_CHECK(file != NULL);
    if (file) {
        memcpy(file, hdr, (size_t)hn);
        memcpy(file + hn, z, zn);
        const char *p = t_write_file(t_tmp("fuzzcrash_bomb.mha"), file, (size_t)hn + zn);
        size_t old = alloc_limit_get();
        alloc_limit_set(FUZZCRASH_LIMIT);
        int rc = mha_read(&v, p, -1, &e);
        alloc_limit_set(old);
        T_CHECK(rc == ERR_OK || rc == ERR_FORMAT);
        if (rc == ERR_OK && v) {
            T_EQ(vol_count(v), 8);
            T_NEAR(vol_value_at(v, 7), 12, 0);
        } else {
            T_CONTAINS(e.msg, "fuzzcrash_bomb.mha");
        }
        vol_unref(v);
    }
    free(file);
    free(raw);
    free(z);
}

/* ---- the seed corpora, cut and mutated (a small fuzzer inside make check,
 * so regressions show without clang; ASan catches more in make sanitize) */

typedef int (*FuzzcrashRead)(Vol **out, const char *path, Err *e);

static int
fuzzcrash_nii(Vol **out, const char *path, Err *e)
{
    return nii_read(out, path, 0, e);
}

static int
fuzzcrash_mha(Vol **out, const char *path, Err *e)
{
    return mha_read(out, path, -1, e);
}

static int
fuzzcrash_npy(Vol **out, const char *path, Err *e)
{
    return npy_read(out, path, NULL, e);
}

typedef struct FuzzcrashTally {
    int reads, ok, bad;
    char first[400];   /* the first bad outcome */
} FuzzcrashTally;

/* One read of n bytes of b as a file named NAME+suffix: either a volume, or
 * no volume and a message naming the file. */
static void
fuzzcrash_one(FuzzcrashTally *t, FuzzcrashRead rd, const char *suffix, const uint8_t *b,
              size_t n, const char *what)
{
    char name[64];
    snprintf(name, sizeof name, "fuzzcrash_mut%s", suffix);
    const char *p = t_write_file(t_tmp(name), b, n);
    Err e;
    err_clear(&e);
    Vol *v = NULL;
    int rc = rd(&v, p, &e);
    t->reads++;
    bool good;
    if (rc == ERR_OK) {
        good = v != NULL && vol_count(v) >= 1;
        t->ok += good;
    } else {
        good = v == NULL && strstr(e.msg, name) != NULL;
    }
    if (!good && t->bad++ == 0) {
        snprintf(t->first, sizeof t->first, "%s: rc %d, volume %s, message \"%.200s\"", what, rc,
                 v ? "set" : "NULL", e.msg);
    }
    vol_unref(v);
}

/* Every seed of tests/fuzz/corpus/DIR reads; every prefix and every
 * one-byte change (sampled positions, three values) is read or refused
 * cleanly. */
static void
fuzzcrash_corpus(const char *dir, const char *suffix, FuzzcrashRead rd)
{
    char path[512];
    snprintf(path, sizeof path, "tests/fuzz/corpus/%s", dir);
    DIR *dp = opendir(path);
    if (!dp) {
        t_skip("tests/fuzz/corpus is missing");
        return;
    }
    FuzzcrashTally t = { 0 };
    int seeds = 0;
    static uint8_t buf[1 << 15], mut[1 << 15];
    for (struct dirent *de; (de = readdir(dp)) != NULL;) {
        if (de->d_name[0] == '.') {
            continue;
        }
        char f[1024];
        snprintf(f, sizeof f, "%s/%s", path, de->d_name);
        FILE *fp = fopen(f, "rb");
        if (!fp) {
            continue;
        }
        size_t n = fread(buf, 1, sizeof buf, fp);
        fclose(fp);
        const char *sfx = suffix;
        if (strcmp(dir, "npy") == 0 && n >= 2 && buf[0] == 'P' && buf[1] == 'K') {
            sfx = ".npz";
        }
        seeds++;
        int ok0 = t.ok;
        fuzzcrash_one(&t, rd, sfx, buf, n, f);
        T_EQ(t.ok - ok0, 1);   /* the seed itself is a valid file */
        size_t step = n / 150 + 1;
        for (size_t cut = 0; cut < n; cut += step) {
            fuzzcrash_one(&t, rd, sfx, buf, cut, "a prefix");
        }
        static const uint8_t val[3] = { 0x00, 0xff, 0x80 };
        for (size_t i = 0; i < n; i += step) {
            for (int k = 0; k < 3; k++) {
                memcpy(mut, buf, n);
                mut[i] = k == 2 ? (uint8_t)(buf[i] ^ 0x80) : val[k];
                char what[1100];
                snprintf(what, sizeof what, "%s with byte %zu = %u", f, i, mut[i]);
                fuzzcrash_one(&t, rd, sfx, mut, n, what);
            }
        }
    }
    closedir(dp);
    T_CHECK(seeds >= 2);
    T_CHECK(t.reads > 100 * seeds);
    T_STREQ(t.first, "");
    T_EQ(t.bad, 0);
}

static void
corpus_nii_cut_and_mutated(void)
{
    fuzzcrash_corpus("nii", ".nii", fuzzcrash_nii);
}

static void
corpus_mha_cut_and_mutated(void)
{
    fuzzcrash_corpus("mha", ".mha", fuzzcrash_mha);
}

static void
corpus_dcm_cut_and_mutated(void)
{
    fuzzcrash_corpus("dcm", ".dcm", dcm_read_file);
}

static void
corpus_png_cut_and_mutated(void)
{
    fuzzcrash_corpus("png", ".png", img2d_read);
}

static void
corpus_npy_cut_and_mutated(void)
{
    fuzzcrash_corpus("npy", ".npy", fuzzcrash_npy);
}

/* Every kept crash input (tests/data/fuzzcrash/TARGET/FILE) through the
 * reader its target fuzzes: read, or refused with a message naming it. */
static void
kept_crash_inputs_fail_cleanly(void)
{
    static const struct {
        const char *dir, *suffix;
        FuzzcrashRead rd;
    } tg[] = {
        { "nii", ".nii", fuzzcrash_nii }, { "mha", ".mha", fuzzcrash_mha },
        { "dcm", ".dcm", dcm_read_file }, { "png", ".png", img2d_read },
        { "npy", ".npy", fuzzcrash_npy },
    };
    static uint8_t buf[1 << 16];
    FuzzcrashTally t = { 0 };
    for (size_t k = 0; k < sizeof tg / sizeof tg[0]; k++) {
        char dir[256];
        snprintf(dir, sizeof dir, "tests/data/fuzzcrash/%s", tg[k].dir);
        DIR *dp = opendir(dir);
        for (struct dirent *de; dp && (de = readdir(dp)) != NULL;) {
            char f[1024];
            snprintf(f, sizeof f, "%s/%s", dir, de->d_name);
            FILE *fp = de->d_name[0] == '.' ? NULL : fopen(f, "rb");
            if (fp) {
                size_t n = fread(buf, 1, sizeof buf, fp);
                fclose(fp);
                fuzzcrash_one(&t, tg[k].rd, tg[k].suffix, buf, n, f);
            }
        }
        if (dp) {
            closedir(dp);
        }
    }
    if (t.reads == 0) {
        t_skip("no kept crash inputs in tests/data/fuzzcrash");
        return;
    }
    T_STREQ(t.first, "");
    T_EQ(t.bad, 0);
}

/* Menu scripts kept from fuzz_menu: parsed cleanly (a menu, or errors with
 * their line and column), never undefined behaviour (run under make sanitize). */
static void
kept_menu_inputs_parse_cleanly(void)
{
    DIR *d = opendir("tests/data/fuzzcrash/menu");
    if (!d) {
        t_skip("tests/data/fuzzcrash/menu is missing");
        return;
    }
    struct dirent *de;
    int n = 0;
    static char buf[1 << 16];
    while ((de = readdir(d)) != NULL) {
        if (de->d_name[0] == '.') {
            continue;
        }
        char path[600];
        snprintf(path, sizeof path, "tests/data/fuzzcrash/menu/%s", de->d_name);
        FILE *f = fopen(path, "rb");
        size_t len = f ? fread(buf, 1, sizeof buf, f) : 0;
        if (f) {
            fclose(f);
        }
        Menu *m = NULL;
        MenuErrors errs;
        memset(&errs, 0, sizeof errs);
        Err e;
        int rc = menu_parse(&m, buf, len, path, optable_ops, optable_n_ops, &errs, &e);
        T_CHECK(rc == ERR_OK ? m != NULL : (m == NULL && errs.n > 0));
        if (rc) {
            T_CONTAINS(errs.v[0].text, de->d_name);
        }
        menu_free(m);
        menu_errors_free(&errs);
        n++;
    }
    closedir(d);
    T_CHECK(n >= 1);
}

void t_fuzzcrash(void);

void
t_fuzzcrash(void)
{
    T_RUN(over_limit_refused_before_allocating);
    T_RUN(gzip_bounded_by_header);
    T_RUN(zlib_bounded_by_header);
    T_RUN(corpus_nii_cut_and_mutated);
    T_RUN(corpus_mha_cut_and_mutated);
    T_RUN(corpus_dcm_cut_and_mutated);
    T_RUN(corpus_png_cut_and_mutated);
    T_RUN(corpus_npy_cut_and_mutated);
    T_RUN(kept_crash_inputs_fail_cleanly);
    T_RUN(kept_menu_inputs_parse_cleanly);
}
