/* npy.c - NumPy .npy / .npz reader: header dict parser, zip directory, inflate. */
#include "npy.h"

#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>
#include <zlib.h>

#include "../core/alloc.h"
#include "../core/bswap.h"
#include "rfile.h"

#define NPY_HEADER_MAX 65536u          /* longest header dict accepted */
#define NPY_SLURP_MAX ((size_t)2 << 30) /* largest .npz read into memory */
#define NPY_EOCD_SEARCH 65557u         /* 22-byte end record + 65535-byte comment */
#define NPY_NDIM_MAX 32
#define NPY_ZCHUNK (1u << 30)          /* zlib counts bytes in uInt */
#define NPY_LABEL_MAX 1400

#define NPY_SIG_LOCAL 0x04034b50u
#define NPY_SIG_CDIR 0x02014b50u
#define NPY_SIG_EOCD 0x06054b50u
#define NPY_SIG_EOCD64 0x06064b50u
#define NPY_SIG_LOC64 0x07064b50u

/* ---- byte sources: a plain file, a stored member, a deflated member ------- */

typedef enum { NPY_SRC_FILE, NPY_SRC_MEM, NPY_SRC_INFLATE } NpySrcKind;

typedef struct NpySrc {
    NpySrcKind kind;
    RFile *rf;
    const uint8_t *mem;    /* MEM: the member's bytes; INFLATE: its compressed bytes */
    size_t mem_len, mem_pos;
    z_stream zs;
    bool zs_init, zs_end;
    uint64_t out, out_max; /* bytes delivered; the most the directory promises */
    uint32_t crc;
    const char *label;
} NpySrc;

static void
npy_crc_add(NpySrc *s, const uint8_t *p, size_t n)
{
    while (n > 0) {
        uInt c = n > NPY_ZCHUNK ? NPY_ZCHUNK : (uInt)n;
        s->crc = (uint32_t)crc32(s->crc, p, c);
        p += c;
        n -= c;
    }
}

/* Inflates up to n bytes into buf; *got < n only at the end of the stream. */
static int
npy_src_inflate(NpySrc *s, uint8_t *buf, size_t n, size_t *got, Err *e)
{
    size_t done = 0;
    while (done < n && !s->zs_end) {
        if (s->zs.avail_in == 0 && s->mem_pos < s->mem_len) {
            size_t c = s->mem_len - s->mem_pos;
            s->zs.next_in = (Bytef *)(uintptr_t)(s->mem + s->mem_pos);
            s->zs.avail_in = c > NPY_ZCHUNK ? NPY_ZCHUNK : (uInt)c;
            s->mem_pos += s->zs.avail_in;
        }
        size_t want = n - done > NPY_ZCHUNK ? NPY_ZCHUNK : n - done;
        s->zs.next_out = buf + done;
        s->zs.avail_out = (uInt)want;
        int zr = inflate(&s->zs, Z_NO_FLUSH);
        size_t made = want - s->zs.avail_out;
        npy_crc_add(s, buf + done, made);
        done += made;
        if (zr == Z_STREAM_END) {
            s->zs_end = true;
        } else if (zr == Z_BUF_ERROR) {
            if (s->zs.avail_in == 0 && s->mem_pos >= s->mem_len) {
                break; /* compressed data used up: the caller sees a short read */
            }
        } else if (zr == Z_MEM_ERROR) {
            return err_set(e, ERR_NOMEM, "%s: out of memory while inflating", s->label);
        } else if (zr != Z_OK) {
            return err_set(e, ERR_FORMAT, "%s: corrupt deflate data (%s) after %llu bytes",
                           s->label, s->zs.msg ? s->zs.msg : "unknown error",
                           (unsigned long long)(s->out + done));
        }
    }
    *got = done;
    return ERR_OK;
}

/* Reads up to n bytes; *got < n only at the end of the data. */
static int
npy_src_read(NpySrc *s, void *buf, size_t n, size_t *got, Err *e)
{
    *got = 0;
    if (s->kind == NPY_SRC_FILE) {
        int rc = rfile_read_some(s->rf, buf, n, got, e);
        s->out += *got;
        return rc;
    }
    if (s->kind == NPY_SRC_MEM) {
        size_t c = s->mem_len - s->mem_pos < n ? s->mem_len - s->mem_pos : n;
        memcpy(buf, s->mem + s->mem_pos, c);
        npy_crc_add(s, s->mem + s->mem_pos, c);
        s->mem_pos += c;
        s->out += c;
        *got = c;
        return ERR_OK;
    }
    uint64_t room = s->out_max - s->out;
    if ((uint64_t)n > room) {
        n = (size_t)room;
    }
    int rc = npy_src_inflate(s, buf, n, got, e);
    s->out += *got;
    return rc;
}

/* Zip members: the bytes after the array count too (CRC), and the stream must
 * give exactly the size the directory promises. */
static int
npy_src_finish(NpySrc *s, uint32_t want_crc, Err *e)
{
    if (s->kind == NPY_SRC_FILE) {
        return ERR_OK;
    }
    if (s->kind == NPY_SRC_MEM) {
        npy_crc_add(s, s->mem + s->mem_pos, s->mem_len - s->mem_pos);
        s->mem_pos = s->mem_len;
    } else {
        uint8_t tmp[16384];
        size_t got;
        do {
            int rc = npy_src_read(s, tmp, sizeof tmp, &got, e);
            if (rc) {
                return rc;
            }
        } while (got == sizeof tmp);
        if (s->out < s->out_max) {
            return err_set(e, ERR_FORMAT, "%s: deflate stream gives %llu bytes; the zip "
                           "directory promises %llu", s->label, (unsigned long long)s->out,
                           (unsigned long long)s->out_max);
        }
        /* One byte more must not come out: the stream has to end here. */
        while (!s->zs_end) {
            int rc = npy_src_inflate(s, tmp, 1, &got, e);
            if (rc) {
                return rc;
            }
            if (got > 0) {
                return err_set(e, ERR_FORMAT, "%s: deflate stream gives more than the %llu "
                               "bytes the zip directory promises", s->label,
                               (unsigned long long)s->out_max);
            }
            if (!s->zs_end) {
                return err_set(e, ERR_FORMAT, "%s: deflate stream is truncated (no end "
                               "marker after %llu bytes)", s->label,
                               (unsigned long long)s->out);
            }
        }
    }
    if (s->crc != want_crc) {
        return err_set(e, ERR_FORMAT, "%s: CRC-32 is %08x; the zip directory says %08x "
                       "(corrupt member)", s->label, (unsigned)s->crc, (unsigned)want_crc);
    }
    return ERR_OK;
}

/* ---- the header dict -------------------------------------------------------- */

typedef struct NpyHdr {
    char descr[32];
    bool structured;       /* descr is a list of fields */
    bool fortran;
    int ndim;
    int64_t shape[NPY_NDIM_MAX];
    bool has_descr, has_fortran, has_shape;
} NpyHdr;

static const char *
npy_ws(const char *p)
{
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') {
        p++;
    }
    return p;
}

/* A quoted Python string without escapes into out (cap bytes with NUL). */
static bool
npy_str(const char **pp, char *out, size_t cap)
{
    const char *p = *pp;
    char q = *p;
    if (q != '\'' && q != '"') {
        return false;
    }
    p++;
    size_t n = 0;
    while (*p && *p != q) {
        if (*p == '\\' || n + 1 >= cap) {
            return false;
        }
        out[n++] = *p++;
    }
    if (*p != q) {
        return false;
    }
    out[n] = '\0';
    *pp = p + 1;
    return true;
}

/* Skips any value: a string, a bracketed group (nested) or a bare token. */
static bool
npy_skip_value(const char **pp)
{
    const char *p = *pp;
    int depth = 0;
    do {
        p = npy_ws(p);
        if (*p == '\'' || *p == '"') {
            char q = *p++;
            while (*p && *p != q) {
                p += (*p == '\\' && p[1]) ? 2 : 1;
            }
            if (*p != q) {
                return false;
            }
            p++;
        } else if (*p == '(' || *p == '[' || *p == '{') {
            if (++depth > 64) {
                return false;
            }
            p++;
        } else if (depth > 0 && (*p == ')' || *p == ']' || *p == '}')) {
            depth--;
            p++;
        } else if (depth > 0 && (*p == ',' || *p == ':')) {
            p++;
        } else {
            const char *start = p;
            while ((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') ||
                   (*p >= '0' && *p <= '9') || *p == '_' || *p == '.' || *p == '-' ||
                   *p == '+') {
                p++;
            }
            if (p == start) {
                return false;
            }
        }
    } while (depth > 0);
    *pp = p;
    return true;
}

/* A shape tuple: "()", "(10,)", "(256, 128, 128)"; Python 2 files say "128L". */
static bool
npy_shape(const char **pp, NpyHdr *h)
{
    const char *p = npy_ws(*pp);
    if (*p != '(') {
        return false;
    }
    p = npy_ws(p + 1);
    h->ndim = 0;
    while (*p != ')') {
        if (*p < '0' || *p > '9' || h->ndim == NPY_NDIM_MAX) {
            return false;
        }
        int64_t v = 0;
        while (*p >= '0' && *p <= '9') {
            if (v > (INT64_MAX - 9) / 10) {
                return false;
            }
            v = v * 10 + (*p++ - '0');
        }
        if (*p == 'L') {
            p++;
        }
        h->shape[h->ndim++] = v;
        p = npy_ws(p);
        if (*p == ',') {
            p = npy_ws(p + 1);
        } else if (*p != ')') {
            return false;
        }
    }
    *pp = p + 1;
    return true;
}

/* Up to 24 printable characters of p, for messages that stay one line. */
static const char *
npy_snip(const char *p, char *buf, size_t cap)
{
    size_t n = 0;
    while (*p && n + 1 < cap && n < 24) {
        buf[n++] = (*p >= 32 && *p < 127) ? *p : '?';
        p++;
    }
    buf[n] = '\0';
    return buf;
}

static int
npy_dict(const char *text, NpyHdr *h, const char *label, Err *e)
{
    char snip[32];
    memset(h, 0, sizeof *h);
    const char *p = npy_ws(text);
    if (*p != '{') {
        return err_set(e, ERR_FORMAT, "%s: header is not a Python dict (starts with '%s')",
                       label, npy_snip(p, snip, sizeof snip));
    }
    p = npy_ws(p + 1);
    while (*p != '}') {
        char key[32];
        const char *at = p;
        if (!npy_str(&p, key, sizeof key)) {
            return err_set(e, ERR_FORMAT, "%s: header dict has a bad key near '%s'", label,
                           npy_snip(at, snip, sizeof snip));
        }
        p = npy_ws(p);
        if (*p != ':') {
            return err_set(e, ERR_FORMAT, "%s: header dict lacks ':' after key '%s'", label,
                           key);
        }
        p = npy_ws(p + 1);
        at = p;
        bool ok, dup = false;
        if (strcmp(key, "descr") == 0) {
            dup = h->has_descr;
            h->has_descr = true;
            if (*p == '[') {
                h->structured = true;
                ok = npy_skip_value(&p);
            } else {
                ok = npy_str(&p, h->descr, sizeof h->descr);
            }
        } else if (strcmp(key, "fortran_order") == 0) {
            dup = h->has_fortran;
            h->has_fortran = true;
            ok = true;
            if (strncmp(p, "True", 4) == 0) {
                h->fortran = true;
                p += 4;
            } else if (strncmp(p, "False", 5) == 0) {
                h->fortran = false;
                p += 5;
            } else {
                ok = false;
            }
        } else if (strcmp(key, "shape") == 0) {
            dup = h->has_shape;
            h->has_shape = true;
            ok = npy_shape(&p, h);
        } else {
            ok = npy_skip_value(&p);
        }
        if (dup) {
            return err_set(e, ERR_FORMAT, "%s: header dict gives '%s' twice", label, key);
        }
        if (!ok) {
            return err_set(e, ERR_FORMAT, "%s: header dict has a bad value for '%s' near '%s'",
                           label, key, npy_snip(at, snip, sizeof snip));
        }
        p = npy_ws(p);
        if (*p == ',') {
            p = npy_ws(p + 1);
        } else if (*p != '}') {
            return err_set(e, ERR_FORMAT, "%s: header dict lacks ',' or '}' near '%s'", label,
                           npy_snip(p, snip, sizeof snip));
        }
    }
    p++;
    while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') {
        p++;
    }
    if (*p) {
        return err_set(e, ERR_FORMAT, "%s: header has text after the dict: '%s'", label,
                       npy_snip(p, snip, sizeof snip));
    }
    const char *missing = !h->has_descr ? "descr" : !h->has_fortran ? "fortran_order"
                        : !h->has_shape ? "shape" : NULL;
    if (missing) {
        return err_set(e, ERR_FORMAT, "%s: header dict has no '%s' key", label, missing);
    }
    return ERR_OK;
}

/* ---- data types and shapes ------------------------------------------------- */

static const struct {
    const char *code;
    VolType type;
} npy_types[] = {
    { "b1", VOL_U8 },  { "u1", VOL_U8 },  { "i1", VOL_I8 },  { "i2", VOL_I16 },
    { "u2", VOL_U16 }, { "i4", VOL_I32 }, { "u4", VOL_U32 }, { "f4", VOL_F32 },
    { "f8", VOL_F64 },
};

static const char *
npy_kind_name(const char *code)
{
    if (strcmp(code, "i8") == 0 || strcmp(code, "u8") == 0) {
        return "64-bit integer";
    }
    switch (code[0]) {
    case 'i': case 'u': return "integer of that size";
    case 'f': return "float of that size";
    case 'c': return "complex";
    case 'b': return "bool of that size";
    case 'O': return "Python object";
    case 'S': case 'a': return "byte string";
    case 'U': return "unicode string";
    case 'V': return "raw or structured record";
    case 'M': case 'm': return "date/time";
    default: return "unknown";
    }
}

static int
npy_descr_type(const NpyHdr *h, VolType *t, bool *swap, const char *label, Err *e)
{
    if (h->structured) {
        return err_set(e, ERR_UNSUPPORTED, "%s: structured data type (a list of fields) is not "
                       "supported; need one scalar type", label);
    }
    const char *d = h->descr;
    char order = '=';
    if (*d == '<' || *d == '>' || *d == '=' || *d == '|') {
        order = *d++;
    }
    *t = VOL_TYPE_NONE;
    for (size_t i = 0; i < sizeof npy_types / sizeof npy_types[0]; i++) {
        if (strcmp(d, npy_types[i].code) == 0) {
            *t = npy_types[i].type;
        }
    }
    if (*t == VOL_TYPE_NONE) {
        return err_set(e, ERR_UNSUPPORTED, "%s: data type '%s' (%s) is not supported; anamica "
                       "reads bool, (u)int8/16/32, float32 and float64", label, h->descr,
                       npy_kind_name(d));
    }
    size_t size = vol_type_size(*t);
    if (order == '|' && size > 1) {
        return err_set(e, ERR_FORMAT, "%s: data type '%s' has no byte order, but its samples "
                       "are %zu bytes", label, h->descr, size);
    }
    bool little = bswap_host_is_little();
    *swap = size > 1 && ((order == '<' && !little) || (order == '>' && little));
    return ERR_OK;
}

static void
npy_shape_str(const NpyHdr *h, char *buf, size_t cap)
{
    size_t n = (size_t)snprintf(buf, cap, "(");
    for (int i = 0; i < h->ndim && n < cap; i++) {
        n += (size_t)snprintf(buf + n, cap - n, "%s%lld", i ? ", " : "",
                              (long long)h->shape[i]);
    }
    if (n < cap) {
        snprintf(buf + n, cap - n, h->ndim == 1 ? ",)" : ")");
    }
}

/* x, y, z from the shape (see npy.h). */
static int
npy_dims(const NpyHdr *h, int64_t d[3], const char *label, Err *e)
{
    char sh[160];
    npy_shape_str(h, sh, sizeof sh);
    const int64_t *s = h->shape;
    int n = h->ndim;
    while (n > 3 && s[0] == 1) {
        s++;
        n--;
    }
    if (n < 2 || n > 3) {
        return err_set(e, ERR_UNSUPPORTED, "%s: array has %d dimension%s (shape %s); anamica "
                       "reads 2-D and 3-D arrays", label, h->ndim, h->ndim == 1 ? "" : "s", sh);
    }
    if (h->fortran) {
        d[0] = s[0];
        d[1] = s[1];
        d[2] = n == 3 ? s[2] : 1;
    } else {
        d[0] = s[n - 1];
        d[1] = s[n - 2];
        d[2] = n == 3 ? s[0] : 1;
    }
    return ERR_OK;
}

/* ---- one .npy stream -------------------------------------------------------- */

/* A copy of v with its axis order reversed: c(x, y, z) = v(z, y, x) for
 * 3-D, c(x, y) = v(y, x) for 2-D (nz == 1). */
static Vol *
npy_axes_reverse(const Vol *v, const char *label, Err *e)
{
    bool two_d = v->dim[2] == 1;
    size_t nd[3] = { two_d ? v->dim[1] : v->dim[2], two_d ? v->dim[0] : v->dim[1],
                     two_d ? 1 : v->dim[0] };
    Vol *c = vol_new(v->type, nd, label, e);
    if (!c) {
        return NULL;
    }
    size_t es = vol_type_size(v->type);
    const unsigned char *src = v->data;
    unsigned char *dst = c->data;
    for (size_t z = 0; z < nd[2]; z++) {
        for (size_t y = 0; y < nd[1]; y++) {
            for (size_t x = 0; x < nd[0]; x++) {
                size_t from = two_d ? vol_index(v, y, x, 0) : vol_index(v, z, y, x);
                memcpy(dst + es * vol_index(c, x, y, z), src + es * from, es);
            }
        }
    }
    return c;
}

static int
npy_parse(NpySrc *s, const char *label, const char *fmt, Vol **out, Err *e)
{
    uint8_t pre[12];
    size_t got;
    int rc = npy_src_read(s, pre, 8, &got, e);
    if (rc) {
        return rc;
    }
    if (got < 6 || memcmp(pre, "\x93NUMPY", 6) != 0) {
        return err_set(e, ERR_FORMAT, "%s: not a NumPy .npy file (no \\x93NUMPY magic)", label);
    }
    if (got < 8) {
        return err_set(e, ERR_FORMAT, "%s: file ends after %zu bytes, inside the .npy preamble",
                       label, got);
    }
    unsigned major = pre[6], minor = pre[7];
    if (major < 1 || major > 3) {
        return err_set(e, ERR_UNSUPPORTED, "%s: .npy format version %u.%u is not supported "
                       "(only 1.0, 2.0 and 3.0)", label, major, minor);
    }
    size_t lsize = major == 1 ? 2 : 4;
    rc = npy_src_read(s, pre + 8, lsize, &got, e);
    if (rc) {
        return rc;
    }
    if (got < lsize) {
        return err_set(e, ERR_FORMAT, "%s: file ends inside the .npy header length", label);
    }
    uint32_t hlen = major == 1 ? (uint32_t)(pre[8] | pre[9] << 8)
                  : (uint32_t)pre[8] | (uint32_t)pre[9] << 8 | (uint32_t)pre[10] << 16
                    | (uint32_t)pre[11] << 24;
    if (hlen > NPY_HEADER_MAX) {
        return err_set(e, ERR_FORMAT, "%s: header length is %lu bytes; at most %u allowed",
                       label, (unsigned long)hlen, NPY_HEADER_MAX);
    }
    char *text = alloc_array((size_t)hlen + 1, 1, label, e);
    if (!text) {
        return ERR_NOMEM;
    }
    rc = npy_src_read(s, text, hlen, &got, e);
    if (!rc && got < hlen) {
        rc = err_set(e, ERR_FORMAT, "%s: file ends inside the header (%zu of %lu bytes)", label,
                     got, (unsigned long)hlen);
    }
    NpyHdr h;
    if (!rc) {
        text[hlen] = '\0';
        /* NUL bytes would end the text early: a header must be plain text. */
        if (strlen(text) != hlen) {
            size_t t = strlen(text);
            while (t < hlen && text[t] == '\0') {
                t++;
            }
            if (t < hlen) {
                rc = err_set(e, ERR_FORMAT, "%s: header holds a NUL byte", label);
            }
        }
    }
    if (!rc) {
        rc = npy_dict(text, &h, label, e);
    }
    alloc_free(text);
    if (rc) {
        return rc;
    }
    VolType t = VOL_TYPE_NONE;
    bool swap = false;
    int64_t d[3];
    rc = npy_descr_type(&h, &t, &swap, label, e);
    if (!rc) {
        rc = npy_dims(&h, d, label, e);
    }
    if (!rc) {
        rc = vol_dims_check(d, t, label, e);
    }
    if (rc) {
        return rc;
    }
    size_t dim[3] = { (size_t)d[0], (size_t)d[1], (size_t)d[2] };
    Vol *v = vol_new(t, dim, label, e);
    if (!v) {
        return ERR_NOMEM;
    }
    size_t need = vol_bytes(v);
    rc = npy_src_read(s, v->data, need, &got, e);
    if (!rc && got < need) {
        char sh[160];
        npy_shape_str(&h, sh, sizeof sh);
        rc = err_set(e, ERR_FORMAT, "%s: array data is %zu bytes; shape %s of '%s' needs %zu "
                     "(truncated file?)", label, got, sh, h.descr, need);
    }
    if (rc) {
        vol_unref(v);
        return rc;
    }
    if (swap) {
        bswap_array(v->data, vol_count(v), vol_type_size(t));
    }
    if (h.fortran && (v->dim[1] > 1 || v->dim[2] > 1)) {
        /* Show what numpy shows: the last logical axis is x in either order,
         * so a Fortran array's axes are reversed (a transpose). */
        Vol *c = npy_axes_reverse(v, label, e);
        vol_unref(v);
        if (!c) {
            return ERR_NOMEM;
        }
        v = c;
    }
    Mat4 m;
    mat4_identity(&m);
    m.m[0][0] = -1.0;
    m.m[1][1] = -1.0;
    vol_geometry_set(v, &m, VOL_XFORM_NONE);
    snprintf(v->format, sizeof v->format, "%s", fmt);
    char sh[160];
    npy_shape_str(&h, sh, sizeof sh);
    snprintf(v->descrip, sizeof v->descrip, "descr '%.12s', shape %.36s, %s order", h.descr, sh,
             h.fortran ? "Fortran" : "C");
    *out = v;
    return ERR_OK;
}

/* ---- zip ------------------------------------------------------------------- */

static uint16_t
npy_rd16(const uint8_t *p)
{
    return (uint16_t)(p[0] | p[1] << 8);
}

static uint32_t
npy_rd32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static uint64_t
npy_rd64(const uint8_t *p)
{
    return (uint64_t)npy_rd32(p) | (uint64_t)npy_rd32(p + 4) << 32;
}

static bool
npy_name_has_npy(const uint8_t *name, size_t n)
{
    return n > 4 && strncasecmp((const char *)name + n - 4, ".npy", 4) == 0;
}

typedef struct NpyZipEntry {
    char name[256];         /* printable copy for messages */
    unsigned method, flags;
    uint32_t crc;
    uint64_t csize, usize, local_off;
} NpyZipEntry;

typedef struct NpyZipDir {
    uint64_t entries, cd_off, cd_size;
} NpyZipDir;

static int
npy_zip_eocd(const uint8_t *b, size_t len, NpyZipDir *z, const char *path, Err *e)
{
    if (len < 22) {
        return err_set(e, ERR_FORMAT, "%s: only %zu bytes; too short for a zip archive", path,
                       len);
    }
    size_t lo = len > NPY_EOCD_SEARCH ? len - NPY_EOCD_SEARCH : 0;
    size_t at = SIZE_MAX;
    for (size_t i = len - 22 + 1; i-- > lo;) {
        if (npy_rd32(b + i) == NPY_SIG_EOCD && i + 22 + npy_rd16(b + i + 20) <= len) {
            at = i;
            break;
        }
    }
    if (at == SIZE_MAX) {
        return err_set(e, ERR_FORMAT, "%s: no zip end-of-central-directory record "
                       "(truncated or not a zip archive)", path);
    }
    const uint8_t *r = b + at;
    unsigned disk = npy_rd16(r + 4), cd_disk = npy_rd16(r + 6);
    z->entries = npy_rd16(r + 10);
    z->cd_size = npy_rd32(r + 12);
    z->cd_off = npy_rd32(r + 16);
    bool saturated = disk == 0xFFFF || cd_disk == 0xFFFF || z->entries == 0xFFFF
                     || z->cd_size == 0xFFFFFFFFu || z->cd_off == 0xFFFFFFFFu;
    if (at >= 20 && npy_rd32(b + at - 20) == NPY_SIG_LOC64) {
        uint64_t off = npy_rd64(b + at - 20 + 8);
        if (off > at - 20 || at - 20 - off < 56 || npy_rd32(b + off) != NPY_SIG_EOCD64) {
            return err_set(e, ERR_FORMAT, "%s: ZIP64 end record locator points to offset %llu, "
                           "where no ZIP64 end record is", path, (unsigned long long)off);
        }
        const uint8_t *q = b + off;
        disk = npy_rd32(q + 16) == 0 ? 0 : 1;
        cd_disk = npy_rd32(q + 20) == 0 ? 0 : 1;
        z->entries = npy_rd64(q + 32);
        z->cd_size = npy_rd64(q + 40);
        z->cd_off = npy_rd64(q + 48);
    } else if (saturated) {
        return err_set(e, ERR_FORMAT, "%s: zip end record needs ZIP64 values, but there is no "
                       "ZIP64 end record", path);
    }
    if (disk != 0 || cd_disk != 0) {
        return err_set(e, ERR_UNSUPPORTED, "%s: multi-volume (split) zip archives are not "
                       "supported", path);
    }
    if (z->cd_off > at || z->cd_size > at - z->cd_off) {
        return err_set(e, ERR_FORMAT, "%s: zip central directory (offset %llu, %llu bytes) "
                       "lies outside the file", path, (unsigned long long)z->cd_off,
                       (unsigned long long)z->cd_size);
    }
    return ERR_OK;
}

/* The zip64 extended information extra field: 8-byte values for the 32-bit
 * fields that are 0xFFFFFFFF, in the order usize, csize, offset. */
static int
npy_zip64_extra(const uint8_t *x, size_t xlen, NpyZipEntry *en, const char *path, Err *e)
{
    bool need_u = en->usize == 0xFFFFFFFFu, need_c = en->csize == 0xFFFFFFFFu;
    bool need_o = en->local_off == 0xFFFFFFFFu;
    if (!need_u && !need_c && !need_o) {
        return ERR_OK;
    }
    size_t p = 0;
    while (xlen - p >= 4) {
        unsigned id = npy_rd16(x + p), sz = npy_rd16(x + p + 2);
        if (sz > xlen - p - 4) {
            break;
        }
        if (id == 0x0001) {
            const uint8_t *f = x + p + 4;
            size_t have = sz, k = 0;
            uint64_t *dst[3] = { need_u ? &en->usize : NULL, need_c ? &en->csize : NULL,
                                 need_o ? &en->local_off : NULL };
            for (int i = 0; i < 3; i++) {
                if (!dst[i]) {
                    continue;
                }
                if (have - k < 8) {
                    return err_set(e, ERR_FORMAT, "%s: member %s: ZIP64 extra field is too "
                                   "short (%u bytes)", path, en->name, sz);
                }
                *dst[i] = npy_rd64(f + k);
                k += 8;
            }
            return ERR_OK;
        }
        p += 4 + (size_t)sz;
    }
    return err_set(e, ERR_FORMAT, "%s: member %s needs ZIP64 sizes, but has no ZIP64 extra "
                   "field", path, en->name);
}

static bool
npy_member_match(const uint8_t *name, size_t n, const char *member)
{
    if (!member) {
        return npy_name_has_npy(name, n);
    }
    size_t m = strlen(member);
    if (n == m && memcmp(name, member, m) == 0) {
        return true;
    }
    return n == m + 4 && memcmp(name, member, m) == 0 && memcmp(name + m, ".npy", 4) == 0;
}

static void
npy_name_copy(char *dst, size_t cap, const uint8_t *src, size_t n)
{
    size_t k = 0;
    for (size_t i = 0; i < n && k + 1 < cap; i++) {
        dst[k++] = (src[i] >= 32 && src[i] < 127) ? (char)src[i] : '?';
    }
    dst[k] = '\0';
}

static int
npy_zip_find(const uint8_t *b, size_t len, const char *path, const char *member,
             NpyZipEntry *en, Err *e)
{
    NpyZipDir z = { 0, 0, 0 };
    int rc = npy_zip_eocd(b, len, &z, path, e);
    if (rc) {
        return rc;
    }
    char names[160] = "";
    size_t nlist = 0;
    size_t p = (size_t)z.cd_off, end = (size_t)(z.cd_off + z.cd_size);
    for (uint64_t k = 0; k < z.entries; k++) {
        if (end - p < 46 || npy_rd32(b + p) != NPY_SIG_CDIR) {
            return err_set(e, ERR_FORMAT, "%s: zip central directory entry %llu is truncated "
                           "or corrupt", path, (unsigned long long)k + 1);
        }
        const uint8_t *c = b + p;
        size_t nlen = npy_rd16(c + 28), xlen = npy_rd16(c + 30), clen = npy_rd16(c + 32);
        if (46 + nlen + xlen + clen > end - p) {
            return err_set(e, ERR_FORMAT, "%s: zip central directory entry %llu runs past "
                           "the directory's end", path, (unsigned long long)k + 1);
        }
        const uint8_t *name = c + 46;
        if (npy_member_match(name, nlen, member)) {
            memset(en, 0, sizeof *en);
            npy_name_copy(en->name, sizeof en->name, name, nlen);
            en->flags = npy_rd16(c + 8);
            en->method = npy_rd16(c + 10);
            en->crc = npy_rd32(c + 16);
            en->csize = npy_rd32(c + 20);
            en->usize = npy_rd32(c + 24);
            en->local_off = npy_rd32(c + 42);
            return npy_zip64_extra(name + nlen, xlen, en, path, e);
        }
        if (nlist < sizeof names - 1) {
            char one[64];
            npy_name_copy(one, sizeof one, name, nlen);
            nlist += (size_t)snprintf(names + nlist, sizeof names - nlist, "%s%s",
                                      nlist ? ", " : "", one);
        }
        p += 46 + nlen + xlen + clen;
    }
    if (!member) {
        return err_set(e, ERR_FORMAT, "%s: zip archive holds no .npy member (members: %s)", path,
                       nlist ? names : "none");
    }
    return err_set(e, ERR_RANGE, "%s: zip archive has no member '%s' (members: %s)", path,
                   member, nlist ? names : "none");
}

static const char *
npy_method_name(unsigned m)
{
    switch (m) {
    case 1: return "shrink";
    case 6: return "implode";
    case 9: return "deflate64";
    case 12: return "bzip2";
    case 14: return "lzma";
    case 93: return "zstandard";
    case 95: return "xz";
    case 98: return "ppmd";
    default: return "unknown";
    }
}

static int
npy_zip_read(Vol **out, const char *path, const char *member, Err *e)
{
    char *buf;
    size_t len;
    int rc = rfile_slurp(path, NPY_SLURP_MAX, &buf, &len, e);
    if (rc) {
        return rc;
    }
    const uint8_t *b = (const uint8_t *)buf;
    NpyZipEntry en;
    rc = npy_zip_find(b, len, path, member, &en, e);
    char label[NPY_LABEL_MAX];
    if (!rc) {
        snprintf(label, sizeof label, "%s: %s", path, en.name);
    }
    uint64_t data = 0;
    if (!rc) {
        const uint64_t o = en.local_off;
        if (o > len || len - o < 30 || npy_rd32(b + o) != NPY_SIG_LOCAL) {
            rc = err_set(e, ERR_FORMAT, "%s: no local file header at offset %llu", label,
                         (unsigned long long)o);
        } else {
            data = o + 30 + npy_rd16(b + o + 26) + npy_rd16(b + o + 28);
            if (data > len || en.csize > len - data) {
                rc = err_set(e, ERR_FORMAT, "%s: member data (%llu bytes at offset %llu) runs "
                             "past the end of the file (%zu bytes; truncated archive?)", label,
                             (unsigned long long)en.csize, (unsigned long long)data, len);
            }
        }
    }
    if (!rc && (en.flags & 1)) {
        rc = err_set(e, ERR_UNSUPPORTED, "%s: member is encrypted", label);
    }
    if (!rc && en.method != 0 && en.method != 8) {
        rc = err_set(e, ERR_UNSUPPORTED, "%s: compression method %u (%s) is not supported; "
                     "only stored (0) and deflate (8)", label, en.method,
                     npy_method_name(en.method));
    }
    if (!rc && en.method == 0 && en.csize != en.usize) {
        rc = err_set(e, ERR_FORMAT, "%s: stored member has compressed size %llu but size %llu",
                     label, (unsigned long long)en.csize, (unsigned long long)en.usize);
    }
    NpySrc s;
    memset(&s, 0, sizeof s);
    if (!rc) {
        s.kind = en.method == 0 ? NPY_SRC_MEM : NPY_SRC_INFLATE;
        s.mem = b + data;
        s.mem_len = (size_t)en.csize;
        s.out_max = en.usize;
        s.crc = (uint32_t)crc32(0L, Z_NULL, 0);
        s.label = label;
        if (s.kind == NPY_SRC_INFLATE) {
            int zr = inflateInit2(&s.zs, -15);
            if (zr != Z_OK) {
                rc = err_set(e, ERR_NOMEM, "%s: cannot start inflating (zlib error %d)", label,
                             zr);
            } else {
                s.zs_init = true;
            }
        }
    }
    if (!rc) {
        char fmt[48];
        snprintf(fmt, sizeof fmt, "NumPy .npz (%.32s)", en.name);
        rc = npy_parse(&s, label, fmt, out, e);
    }
    if (!rc) {
        rc = npy_src_finish(&s, en.crc, e);
        if (rc) {
            vol_unref(*out);
            *out = NULL;
        }
    }
    if (s.zs_init) {
        inflateEnd(&s.zs);
    }
    alloc_free(buf);
    return rc;
}

/* ---- public --------------------------------------------------------------- */

bool
npy_probe(const char *path)
{
    RFile f;
    if (rfile_open(&f, path, NULL)) {
        return false;
    }
    uint8_t b[30 + 1024];
    size_t got = 0;
    int rc = rfile_read_some(&f, b, sizeof b, &got, NULL);
    rfile_close(&f);
    if (rc) {
        return false;
    }
    if (got >= 6 && memcmp(b, "\x93NUMPY", 6) == 0) {
        return true;
    }
    if (got >= 30 && npy_rd32(b) == NPY_SIG_LOCAL) {
        size_t n = npy_rd16(b + 26);
        return 30 + n <= got && npy_name_has_npy(b + 30, n);
    }
    return false;
}

int
npy_read(Vol **out, const char *path, const char *member, Err *e)
{
    *out = NULL;
    RFile f;
    int rc = rfile_open(&f, path, e);
    if (rc) {
        return rc;
    }
    uint8_t mg[4];
    size_t got = 0;
    rc = rfile_read_some(&f, mg, sizeof mg, &got, e);
    rfile_close(&f);
    if (rc) {
        return rc;
    }
    if (got == 4 && (npy_rd32(mg) == NPY_SIG_LOCAL || npy_rd32(mg) == NPY_SIG_EOCD)) {
        return npy_zip_read(out, path, member, e);
    }
    if (member) {
        return err_set(e, ERR_RANGE, "%s: is not an .npz archive, so it has no member '%s'",
                       path, member);
    }
    rc = rfile_open(&f, path, e);
    if (rc) {
        return rc;
    }
    NpySrc s;
    memset(&s, 0, sizeof s);
    s.kind = NPY_SRC_FILE;
    s.rf = &f;
    s.label = path;
    rc = npy_parse(&s, path, f.compressed ? "NumPy .npy (gzip)" : "NumPy .npy", out, e);
    rfile_close(&f);
    return rc;
}
