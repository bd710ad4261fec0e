#include "raw.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "../core/alloc.h"
#include "../core/bswap.h"
#include "afile.h"
#include "rfile.h"

/* Bytes handled per write: big enough to be fast, small enough to stay in cache. */
#define RAW_CHUNK (1u << 20)

static const struct {
    const char *name;
    VolType type;
} raw_type_alias[] = {
    { "u8", VOL_U8 },     { "uchar", VOL_U8 },   { "ubyte", VOL_U8 },
    { "i8", VOL_I8 },     { "s8", VOL_I8 },      { "char", VOL_I8 },    { "byte", VOL_I8 },
    { "i16", VOL_I16 },   { "s16", VOL_I16 },    { "short", VOL_I16 },
    { "u16", VOL_U16 },   { "ushort", VOL_U16 },
    { "i32", VOL_I32 },   { "s32", VOL_I32 },    { "int", VOL_I32 },
    { "u32", VOL_U32 },   { "uint", VOL_U32 },
    { "f32", VOL_F32 },   { "float", VOL_F32 },  { "single", VOL_F32 },
    { "f64", VOL_F64 },   { "double", VOL_F64 },
};

/* Splits s at ',' or 'x' into at most max numbers; false on anything else. */
static bool
raw_split_numbers(const char *s, double *out, int max, int *n)
{
    *n = 0;
    const char *p = s;
    for (;;) {
        while (*p == ' ') {
            p++;
        }
        if (*n == max || *p == '\0') {
            return false;
        }
        char *end;
        errno = 0;
        double x = strtod(p, &end);
        if (end == p || errno == ERANGE || !isfinite(x)) {
            return false;
        }
        out[(*n)++] = x;
        p = end;
        while (*p == ' ') {
            p++;
        }
        if (*p == '\0') {
            return true;
        }
        if (*p != ',' && *p != 'x' && *p != 'X') {
            return false;
        }
        p++;
    }
}

static int
raw_parse_dims(RawSpec *spec, const char *dims, Err *e)
{
    double d[3];
    int n;
    if (!dims || !raw_split_numbers(dims, d, 3, &n) || n < 2) {
        return err_set(e, ERR_USAGE, "--raw: bad dimensions '%s'; give 2 or 3 whole numbers "
                       "like 64,64,30", dims ? dims : "");
    }
    if (n == 2) {
        d[2] = 1;
    }
    for (int i = 0; i < 3; i++) {
        if (d[i] != floor(d[i]) || d[i] < 1 || d[i] > VOL_DIM_MAX) {
            return err_set(e, ERR_USAGE, "--raw: bad dimensions '%s'; each must be a whole "
                           "number from 1 to %d", dims, VOL_DIM_MAX);
        }
        spec->dim[i] = (int64_t)d[i];
    }
    return ERR_OK;
}

static int
raw_parse_type(RawSpec *spec, const char *type, Err *e)
{
    VolType t = VOL_TYPE_NONE;
    for (int i = VOL_TYPE_NONE + 1; i < VOL_TYPE_COUNT; i++) {
        if (strcasecmp(type, vol_type_name((VolType)i)) == 0) {
            t = (VolType)i;
        }
    }
    for (size_t i = 0; t == VOL_TYPE_NONE && i < sizeof raw_type_alias / sizeof raw_type_alias[0];
         i++) {
        if (strcasecmp(type, raw_type_alias[i].name) == 0) {
            t = raw_type_alias[i].type;
        }
    }
    if (t == VOL_TYPE_NONE) {
        return err_set(e, ERR_USAGE, "--type: unknown sample type '%s'; use uint8, int8, int16, "
                       "uint16, int32, uint32, float32 or float64", type);
    }
    spec->type = t;
    return ERR_OK;
}

static int
raw_parse_endian(RawSpec *spec, const char *endian, Err *e)
{
    if (strcasecmp(endian, "little") == 0 || strcasecmp(endian, "le") == 0) {
        spec->big_endian = false;
    } else if (strcasecmp(endian, "big") == 0 || strcasecmp(endian, "be") == 0) {
        spec->big_endian = true;
    } else {
        return err_set(e, ERR_USAGE, "--endian: '%s' is neither 'little' nor 'big'", endian);
    }
    return ERR_OK;
}

static int
raw_parse_spacing(RawSpec *spec, const char *spacing, Err *e)
{
    double s[3];
    int n;
    if (!raw_split_numbers(spacing, s, 3, &n) || n == 2) {
        return err_set(e, ERR_USAGE, "--spacing: bad value '%s'; give one number or three "
                       "like 0.5,0.5,2 (mm)", spacing);
    }
    if (n == 1) {
        s[1] = s[2] = s[0];
    }
    for (int i = 0; i < 3; i++) {
        if (!(s[i] > 0)) {
            return err_set(e, ERR_USAGE, "--spacing: bad value '%s'; every spacing must be "
                           "greater than 0", spacing);
        }
        if (!(s[i] >= VOL_SPACING_MIN && s[i] <= VOL_SPACING_MAX)) {
            return err_set(e, ERR_USAGE, "--spacing: %g mm is out of range %g .. %g", s[i],
                           VOL_SPACING_MIN, VOL_SPACING_MAX);
        }
        spec->spacing[i] = s[i];
    }
    return ERR_OK;
}

static int
raw_parse_skip(RawSpec *spec, const char *skip, Err *e)
{
    const char *p = skip;
    while (*p == ' ') {
        p++;
    }
    char *end;
    errno = 0;
    unsigned long long v = strtoull(p, &end, 10);
    while (*end == ' ') {
        end++;
    }
    if (*p < '0' || *p > '9' || *end != '\0' || errno == ERANGE) {
        return err_set(e, ERR_USAGE, "--skip: bad value '%s'; give a byte count >= 0", skip);
    }
    spec->skip = (uint64_t)v;
    return ERR_OK;
}

int
raw_spec_parse(RawSpec *spec, const char *dims, const char *type, const char *endian,
               const char *spacing, const char *skip, Err *e)
{
    memset(spec, 0, sizeof *spec);
    spec->type = VOL_U8;
    spec->spacing[0] = spec->spacing[1] = spec->spacing[2] = 1.0;
    int rc = raw_parse_dims(spec, dims, e);
    if (!rc && type) {
        rc = raw_parse_type(spec, type, e);
    }
    if (!rc && endian) {
        rc = raw_parse_endian(spec, endian, e);
    }
    if (!rc && spacing) {
        rc = raw_parse_spacing(spec, spacing, e);
    }
    if (!rc && skip) {
        rc = raw_parse_skip(spec, skip, e);
    }
    return rc;
}

/* Reads up to n bytes into buf (NULL: discard), adding what arrived to *total. */
static int
raw_read_counted(RFile *f, void *buf, uint64_t n, uint64_t *total, Err *e)
{
    unsigned char tmp[8192];
    while (n) {
        size_t want = buf ? (size_t)n : (n > sizeof tmp ? sizeof tmp : (size_t)n);
        size_t got;
        int rc = rfile_read_some(f, buf ? buf : tmp, want, &got, e);
        if (rc) {
            return rc;
        }
        *total += got;
        n -= got;
        if (buf) {
            buf = (unsigned char *)buf + got;
        }
        if (got < want) {
            break;
        }
    }
    return ERR_OK;
}

int
raw_read(Vol **out, const char *path, const RawSpec *spec, Err *e)
{
    *out = NULL;
    int rc = vol_dims_check(spec->dim, spec->type, path, e);
    if (rc) {
        return rc;
    }
    size_t dim[3] = { (size_t)spec->dim[0], (size_t)spec->dim[1], (size_t)spec->dim[2] };
    RFile f;
    rc = rfile_open(&f, path, e);
    if (rc) {
        return rc;
    }
    Vol *v = vol_new(spec->type, dim, path, e);
    if (!v) {
        rfile_close(&f);
        return e ? e->code : ERR_NOMEM;
    }
    uint64_t need = vol_bytes(v), got = 0;
    rc = raw_read_counted(&f, NULL, spec->skip, &got, e);
    if (!rc) {
        rc = raw_read_counted(&f, v->data, need, &got, e);
    }
    rfile_close(&f);
    if (!rc && got < spec->skip + need) {
        rc = err_set(e, ERR_FORMAT, "%s: holds only %llu bytes%s, but %llu bytes of skip + "
                     "%zux%zux%zu %s need %llu", path, (unsigned long long)got,
                     f.compressed ? " (after gunzip)" : "", (unsigned long long)spec->skip,
                     dim[0], dim[1], dim[2], vol_type_name(spec->type),
                     (unsigned long long)(spec->skip + need));
    }
    if (rc) {
        vol_unref(v);
        return rc;
    }
    size_t size = vol_type_size(v->type);
    if (size > 1 && spec->big_endian == (bool)bswap_host_is_little()) {
        bswap_array(v->data, vol_count(v), size);
    }
    double sp[3];
    for (int i = 0; i < 3; i++) {
        sp[i] = spec->spacing[i] > 0 ? spec->spacing[i] : 1.0;
    }
    vol_spacing_set(v, sp[0], sp[1], sp[2]);
    snprintf(v->format, sizeof v->format, "raw");
    *out = v;
    return ERR_OK;
}

int
raw_write(const char *path, const Vol *v, bool big_endian, Err *e)
{
    size_t size = vol_type_size(v->type);
    if (!size) {
        return err_set(e, ERR_UNSUPPORTED, "%s: volume has no sample type", path);
    }
    bool swap = size > 1 && big_endian == (bool)bswap_host_is_little();
    unsigned char *buf = NULL;
    if (swap) {
        buf = alloc_array(RAW_CHUNK, 1, "raw write buffer", e);
        if (!buf) {
            return ERR_NOMEM;
        }
    }
    AFile af;
    int rc = afile_open(&af, path, false, e);
    if (rc) {
        alloc_free(buf);
        return rc;
    }
    const unsigned char *src = v->data;
    size_t left = vol_bytes(v);
    while (!rc && left) {
        size_t n = left > RAW_CHUNK ? RAW_CHUNK : left;
        if (swap) {
            memcpy(buf, src, n);
            bswap_array(buf, n / size, size);
            rc = afile_write(&af, buf, n, e);
        } else {
            rc = afile_write(&af, src, n, e);
        }
        src += n;
        left -= n;
    }
    alloc_free(buf);
    if (rc) {
        afile_abort(&af);
        return rc;
    }
    return afile_commit(&af, e);
}
