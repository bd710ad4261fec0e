/* mha.c - MetaImage (.mha / .mhd) reader and writer.
 *
 * Geometry.  MetaImage stores positions in ITK's LPS+ frame:
 *   p_lps = D * diag(ElementSpacing) * ijk + Offset
 * where D is the direction-cosine matrix whose column c is the direction of
 * index axis c.  TransformMatrix lists D column by column (column-major):
 * the first N numbers are the direction of the i axis, so
 * D[row][col] = TransformMatrix[col * N + row].  This is what ITK's
 * MetaImageIO does on read (SetDirection(i, TransformMatrix[i*N .. i*N+N-1]))
 * and what the MetaIO maintainers confirm ("the storage in the meta-io image
 * is in column major order", ITK discourse "MetaIO image rotation
 * conventions").  anamica's RAS is reached with diag(-1, -1, 1) on the left,
 * whether or not the file has a TransformMatrix, so a file reads the same
 * with or without an identity matrix.
 *
 * HeaderSize follows current MetaIO: an absolute offset into the file that
 * holds the data (for LOCAL, the .mha itself, so it must lie past the text
 * header); -1 means the data are the last bytes of that file.
 *
 * Writing.  MetaImage has no value scaling, so a volume with slope != 1 or
 * inter != 0 is written as MET_FLOAT holding the scaled values; otherwise the
 * native type is written bit-exact, little endian.  A single slice is written
 * with NDims = 2 when its geometry fits in 2-D (the slice is axial in LPS,
 * z offset 0 and z spacing 1); otherwise NDims = 3 with DimSize nx ny 1, so
 * no geometry is lost.
 */
#include "mha.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <zlib.h>

#include "../core/alloc.h"
#include "../core/bswap.h"
#include "afile.h"
#include "rfile.h"

#define MHA_HEADER_MAX 65536      /* text header bytes read before giving up */
#define MHA_CHUNK (1u << 20)      /* bytes per data write / discard step */
#define MHA_ZIN (1u << 16)        /* compressed bytes read per step */
#define MHA_MAXN 16               /* numbers kept per key (4x4 TransformMatrix) */
#define MHA_PATH_MAX 2048

/* MetaImage element type names by VolType; MET_LONG and MET_ULONG are 4-byte
 * in MetaIO, so they are read as int32/uint32 as well. */
static const char *const mha_type_names[VOL_TYPE_COUNT] = {
    [VOL_U8] = "MET_UCHAR", [VOL_I8] = "MET_CHAR",
    [VOL_I16] = "MET_SHORT", [VOL_U16] = "MET_USHORT",
    [VOL_I32] = "MET_INT", [VOL_U32] = "MET_UINT",
    [VOL_F32] = "MET_FLOAT", [VOL_F64] = "MET_DOUBLE",
};

typedef struct MhaHdr {
    int ndims;                       /* 0 until NDims is read */
    double dim[MHA_MAXN];
    int n_dim;                       /* -1: DimSize missing */
    VolType type;
    char type_name[64];
    double spacing[MHA_MAXN], elsize[MHA_MAXN], offset[MHA_MAXN], tm[MHA_MAXN];
    int n_spacing, n_elsize, n_offset, n_tm;
    bool msb, compressed, binary;
    int64_t csize;                   /* CompressedDataSize; -1 unknown */
    int64_t header_size;             /* HeaderSize; 0 none, -1 data at the end */
    int64_t channels;
    bool has_datafile;
    char datafile[1024];
    uint64_t data_start;             /* first byte after the ElementDataFile line */
    char comment[81];
} MhaHdr;

/* Parses up to max whitespace-separated finite numbers; false on junk or too many. */
static bool
mha_numbers(const char *s, double *out, int max, int *n)
{
    *n = 0;
    for (;;) {
        while (*s == ' ' || *s == '\t') {
            s++;
        }
        if (*s == '\0') {
            return *n > 0;
        }
        if (*n == max) {
            return false;
        }
        char *end;
        errno = 0;
        double x = strtod(s, &end);
        if (end == s || (errno == ERANGE && fabs(x) > 1) || !isfinite(x)) {
            return false;
        }
        if (*end != '\0' && *end != ' ' && *end != '\t') {
            return false;
        }
        out[(*n)++] = x;
        s = end;
    }
}

static int
mha_bool(const char *path, const char *key, const char *val, bool *out, Err *e)
{
    if (!strcasecmp(val, "true") || !strcmp(val, "1") || !strcasecmp(val, "yes")) {
        *out = true;
    } else if (!strcasecmp(val, "false") || !strcmp(val, "0") || !strcasecmp(val, "no")) {
        *out = false;
    } else {
        return err_set(e, ERR_FORMAT, "%s: %s = '%s' is neither True nor False", path, key, val);
    }
    return ERR_OK;
}

static int
mha_int(const char *path, const char *key, const char *val, int64_t lo, int64_t *out, Err *e)
{
    double x;
    int n;
    if (!mha_numbers(val, &x, 1, &n) || x != floor(x) || x < (double)lo || x > 9e15) {
        return err_set(e, ERR_FORMAT, "%s: %s = '%s' is not a whole number >= %lld", path, key,
                       val, (long long)lo);
    }
    *out = (int64_t)x;
    return ERR_OK;
}

static int
mha_list(const char *path, const char *key, const char *val, double *out, int *n, Err *e)
{
    if (!mha_numbers(val, out, MHA_MAXN, n)) {
        return err_set(e, ERR_FORMAT, "%s: %s = '%.60s' is not a list of at most %d numbers",
                       path, key, val, MHA_MAXN);
    }
    return ERR_OK;
}

static bool
mha_key_is(const char *key, const char *a, const char *b, const char *c)
{
    return !strcasecmp(key, a) || (b && !strcasecmp(key, b)) || (c && !strcasecmp(key, c));
}

/* Records one "Key = Value" pair; unknown keys are allowed by MetaImage. */
static int
mha_key(MhaHdr *h, const char *path, const char *key, const char *val, Err *e)
{
    int64_t x;
    int rc = ERR_OK;
    if (mha_key_is(key, "ObjectType", NULL, NULL)) {
        if (strcasecmp(val, "Image") != 0) {
            return err_set(e, ERR_UNSUPPORTED, "%s: ObjectType is '%.40s'; only Image is "
                           "supported", path, val);
        }
    } else if (mha_key_is(key, "NDims", NULL, NULL)) {
        if ((rc = mha_int(path, key, val, 0, &x, e)) != 0) {
            return rc;
        }
        if (x < 2 || x > 4) {
            return err_set(e, ERR_UNSUPPORTED, "%s: NDims = %lld; only 2, 3 or 4 dimensions "
                           "are supported", path, (long long)x);
        }
        h->ndims = (int)x;
    } else if (mha_key_is(key, "DimSize", NULL, NULL)) {
        rc = mha_list(path, key, val, h->dim, &h->n_dim, e);
    } else if (mha_key_is(key, "ElementType", NULL, NULL)) {
        snprintf(h->type_name, sizeof h->type_name, "%s", val);
        h->type = VOL_TYPE_NONE;
        for (int t = VOL_TYPE_NONE + 1; t < VOL_TYPE_COUNT; t++) {
            if (!strcasecmp(val, mha_type_names[t])) {
                h->type = (VolType)t;
            }
        }
        if (!strcasecmp(val, "MET_LONG")) {
            h->type = VOL_I32;
        } else if (!strcasecmp(val, "MET_ULONG")) {
            h->type = VOL_U32;
        }
        if (h->type == VOL_TYPE_NONE) {
            return err_set(e, ERR_UNSUPPORTED, "%s: ElementType %.40s is not supported (use "
                           "MET_UCHAR, MET_CHAR, MET_SHORT, MET_USHORT, MET_INT, MET_UINT, "
                           "MET_FLOAT or MET_DOUBLE)", path, val);
        }
    } else if (mha_key_is(key, "ElementSpacing", NULL, NULL)) {
        rc = mha_list(path, key, val, h->spacing, &h->n_spacing, e);
    } else if (mha_key_is(key, "ElementSize", NULL, NULL)) {
        rc = mha_list(path, key, val, h->elsize, &h->n_elsize, e);
    } else if (mha_key_is(key, "Offset", "Position", "Origin")) {
        rc = mha_list(path, key, val, h->offset, &h->n_offset, e);
    } else if (mha_key_is(key, "TransformMatrix", "Rotation", "Orientation")) {
        rc = mha_list(path, key, val, h->tm, &h->n_tm, e);
    } else if (mha_key_is(key, "BinaryData", NULL, NULL)) {
        rc = mha_bool(path, key, val, &h->binary, e);
    } else if (mha_key_is(key, "BinaryDataByteOrderMSB", "ElementByteOrderMSB", NULL)) {
        rc = mha_bool(path, key, val, &h->msb, e);
    } else if (mha_key_is(key, "CompressedData", NULL, NULL)) {
        rc = mha_bool(path, key, val, &h->compressed, e);
    } else if (mha_key_is(key, "CompressedDataSize", NULL, NULL)) {
        rc = mha_int(path, key, val, 0, &h->csize, e);
    } else if (mha_key_is(key, "HeaderSize", NULL, NULL)) {
        rc = mha_int(path, key, val, -1, &h->header_size, e);
    } else if (mha_key_is(key, "ElementNumberOfChannels", NULL, NULL)) {
        rc = mha_int(path, key, val, 0, &h->channels, e);
    } else if (mha_key_is(key, "Comment", NULL, NULL)) {
        snprintf(h->comment, sizeof h->comment, "%s", val);
    } else if (mha_key_is(key, "ElementDataFile", NULL, NULL)) {
        if (strlen(val) >= sizeof h->datafile) {
            return err_set(e, ERR_FORMAT, "%s: ElementDataFile name is too long", path);
        }
        snprintf(h->datafile, sizeof h->datafile, "%s", val);
        h->has_datafile = true;
    }
    return rc;
}

/* Reads and parses the text header: at most MHA_HEADER_MAX bytes, up to and
 * including the ElementDataFile line. */
static int
mha_header_read(MhaHdr *h, const char *path, Err *e)
{
    memset(h, 0, sizeof *h);
    h->n_dim = -1;
    h->binary = true;
    h->csize = -1;
    h->channels = 1;
    RFile f;
    int rc = rfile_open(&f, path, e);
    if (rc) {
        return rc;
    }
    char *buf = alloc_array(MHA_HEADER_MAX + 1, 1, "MetaImage header", e);
    if (!buf) {
        rfile_close(&f);
        return ERR_NOMEM;
    }
    size_t got = 0;
    rc = rfile_read_some(&f, buf, MHA_HEADER_MAX, &got, e);
    rfile_close(&f);
    size_t pos = 0;
    int line = 0;
    while (!rc && pos < got && !h->has_datafile) {
        line++;
        char *s = buf + pos;
        char *nl = memchr(s, '\n', got - pos);
        if (!nl && got == MHA_HEADER_MAX) {
            rc = err_set(e, ERR_FORMAT, "%s: no ElementDataFile in the first %d KiB of the "
                         "header", path, MHA_HEADER_MAX / 1024);
            break;
        }
        size_t len = nl ? (size_t)(nl - s) : got - pos;
        pos += len + (nl ? 1 : 0);
        if (memchr(s, '\0', len)) {
            rc = err_set(e, ERR_FORMAT, "%s: header line %d holds binary bytes before any "
                         "ElementDataFile; not a MetaImage header", path, line);
            break;
        }
        s[len] = '\0';
        while (len && (s[len - 1] == '\r' || s[len - 1] == ' ' || s[len - 1] == '\t')) {
            s[--len] = '\0';
        }
        while (*s == ' ' || *s == '\t') {
            s++;
        }
        if (*s == '\0') {
            continue;
        }
        char *eq = strchr(s, '=');
        if (!eq) {
            rc = err_set(e, ERR_FORMAT, "%s: header line %d ('%.40s') is not 'Key = Value'",
                         path, line, s);
            break;
        }
        char *kend = eq;
        while (kend > s && (kend[-1] == ' ' || kend[-1] == '\t')) {
            kend--;
        }
        *kend = '\0';
        char *val = eq + 1;
        while (*val == ' ' || *val == '\t') {
            val++;
        }
        rc = mha_key(h, path, s, val, e);
        h->data_start = pos;
    }
    alloc_free(buf);
    if (!rc && !h->has_datafile) {
        rc = err_set(e, ERR_FORMAT, "%s: header has no ElementDataFile (it must be the last "
                     "key)", path);
    }
    return rc;
}

/* Checks the parsed header for consistency before anything is allocated. */
static int
mha_header_check(MhaHdr *h, const char *path, Err *e)
{
    if (h->n_dim < 0) {
        return err_set(e, ERR_FORMAT, "%s: header has no DimSize", path);
    }
    if (!h->type_name[0]) {
        return err_set(e, ERR_FORMAT, "%s: header has no ElementType", path);
    }
    if (!h->ndims) {
        return err_set(e, ERR_FORMAT, "%s: header has no NDims", path);
    }
    if (h->n_dim != h->ndims) {
        return err_set(e, ERR_FORMAT, "%s: DimSize has %d values but NDims = %d", path,
                       h->n_dim, h->ndims);
    }
    for (int i = 0; i < h->n_dim; i++) {
        if (h->dim[i] != floor(h->dim[i])) {
            return err_set(e, ERR_FORMAT, "%s: DimSize value %g is not a whole number", path,
                           h->dim[i]);
        }
    }
    if (!h->binary) {
        return err_set(e, ERR_UNSUPPORTED, "%s: BinaryData = False (text samples) is not "
                       "supported", path);
    }
    if (h->channels != 1) {
        return err_set(e, ERR_UNSUPPORTED, "%s: ElementNumberOfChannels = %lld; only 1 "
                       "channel per voxel is supported", path, (long long)h->channels);
    }
    int sd = h->ndims < 3 ? h->ndims : 3;
    const double *sp = h->n_spacing ? h->spacing : h->elsize;
    int nsp = h->n_spacing ? h->n_spacing : h->n_elsize;
    const char *spkey = h->n_spacing ? "ElementSpacing" : "ElementSize";
    if (nsp) {
        if (nsp < sd) {
            return err_set(e, ERR_FORMAT, "%s: %s has %d values; NDims = %d needs %d", path,
                           spkey, nsp, h->ndims, h->ndims);
        }
        for (int i = 0; i < sd; i++) {
            if (!(sp[i] > 0)) {
                return err_set(e, ERR_FORMAT, "%s: %s value %g must be greater than 0", path,
                               spkey, sp[i]);
            }
        }
        memmove(h->spacing, sp, sizeof h->spacing);
        h->n_spacing = nsp;
    }
    if (h->n_offset && h->n_offset < sd) {
        return err_set(e, ERR_FORMAT, "%s: Offset has %d values; NDims = %d needs %d", path,
                       h->n_offset, h->ndims, h->ndims);
    }
    if (h->n_tm && h->n_tm != h->ndims * h->ndims) {
        return err_set(e, ERR_FORMAT, "%s: TransformMatrix has %d values; NDims = %d needs %d",
                       path, h->n_tm, h->ndims, h->ndims * h->ndims);
    }
    if (h->header_size == -1 && h->compressed && h->csize < 0) {
        return err_set(e, ERR_FORMAT, "%s: HeaderSize = -1 with compressed data needs "
                       "CompressedDataSize", path);
    }
    return ERR_OK;
}

/* ijk -> RAS from the header (see the file comment for the convention). */
static int
mha_geometry(const MhaHdr *h, const char *path, Mat4 *m, VolXform *src, Err *e)
{
    static const double lps_to_ras[3] = { -1.0, -1.0, 1.0 };
    int n = h->ndims, sd = n < 3 ? n : 3;
    double d[3][3] = { { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
    double s[3] = { 1, 1, 1 }, o[3] = { 0, 0, 0 };
    for (int c = 0; c < sd; c++) {
        for (int r = 0; r < sd && h->n_tm; r++) {
            d[r][c] = h->tm[c * n + r];
        }
        if (h->n_spacing) {
            s[c] = h->spacing[c];
        }
        if (h->n_offset) {
            o[c] = h->offset[c];
        }
    }
    mat4_identity(m);
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) {
            m->m[r][c] = lps_to_ras[r] * d[r][c] * s[c];
        }
        m->m[r][3] = lps_to_ras[r] * o[r];
    }
    if (!mat4_is_valid_affine(m)) {
        return err_set(e, ERR_FORMAT, "%s: TransformMatrix and ElementSpacing give a singular "
                       "index-to-patient matrix", path);
    }
    *src = (h->n_tm || h->n_offset) ? VOL_XFORM_HEADER : VOL_XFORM_NONE;
    return ERR_OK;
}

/* Size of the (decompressed, if gzip) content of a file. */
static int
mha_content_size(const char *path, uint64_t *size, Err *e)
{
    RFile f;
    int rc = rfile_open(&f, path, e);
    if (rc) {
        return rc;
    }
    if (!f.compressed) {
        struct stat st;
        rfile_close(&f);
        if (stat(path, &st) != 0) {
            return err_set(e, ERR_IO, "%s: cannot stat: %s", path, strerror(errno));
        }
        *size = (uint64_t)st.st_size;
        return ERR_OK;
    }
    unsigned char tmp[8192];
    size_t got;
    *size = 0;
    do {
        rc = rfile_read_some(&f, tmp, sizeof tmp, &got, e);
        *size += got;
    } while (!rc && got == sizeof tmp);
    rfile_close(&f);
    return rc;
}

/* Inflates a zlib (or gzip) stream from f: the first `skip` output bytes are
 * dropped, the next n go to out.  Never writes more than n bytes and never
 * reads more than csize input bytes (csize < 0: unknown). */
static int
mha_inflate(RFile *f, unsigned char *out, uint64_t skip, size_t n, int64_t csize, Err *e)
{
    z_stream z;
    memset(&z, 0, sizeof z);
    if (inflateInit2(&z, 15 + 32) != Z_OK) {
        return err_set(e, ERR_NOMEM, "%s: cannot start zlib", f->path);
    }
    unsigned char *in = alloc_array(MHA_ZIN, 1, "compressed input buffer", e);
    unsigned char *junk = skip ? alloc_array(MHA_CHUNK, 1, "frame skip buffer", e) : NULL;
    int rc = (!in || (skip && !junk)) ? ERR_NOMEM : ERR_OK;
    uint64_t in_left = csize >= 0 ? (uint64_t)csize : UINT64_MAX, in_used = 0;
    uint64_t total = skip + n, done = 0;
    while (!rc && done < total) {
        if (z.avail_in == 0) {
            size_t got = 0;
            size_t want = in_left < MHA_ZIN ? (size_t)in_left : MHA_ZIN;
            if (want && (rc = rfile_read_some(f, in, want, &got, e)) != 0) {
                break;
            }
            if (got == 0) {
                rc = err_set(e, ERR_FORMAT, "%s: compressed data end after %llu bytes, having "
                             "given %llu of the %llu bytes the header promises", f->path,
                             (unsigned long long)in_used, (unsigned long long)done,
                             (unsigned long long)total);
                break;
            }
            in_left -= got;
            in_used += got;
            z.next_in = in;
            z.avail_in = (unsigned)got;
        }
        uint64_t room;
        if (done < skip) {
            z.next_out = junk;
            room = skip - done < MHA_CHUNK ? skip - done : MHA_CHUNK;
        } else {
            z.next_out = out + (done - skip);
            room = total - done < (1u << 30) ? total - done : (1u << 30);
        }
        z.avail_out = (unsigned)room;
        int zr = inflate(&z, Z_NO_FLUSH);
        done += room - z.avail_out;
        if (zr == Z_STREAM_END) {
            if (done < total) {
                rc = err_set(e, ERR_FORMAT, "%s: compressed stream ends after %llu of the %llu "
                             "bytes the header promises", f->path, (unsigned long long)done,
                             (unsigned long long)total);
            }
            break;
        }
        if (zr != Z_OK && !(zr == Z_BUF_ERROR && z.avail_in == 0)) {
            rc = err_set(e, ERR_FORMAT, "%s: corrupt compressed data after %llu bytes (zlib: "
                         "%s)", f->path, (unsigned long long)in_used,
                         z.msg ? z.msg : "stream error");
        }
    }
    inflateEnd(&z);
    alloc_free(in);
    alloc_free(junk);
    return rc;
}

/* Resolves ElementDataFile against the header's folder; LOCAL -> the header. */
static int
mha_data_path(const MhaHdr *h, const char *path, char *out, size_t cap, bool *local, Err *e)
{
    const char *name = h->datafile;
    *local = !strcasecmp(name, "LOCAL");
    if (*local) {
        snprintf(out, cap, "%s", path);
        return ERR_OK;
    }
    if (!strncasecmp(name, "LIST", 4) && (name[4] == '\0' || name[4] == ' ')) {
        return err_set(e, ERR_UNSUPPORTED, "%s: ElementDataFile = LIST (one file per slice) "
                       "is not supported", path);
    }
    if (strchr(name, '%') && strchr(name, ' ')) {
        return err_set(e, ERR_UNSUPPORTED, "%s: ElementDataFile = '%.60s' is a numbered file "
                       "pattern, which is not supported", path, name);
    }
    if (!name[0]) {
        return err_set(e, ERR_FORMAT, "%s: ElementDataFile is empty", path);
    }
    const char *slash = strrchr(path, '/');
    int w;
    if (name[0] == '/' || !slash) {
        w = snprintf(out, cap, "%s", name);
    } else {
        w = snprintf(out, cap, "%.*s/%s", (int)(slash - path), path, name);
    }
    if (w < 0 || (size_t)w >= cap) {
        return err_set(e, ERR_RANGE, "%s: data file path is too long", path);
    }
    /* A FIFO or device named by a hostile header would block the open or the read. */
    struct stat st;
    if (stat(out, &st) == 0 && !S_ISREG(st.st_mode)) {
        return err_set(e, ERR_FORMAT, "%s: ElementDataFile %.200s is not a regular file", path,
                       out);
    }
    return ERR_OK;
}

bool
mha_probe(const char *path)
{
    static const char *const keys[] = {
        "ObjectType", "NDims", "ObjectSubType", "Comment", "TransformType", "ID", "ParentID",
        "BinaryData", "AcquisitionDate", "Modality", "Name", "DimSize", "ElementType",
    };
    if (rfile_has_suffix(path, ".mha") || rfile_has_suffix(path, ".mhd")) {
        return true;
    }
    RFile f;
    if (rfile_open(&f, path, NULL)) {
        return false;
    }
    char buf[64];
    size_t got = 0;
    int rc = rfile_read_some(&f, buf, sizeof buf - 1, &got, NULL);
    rfile_close(&f);
    if (rc) {
        return false;
    }
    buf[got] = '\0';
    const char *s = buf;
    while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n') {
        s++;
    }
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        size_t n = strlen(keys[i]);
        if (!strncasecmp(s, keys[i], n)) {
            const char *p = s + n;
            while (*p == ' ' || *p == '\t') {
                p++;
            }
            if (*p == '=') {
                return true;
            }
        }
    }
    return false;
}

int
mha_read(Vol **out, const char *path, int frame, Err *e)
{
    *out = NULL;
    MhaHdr h;
    int rc = mha_header_read(&h, path, e);
    if (!rc) {
        rc = mha_header_check(&h, path, e);
    }
    if (rc) {
        return rc;
    }
    Mat4 m;
    VolXform src = VOL_XFORM_NONE;
    if ((rc = mha_geometry(&h, path, &m, &src, e)) != 0) {
        return rc;
    }
    int64_t d[3] = { 1, 1, 1 };
    for (int i = 0; i < 3 && i < h.ndims; i++) {
        /* Clamped so the conversion is defined; every value up to 9e18 converts
         * exactly, so vol_dims_check's message quotes the file's own number. */
        double x = h.dim[i] > 9e18 ? 9e18 : (h.dim[i] < -9e18 ? -9e18 : h.dim[i]);
        d[i] = (int64_t)x;
    }
    if ((rc = vol_dims_check(d, h.type, path, e)) != 0) {
        return rc;
    }
    double ntd = h.ndims == 4 ? h.dim[3] : 1;
    if (ntd < 1) {
        return err_set(e, ERR_FORMAT, "%s: DimSize gives %.0f frames; it must be at least 1",
                       path, ntd);
    }
    if (ntd > VOL_DIM_MAX) {
        return err_set(e, ERR_RANGE, "%s: %.0f frames is more than %d", path, ntd,
                       VOL_DIM_MAX);
    }
    int nt = (int)ntd;
    int fr = frame < 0 ? 0 : frame;
    if (fr >= nt) {
        return err_set(e, ERR_RANGE, "%s: frame %d is out of range; the file has %d frame%s",
                       path, frame, nt, nt == 1 ? "" : "s");
    }
    char dpath[MHA_PATH_MAX];
    bool local;
    if ((rc = mha_data_path(&h, path, dpath, sizeof dpath, &local, e)) != 0) {
        return rc;
    }
    size_t dim[3] = { (size_t)d[0], (size_t)d[1], (size_t)d[2] };
    uint64_t frame_bytes = (uint64_t)dim[0] * dim[1] * dim[2] * vol_type_size(h.type);
    uint64_t all_bytes = frame_bytes * (uint64_t)nt; /* < 2^51 * 2^16: no overflow */
    uint64_t base = local ? h.data_start : 0;
    if (h.header_size > 0) {
        if ((uint64_t)h.header_size < base) {
            return err_set(e, ERR_FORMAT, "%s: HeaderSize %lld lies inside the %llu-byte text "
                           "header", path, (long long)h.header_size, (unsigned long long)base);
        }
        base = (uint64_t)h.header_size;
    } else if (h.header_size == -1) {
        uint64_t fsize = 0, want = h.compressed ? (uint64_t)h.csize : all_bytes;
        if ((rc = mha_content_size(dpath, &fsize, e)) != 0) {
            err_wrap(e, "%s: ElementDataFile", path);
            return rc;
        }
        if (fsize < base + want) {
            return err_set(e, ERR_FORMAT, "%s: data file %s holds %llu bytes, fewer than the "
                           "%llu bytes of data (HeaderSize = -1)", path, dpath,
                           (unsigned long long)fsize, (unsigned long long)(base + want));
        }
        base = fsize - want;
    }
    RFile f;
    if ((rc = rfile_open(&f, dpath, e)) != 0) {
        if (!local) {
            err_wrap(e, "%s: ElementDataFile", path);
        }
        return rc;
    }
    Vol *v = vol_new(h.type, dim, path, e);
    if (!v) {
        rfile_close(&f);
        return e ? e->code : ERR_NOMEM;
    }
    if (h.compressed) {
        rc = rfile_seek(&f, base, "the compressed data", e);
        if (!rc) {
            rc = mha_inflate(&f, v->data, frame_bytes * (uint64_t)fr, (size_t)frame_bytes,
                             h.csize, e);
        }
    } else {
        rc = rfile_seek(&f, base + frame_bytes * (uint64_t)fr, "the image data", e);
        if (!rc) {
            rc = rfile_read(&f, v->data, (size_t)frame_bytes, "the image data", e);
        }
    }
    rfile_close(&f);
    if (rc) {
        if (!local) {
            err_wrap(e, "%s: ElementDataFile", path);
        }
        vol_unref(v);
        return rc;
    }
    size_t size = vol_type_size(h.type);
    if (size > 1 && h.msb == (bool)bswap_host_is_little()) {
        bswap_array(v->data, vol_count(v), size);
    }
    vol_geometry_set(v, &m, src);
    v->n_frames = nt;
    v->frame = fr;
    snprintf(v->format, sizeof v->format, "%s", h.compressed ? "MetaImage (compressed)"
                                                             : "MetaImage");
    snprintf(v->descrip, sizeof v->descrip, "%s", h.comment);
    *out = v;
    return ERR_OK;
}

/* ---- writing ---- */

/* Where encoded sample bytes go: an AFile, or nowhere (counting only). */
typedef struct MhaSink {
    AFile *af;
    uint64_t count;
} MhaSink;

static int
mha_sink_put(MhaSink *s, const void *buf, size_t n, Err *e)
{
    s->count += n;
    return s->af ? afile_write(s->af, buf, n, e) : ERR_OK;
}

/* The next chunk of little-endian output samples starting at sample *i:
 * a pointer into the volume when no conversion is needed, else into buf. */
static const void *
mha_next_chunk(const Vol *v, bool scaled, size_t *i, unsigned char *buf, size_t *len)
{
    size_t n = vol_count(v), size = scaled ? sizeof(float) : vol_type_size(v->type);
    size_t k = n - *i < MHA_CHUNK / size ? n - *i : MHA_CHUNK / size;
    const void *p;
    if (scaled) {
        float *f = (float *)buf;
        for (size_t j = 0; j < k; j++) {
            f[j] = (float)vol_value_at(v, *i + j);
        }
        p = buf;
    } else {
        p = (const unsigned char *)v->data + *i * size;
    }
    if (size > 1 && !bswap_host_is_little()) {
        if (p != buf) {
            memcpy(buf, p, k * size);
        }
        bswap_array(buf, k, size);
        p = buf;
    }
    *i += k;
    *len = k * size;
    return p;
}

/* Encodes every sample (optionally through zlib) into the sink. */
static int
mha_emit(const Vol *v, bool scaled, bool compress, MhaSink *sink, const char *path, Err *e)
{
    unsigned char *buf = alloc_array(MHA_CHUNK, 1, "MetaImage write buffer", e);
    unsigned char *zbuf = compress ? alloc_array(MHA_CHUNK, 1, "zlib output buffer", e) : NULL;
    if (!buf || (compress && !zbuf)) {
        alloc_free(buf);
        alloc_free(zbuf);
        return ERR_NOMEM;
    }
    z_stream z;
    memset(&z, 0, sizeof z);
    int rc = ERR_OK;
    if (compress && deflateInit(&z, Z_DEFAULT_COMPRESSION) != Z_OK) {
        rc = err_set(e, ERR_NOMEM, "%s: cannot start zlib", path);
        compress = false;
    }
    size_t i = 0, n = vol_count(v);
    bool last = false;
    while (!rc && !last) {
        size_t len = 0;
        const void *p = i < n ? mha_next_chunk(v, scaled, &i, buf, &len) : buf;
        last = i >= n;
        if (!compress) {
            rc = mha_sink_put(sink, p, len, e);
            continue;
        }
        z.next_in = (Bytef *)(uintptr_t)p;
        z.avail_in = (unsigned)len;
        int zr;
        do {
            z.next_out = zbuf;
            z.avail_out = MHA_CHUNK;
            zr = deflate(&z, last ? Z_FINISH : Z_NO_FLUSH);
            if (zr == Z_STREAM_ERROR) {
                rc = err_set(e, ERR_IO, "%s: zlib compression failed", path);
                break;
            }
            rc = mha_sink_put(sink, zbuf, MHA_CHUNK - z.avail_out, e);
        } while (!rc && (z.avail_out == 0 || (last && zr != Z_STREAM_END)));
    }
    if (compress) {
        deflateEnd(&z);
    }
    alloc_free(buf);
    alloc_free(zbuf);
    return rc;
}

/* Appends printf text to a fixed header buffer. */
static void __attribute__((format(printf, 3, 4)))
mha_cat(char *buf, size_t cap, const char *fmt, ...)
{
    size_t n = strlen(buf);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf + n, cap - n, fmt, ap);
    va_end(ap);
}

typedef struct MhaOut {
    int ndims;
    double d[3][3], s[3], o[3];     /* LPS direction, spacing, offset */
} MhaOut;

/* Splits the RAS matrix into MetaImage's LPS direction, spacing and offset. */
static int
mha_out_geometry(const Vol *v, MhaOut *g, const char *path, Err *e)
{
    static const double ras_to_lps[3] = { -1.0, -1.0, 1.0 };
    for (int c = 0; c < 3; c++) {
        double col[3], norm = 0;
        for (int r = 0; r < 3; r++) {
            col[r] = ras_to_lps[r] * v->ijk_to_ras.m[r][c];
            norm += col[r] * col[r];
        }
        norm = sqrt(norm);
        if (!(norm > 0) || !isfinite(norm)) {
            return err_set(e, ERR_RANGE, "%s: the volume's axis %d has no length; cannot "
                           "write its geometry", path, c);
        }
        g->s[c] = norm;
        for (int r = 0; r < 3; r++) {
            g->d[r][c] = col[r] / norm;
        }
        g->o[c] = ras_to_lps[c] * v->ijk_to_ras.m[c][3];
    }
    bool flat = v->dim[2] == 1 && g->d[2][0] == 0 && g->d[2][1] == 0 && g->d[0][2] == 0 &&
                g->d[1][2] == 0 && g->d[2][2] == 1 && g->o[2] == 0 && g->s[2] == 1;
    g->ndims = flat ? 2 : 3;
    return ERR_OK;
}

static void
mha_header_text(char *hdr, size_t cap, const MhaOut *g, const Vol *v, VolType t, bool compress,
                uint64_t csize, const char *datafile)
{
    int n = g->ndims;
    hdr[0] = '\0';
    mha_cat(hdr, cap, "ObjectType = Image\nNDims = %d\nBinaryData = True\n"
            "BinaryDataByteOrderMSB = False\nCompressedData = %s\n", n,
            compress ? "True" : "False");
    if (compress) {
        mha_cat(hdr, cap, "CompressedDataSize = %llu\n", (unsigned long long)csize);
    }
    mha_cat(hdr, cap, "TransformMatrix =");
    for (int c = 0; c < n; c++) {
        for (int r = 0; r < n; r++) {
            mha_cat(hdr, cap, " %.17g", g->d[r][c] + 0.0); /* + 0.0: no "-0" */
        }
    }
    mha_cat(hdr, cap, "\nOffset =");
    for (int r = 0; r < n; r++) {
        mha_cat(hdr, cap, " %.17g", g->o[r] + 0.0);
    }
    mha_cat(hdr, cap, "\nCenterOfRotation =%s\nAnatomicalOrientation = ",
            n == 2 ? " 0 0" : " 0 0 0");
    /* ITK names each axis by the side it starts from: +L is "R", +P "A", +S "I". */
    for (int c = 0; c < n; c++) {
        int best = 0;
        for (int r = 1; r < n; r++) {
            if (fabs(g->d[r][c]) > fabs(g->d[best][c])) {
                best = r;
            }
        }
        mha_cat(hdr, cap, "%c", (g->d[best][c] >= 0 ? "RAI" : "LPS")[best]);
    }
    mha_cat(hdr, cap, "\nElementSpacing =");
    for (int c = 0; c < n; c++) {
        mha_cat(hdr, cap, " %.17g", g->s[c]);
    }
    mha_cat(hdr, cap, "\nDimSize =");
    for (int c = 0; c < n; c++) {
        mha_cat(hdr, cap, " %zu", v->dim[c]);
    }
    mha_cat(hdr, cap, "\nElementType = %s\nElementDataFile = %s\n", mha_type_names[t], datafile);
}

int
mha_write(const char *path, const Vol *v, bool compress, Err *e)
{
    bool local = rfile_has_suffix(path, ".mha");
    if (!local && !rfile_has_suffix(path, ".mhd")) {
        return err_set(e, ERR_USAGE, "%s: a MetaImage file name must end in .mha or .mhd", path);
    }
    if (!vol_type_size(v->type)) {
        return err_set(e, ERR_UNSUPPORTED, "%s: volume has no sample type", path);
    }
    MhaOut g;
    int rc = mha_out_geometry(v, &g, path, e);
    if (rc) {
        return rc;
    }
    bool scaled = v->slope != 1.0 || v->inter != 0.0;
    VolType t = scaled ? VOL_F32 : v->type;
    char hdr[4096];
    if (local) {
        MhaSink count = { NULL, 0 };
        if (compress && (rc = mha_emit(v, scaled, true, &count, path, e)) != 0) {
            return rc;
        }
        mha_header_text(hdr, sizeof hdr, &g, v, t, compress, count.count, "LOCAL");
        AFile af;
        if ((rc = afile_open(&af, path, false, e)) != 0) {
            return rc;
        }
        MhaSink sink = { &af, 0 };
        rc = afile_write(&af, hdr, strlen(hdr), e);
        if (!rc) {
            rc = mha_emit(v, scaled, compress, &sink, path, e);
        }
        if (rc) {
            afile_abort(&af);
            return rc;
        }
        return afile_commit(&af, e);
    }
    /* .mhd: NAME.raw / NAME.zraw beside it, named relative to the header. */
    char dpath[MHA_PATH_MAX];
    size_t stem = strlen(path) - 4;
    int w = snprintf(dpath, sizeof dpath, "%.*s%s", (int)stem, path, compress ? ".zraw" : ".raw");
    if (w < 0 || (size_t)w >= sizeof dpath) {
        return err_set(e, ERR_RANGE, "%s: path is too long", path);
    }
    const char *slash = strrchr(dpath, '/');
    const char *dname = slash ? slash + 1 : dpath;
    if (strlen(dname) > 1000) {
        return err_set(e, ERR_RANGE, "%s: file name is too long", path);
    }
    AFile data, head;
    if ((rc = afile_open(&data, dpath, false, e)) != 0) {
        return rc;
    }
    MhaSink sink = { &data, 0 };
    if ((rc = mha_emit(v, scaled, compress, &sink, dpath, e)) != 0) {
        afile_abort(&data);
        return rc;
    }
    mha_header_text(hdr, sizeof hdr, &g, v, t, compress, sink.count, dname);
    if ((rc = afile_open(&head, path, false, e)) != 0) {
        afile_abort(&data);
        return rc;
    }
    if ((rc = afile_write(&head, hdr, strlen(hdr), e)) != 0) {
        afile_abort(&head);
        afile_abort(&data);
        return rc;
    }
    /* Data first: a header never names data that are not there yet. */
    if ((rc = afile_commit(&data, e)) != 0) {
        afile_abort(&head);
        return rc;
    }
    return afile_commit(&head, e);
}
