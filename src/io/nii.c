/* nii.c - NIfTI-1 reader and writer (see nii.h).
 *
 * The 348-byte header is decoded field by field from a byte buffer (never
 * cast to a struct), so alignment and byte order are explicit.  Offsets are
 * those of the NIfTI-1 standard (nifti1.h).
 */
#include "nii.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../core/alloc.h"
#include "../core/bswap.h"
#include "../core/mat.h"
#include "afile.h"
#include "rfile.h"

#define NII_HDR_SIZE 348
#define NII2_HDR_SIZE 540
#define NII_DATA_OFFSET 352      /* header + 4-byte extension flag */
#define NII_SWAP_CHUNK (1u << 20)
#define NII_PATH_MAX 1024

/* Field offsets in the NIfTI-1 header. */
enum {
    NII_OFF_DIM = 40,
    NII_OFF_DATATYPE = 70,
    NII_OFF_BITPIX = 72,
    NII_OFF_PIXDIM = 76,
    NII_OFF_VOX_OFFSET = 108,
    NII_OFF_SCL_SLOPE = 112,
    NII_OFF_SCL_INTER = 116,
    NII_OFF_XYZT_UNITS = 123,
    NII_OFF_DESCRIP = 148,
    NII_OFF_QFORM_CODE = 252,
    NII_OFF_SFORM_CODE = 254,
    NII_OFF_QUATERN = 256,       /* b, c, d, then qoffset x, y, z */
    NII_OFF_SROW = 280,          /* srow_x, srow_y, srow_z: 4 floats each */
    NII_OFF_MAGIC = 344,
};

static const struct {
    int code;
    int bits;
    VolType type;               /* VOL_TYPE_NONE: known but not supported */
    const char *name;
} nii_types[] = {
    { 2, 8, VOL_U8, "uint8" },          { 4, 16, VOL_I16, "int16" },
    { 8, 32, VOL_I32, "int32" },        { 16, 32, VOL_F32, "float32" },
    { 64, 64, VOL_F64, "float64" },     { 256, 8, VOL_I8, "int8" },
    { 512, 16, VOL_U16, "uint16" },     { 768, 32, VOL_U32, "uint32" },
    { 1, 1, VOL_TYPE_NONE, "binary" },  { 32, 64, VOL_TYPE_NONE, "complex64" },
    { 128, 24, VOL_TYPE_NONE, "rgb24" }, { 1024, 64, VOL_TYPE_NONE, "int64" },
    { 1280, 64, VOL_TYPE_NONE, "uint64" }, { 1536, 128, VOL_TYPE_NONE, "float128" },
    { 1792, 128, VOL_TYPE_NONE, "complex128" }, { 2048, 256, VOL_TYPE_NONE, "complex256" },
    { 2304, 32, VOL_TYPE_NONE, "rgba32" },
};

#define NII_N_TYPES (sizeof nii_types / sizeof nii_types[0])

/* The header fields anamica uses, in host order. */
typedef struct NiiHdr {
    int dim[8];
    int datatype, bitpix;
    double pixdim[8];
    double vox_offset, slope, inter;
    int xyzt_units;
    int qform_code, sform_code;
    double quatern[3], qoffset[3];
    double srow[3][4];
    char descrip[81];
    bool pair;                  /* magic "ni1": data in a separate .img */
} NiiHdr;

/* ---- byte access ---- */

static uint16_t
nii_get16(const uint8_t *b, size_t off, bool swap)
{
    uint16_t x;
    memcpy(&x, b + off, 2);
    return swap ? bswap_u16(x) : x;
}

static uint32_t
nii_get32(const uint8_t *b, size_t off, bool swap)
{
    uint32_t x;
    memcpy(&x, b + off, 4);
    return swap ? bswap_u32(x) : x;
}

static double
nii_getf(const uint8_t *b, size_t off, bool swap)
{
    uint32_t u = nii_get32(b, off, swap);
    float f;
    memcpy(&f, &u, 4);
    return f;
}

static void
nii_put16(uint8_t *b, size_t off, int v, bool swap)
{
    uint16_t x = (uint16_t)(int16_t)v;
    if (swap) {
        x = bswap_u16(x);
    }
    memcpy(b + off, &x, 2);
}

static void
nii_put32(uint8_t *b, size_t off, uint32_t x, bool swap)
{
    if (swap) {
        x = bswap_u32(x);
    }
    memcpy(b + off, &x, 4);
}

static void
nii_putf(uint8_t *b, size_t off, double v, bool swap)
{
    float f = (float)v;
    uint32_t u;
    memcpy(&u, &f, 4);
    nii_put32(b, off, u, swap);
}

/* ---- names ---- */

/* Copies path without suffix into out when path ends with it (any case). */
static bool
nii_strip(const char *path, const char *suffix, char *out, size_t n)
{
    if (!rfile_has_suffix(path, suffix)) {
        return false;
    }
    size_t len = strlen(path) - strlen(suffix);
    if (len + 1 > n) {
        return false;
    }
    memcpy(out, path, len);
    out[len] = '\0';
    return true;
}

/* The first of base+s1, base+s2 that exists; false (out = base+s1) if neither. */
static bool
nii_find(char *out, size_t n, const char *base, const char *s1, const char *s2)
{
    const char *sfx[2] = { s1, s2 };
    for (int i = 0; i < 2; i++) {
        snprintf(out, n, "%s%s", base, sfx[i]);
        if (rfile_is_file(out)) {
            return true;
        }
    }
    snprintf(out, n, "%s%s", base, s1);
    return false;
}

bool
nii_probe(const char *path)
{
    static const char *const sfx[] = { ".nii", ".nii.gz", ".hdr", ".hdr.gz", ".img", ".img.gz" };
    for (size_t i = 0; i < sizeof sfx / sizeof sfx[0]; i++) {
        if (rfile_has_suffix(path, sfx[i])) {
            return true;
        }
    }
    if (!rfile_is_file(path)) {
        return false;
    }
    RFile f;
    if (rfile_open(&f, path, NULL)) {
        return false;
    }
    uint8_t b[4];
    size_t got = 0;
    int rc = rfile_read_some(&f, b, 4, &got, NULL);
    rfile_close(&f);
    return rc == ERR_OK && got == 4
           && (nii_get32(b, 0, false) == NII_HDR_SIZE || nii_get32(b, 0, true) == NII_HDR_SIZE);
}

/* ---- reading ---- */

/* Reads the header from f into h; *swap tells whether its byte order is foreign. */
static int
nii_header_read(RFile *f, const char *path, NiiHdr *h, bool *swap_out, Err *e)
{
    uint8_t b[NII_HDR_SIZE];
    size_t got = 0;
    int rc = rfile_read_some(f, b, 4, &got, e);
    if (rc) {
        return rc;
    }
    if (got < 4) {
        return err_set(e, ERR_FORMAT, "%s: not a NIfTI-1 file (only %zu bytes long)", path, got);
    }
    uint32_t sz = nii_get32(b, 0, false);
    bool swap;
    if (sz == NII_HDR_SIZE || bswap_u32(sz) == NII_HDR_SIZE) {
        swap = sz != NII_HDR_SIZE;
    } else if (sz == NII2_HDR_SIZE || bswap_u32(sz) == NII2_HDR_SIZE) {
        return err_set(e, ERR_UNSUPPORTED, "%s: NIfTI-2 is not supported (only NIfTI-1)", path);
    } else {
        return err_set(e, ERR_FORMAT, "%s: not a NIfTI-1 file (sizeof_hdr is %u, not 348)",
                       path, (unsigned)sz);
    }
    rc = rfile_read(f, b + 4, NII_HDR_SIZE - 4, "the header", e);
    if (rc) {
        return rc;
    }
    const uint8_t *mg = b + NII_OFF_MAGIC;
    if (mg[0] == 'n' && (mg[1] == '+' || mg[1] == 'i') && mg[2] == '1' && mg[3] == '\0') {
        h->pair = mg[1] == 'i';
    } else {
        return err_set(e, ERR_UNSUPPORTED, "%s: not a NIfTI-1 file (no \"n+1\" or \"ni1\" magic; "
                       "an Analyze 7.5 header?)", path);
    }
    for (int i = 0; i < 8; i++) {
        h->dim[i] = (int16_t)nii_get16(b, NII_OFF_DIM + 2 * (size_t)i, swap);
        h->pixdim[i] = nii_getf(b, NII_OFF_PIXDIM + 4 * (size_t)i, swap);
    }
    h->datatype = (int16_t)nii_get16(b, NII_OFF_DATATYPE, swap);
    h->bitpix = (int16_t)nii_get16(b, NII_OFF_BITPIX, swap);
    h->vox_offset = nii_getf(b, NII_OFF_VOX_OFFSET, swap);
    h->slope = nii_getf(b, NII_OFF_SCL_SLOPE, swap);
    h->inter = nii_getf(b, NII_OFF_SCL_INTER, swap);
    h->xyzt_units = b[NII_OFF_XYZT_UNITS];
    h->qform_code = (int16_t)nii_get16(b, NII_OFF_QFORM_CODE, swap);
    h->sform_code = (int16_t)nii_get16(b, NII_OFF_SFORM_CODE, swap);
    for (int i = 0; i < 3; i++) {
        h->quatern[i] = nii_getf(b, NII_OFF_QUATERN + 4 * (size_t)i, swap);
        h->qoffset[i] = nii_getf(b, NII_OFF_QUATERN + 12 + 4 * (size_t)i, swap);
        for (int j = 0; j < 4; j++) {
            h->srow[i][j] = nii_getf(b, NII_OFF_SROW + 16 * (size_t)i + 4 * (size_t)j, swap);
        }
    }
    /* descrip: up to the first NUL, control characters blanked, trimmed. */
    char d[81];
    size_t n = 0;
    while (n < 80 && b[NII_OFF_DESCRIP + n] != 0) {
        uint8_t c = b[NII_OFF_DESCRIP + n];
        d[n++] = (c < 0x20 || c == 0x7f) ? ' ' : (char)c;
    }
    d[n] = '\0';
    size_t s = 0;
    while (d[s] == ' ') {
        s++;
    }
    while (n > s && d[n - 1] == ' ') {
        n--;
    }
    d[n] = '\0';
    memcpy(h->descrip, d + s, n - s + 1);
    *swap_out = swap;
    return ERR_OK;
}

/* Checks datatype, bitpix and dims; fills the sample type and sizes. */
static int
nii_header_check(const NiiHdr *h, const char *path, VolType *type, int64_t dim[3],
                 int *n_frames, Err *e)
{
    size_t t = 0;
    while (t < NII_N_TYPES && nii_types[t].code != h->datatype) {
        t++;
    }
    if (t == NII_N_TYPES) {
        return err_set(e, ERR_UNSUPPORTED, "%s: unknown datatype code %d", path, h->datatype);
    }
    if (nii_types[t].type == VOL_TYPE_NONE) {
        return err_set(e, ERR_UNSUPPORTED, "%s: datatype %d (%s) is not supported; anamica "
                       "reads integer and real scalar types", path, h->datatype,
                       nii_types[t].name);
    }
    if (h->bitpix != nii_types[t].bits) {
        return err_set(e, ERR_FORMAT, "%s: header gives bitpix %d but datatype %d (%s) has %d "
                       "bits", path, h->bitpix, h->datatype, nii_types[t].name,
                       nii_types[t].bits);
    }
    *type = nii_types[t].type;
    int nd = h->dim[0];
    if (nd < 1 || nd > 7) {
        return err_set(e, ERR_FORMAT, "%s: header gives dim[0] = %d; it must be 1 to 7",
                       path, nd);
    }
    for (int i = 1; i <= nd; i++) {
        if (h->dim[i] < 1) {
            return err_set(e, ERR_FORMAT, "%s: header gives dim[%d] = %d; every dimension "
                           "must be >= 1", path, i, h->dim[i]);
        }
    }
    for (int i = 5; i <= nd; i++) {
        if (h->dim[i] != 1) {
            return err_set(e, ERR_UNSUPPORTED, "%s: header gives dim[%d] = %d; data with more "
                           "than 4 dimensions are not supported", path, i, h->dim[i]);
        }
    }
    for (int i = 0; i < 3; i++) {
        dim[i] = i + 1 <= nd ? h->dim[i + 1] : 1;
    }
    *n_frames = nd >= 4 ? h->dim[4] : 1;
    return vol_dims_check(dim, *type, path, e);
}

/* Scale from the header's spatial unit to mm (unknown counts as mm). */
static double
nii_unit_scale(int xyzt_units)
{
    switch (xyzt_units & 7) {
    case 1: return 1000.0;      /* meter */
    case 3: return 0.001;       /* micron */
    default: return 1.0;
    }
}

static double
nii_pos_or_one(double x)
{
    return (isfinite(x) && x > 0) ? x : 1.0;
}

/* The voxel size along each axis from pixdim[1..3], as the standard and
 * nibabel read it: a negative value by its absolute value (with a warning);
 * NaN, Inf or 0 are no size at all: 1 mm stands in and the volume's spacing
 * is marked unknown, so that no measure in mm rests on it. */
static void
nii_pixdims(const NiiHdr *h, Vol *v, double sc[3])
{
    char neg[96] = "", none[96] = "";
    for (int i = 0; i < 3; i++) {
        double x = h->pixdim[i + 1];
        char *buf = isfinite(x) && x != 0 ? neg : none;
        size_t n = strlen(buf);
        snprintf(buf + n, sizeof neg - n, "%spixdim[%d] = %g", n ? ", " : "", i + 1, x);
        if (buf == neg && x > 0) {
            buf[n] = '\0'; /* a positive size: nothing to say */
        }
        sc[i] = buf == none ? 1.0 : fabs(x);
    }
    if (v && neg[0]) {
        vol_warn(v, "negative voxel size %s: the absolute values are used", neg);
    }
    if (v && none[0]) {
        vol_spacing_unknown_set(v, "%s in the header", none);
    }
}

/* Builds the qform matrix; false when the quaternion is unusable. */
static bool
nii_qform(const NiiHdr *h, const double sc_in[3], Mat4 *m)
{
    double b = h->quatern[0], c = h->quatern[1], d = h->quatern[2];
    double s = b * b + c * c + d * d, a;
    if (!isfinite(s)) {
        return false;
    }
    if (1.0 - s < 1e-7) {
        /* Float rounding of (b,c,d) hides a tiny a: a near-180-degree turn.  Like
         * nifti1_io, take a = 0, or half turns come out skewed by ~1e-4. */
        double r = 1.0 / sqrt(s);
        b *= r;
        c *= r;
        d *= r;
        a = 0.0;
    } else {
        a = sqrt(1.0 - s);
    }
    double sc[3] = { sc_in[0], sc_in[1], sc_in[2] };
    if (h->pixdim[0] < 0) {
        sc[2] = -sc[2];         /* qfac: left-handed voxel grid */
    }
    double r[3][3] = {
        { a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c) },
        { 2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b) },
        { 2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b },
    };
    mat4_identity(m);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            m->m[i][j] = r[i][j] * sc[j];
        }
        m->m[i][3] = h->qoffset[i];
    }
    return mat4_is_valid_affine(m);
}

/* Orientation: sform, else qform, else pixdim only; a broken one falls through. */
static void
nii_geometry(Vol *v, const NiiHdr *h)
{
    double u = nii_unit_scale(h->xyzt_units);
    Mat4 m;
    VolXform src = VOL_XFORM_NONE;
    if (h->sform_code > 0) {
        mat4_identity(&m);
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 4; j++) {
                m.m[i][j] = h->srow[i][j];
            }
        }
        if (mat4_is_valid_affine(&m)) {
            src = VOL_XFORM_SFORM;
        }
    }
    double sc[3];
    nii_pixdims(h, NULL, sc);
    if (src == VOL_XFORM_NONE && h->qform_code > 0 && nii_qform(h, sc, &m)) {
        src = VOL_XFORM_QFORM;
    }
    if (src == VOL_XFORM_NONE) {
        mat4_identity(&m);
        for (int i = 0; i < 3; i++) {
            m.m[i][i] = sc[i];
        }
    }
    if (src != VOL_XFORM_SFORM) {
        nii_pixdims(h, v, sc); /* pixdim gave the sizes: say what was odd in it */
    }
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 4; j++) {
            m.m[i][j] *= u;
        }
    }
    vol_geometry_set(v, &m, src);
}

/* Opens the file holding the voxels of a pair (.img or .img.gz beside the .hdr). */
static int
nii_open_img(RFile *f, const char *given, const char *hdr, Err *e)
{
    char base[NII_PATH_MAX], img[NII_PATH_MAX + 8];
    if (rfile_has_suffix(given, ".img") || rfile_has_suffix(given, ".img.gz")) {
        return rfile_open(f, given, e);
    }
    bool gz = nii_strip(hdr, ".hdr.gz", base, sizeof base);
    if (!gz && !nii_strip(hdr, ".hdr", base, sizeof base)) {
        return err_set(e, ERR_FORMAT, "%s: the header says the voxels are in a separate .img "
                       "file, but the name does not end in .hdr", hdr);
    }
    /* Prefer the image compressed like the header. */
    if (!nii_find(img, sizeof img, base, gz ? ".img.gz" : ".img", gz ? ".img" : ".img.gz")) {
        return err_set(e, ERR_IO, "%s: its image file %s is missing", hdr, img);
    }
    return rfile_open(f, img, e);
}

static int
nii_read_data(Vol *v, RFile *f, uint64_t offset, int frame, bool last, bool swap, Err *e)
{
    int rc = rfile_seek(f, offset, frame > 0 ? "the frames before the one wanted"
                                             : "the header extension", e);
    if (rc) {
        return rc;
    }
    rc = rfile_read(f, v->data, vol_bytes(v), "voxel data", e);
    if (rc) {
        return rc;
    }
    if (last && f->compressed) {
        /* Reach the gzip trailer so that its CRC catches corruption that still
         * inflated; extra bytes after the voxels are allowed. */
        uint8_t extra;
        size_t got;
        rc = rfile_read_some(f, &extra, 1, &got, e);
        if (rc) {
            return rc;
        }
    }
    if (swap) {
        bswap_array(v->data, vol_count(v), vol_type_size(v->type));
    }
    return ERR_OK;
}

int
nii_read(Vol **out, const char *path, int frame, Err *e)
{
    *out = NULL;
    char hdr[NII_PATH_MAX + 8], base[NII_PATH_MAX];
    snprintf(hdr, sizeof hdr, "%s", path);
    bool gz_img = nii_strip(path, ".img.gz", base, sizeof base);
    if (gz_img || nii_strip(path, ".img", base, sizeof base)) {
        if (!nii_find(hdr, sizeof hdr, base, gz_img ? ".hdr.gz" : ".hdr",
                      gz_img ? ".hdr" : ".hdr.gz")) {
            return err_set(e, ERR_IO, "%s: its header file %s is missing", path, hdr);
        }
    }
    RFile f;
    int rc = rfile_open(&f, hdr, e);
    if (rc) {
        return rc;
    }
    NiiHdr h;
    memset(&h, 0, sizeof h);
    bool swap = false;
    rc = nii_header_read(&f, hdr, &h, &swap, e);
    if (rc) {
        rfile_close(&f);
        return rc;
    }
    bool compressed = f.compressed;
    VolType type = VOL_TYPE_NONE;
    int64_t dim[3] = { 1, 1, 1 };
    int n_frames = 1;
    rc = nii_header_check(&h, hdr, &type, dim, &n_frames, e);
    if (rc) {
        rfile_close(&f);
        return rc;
    }
    if (frame == -1) {
        frame = 0;
    }
    if (frame < 0 || frame >= n_frames) {
        rfile_close(&f);
        return err_set(e, ERR_RANGE, "%s: frame %d is out of range; the file has %d frame%s "
                       "(0 to %d)", hdr, frame, n_frames, n_frames == 1 ? "" : "s",
                       n_frames - 1);
    }
    double vo = h.vox_offset;
    double vo_min = h.pair ? 0 : NII_HDR_SIZE + 4;
    if (!isfinite(vo) || vo < 0 || vo > 1e15) {
        rfile_close(&f);
        return err_set(e, ERR_FORMAT, "%s: vox_offset %g is not a valid file offset", hdr, vo);
    }
    if (vo < vo_min) {
        rfile_close(&f);
        return err_set(e, ERR_FORMAT, "%s: vox_offset %g is inside the header (the voxels "
                       "start at byte 352 or later)", hdr, vo);
    }
    if (h.pair) {
        rfile_close(&f);
        rc = nii_open_img(&f, path, hdr, e);
        if (rc) {
            return rc;
        }
    }
    size_t d[3] = { (size_t)dim[0], (size_t)dim[1], (size_t)dim[2] };
    Vol *v = vol_new(type, d, f.path, e);
    if (!v) {
        rfile_close(&f);
        return e ? e->code : ERR_NOMEM;
    }
    uint64_t off = (uint64_t)vo + (uint64_t)frame * (uint64_t)vol_bytes(v);
    rc = nii_read_data(v, &f, off, frame, frame == n_frames - 1, swap, e);
    rfile_close(&f);
    if (rc) {
        vol_unref(v);
        return rc;
    }
    if (h.slope == 0 || !isfinite(h.slope) || !isfinite(h.inter)) {
        v->slope = 1.0;
        v->inter = 0.0;
    } else {
        v->slope = h.slope;
        v->inter = h.inter;
    }
    nii_geometry(v, &h);
    v->n_frames = n_frames;
    v->frame = frame;
    snprintf(v->format, sizeof v->format, "%s",
             h.pair ? "NIfTI-1 pair (.hdr/.img)" : compressed ? "NIfTI-1 (gzip)" : "NIfTI-1");
    snprintf(v->descrip, sizeof v->descrip, "%s", h.descrip);
    *out = v;
    return ERR_OK;
}

/* ---- writing ---- */

/* Unit quaternion (a >= 0) of a rotation matrix, stable for every angle. */
static void
nii_quatern(double r[3][3], double q[4])
{
    double t = r[0][0] + r[1][1] + r[2][2], s;
    if (t > 0) {
        s = 2.0 * sqrt(t + 1.0);
        q[0] = 0.25 * s;
        q[1] = (r[2][1] - r[1][2]) / s;
        q[2] = (r[0][2] - r[2][0]) / s;
        q[3] = (r[1][0] - r[0][1]) / s;
    } else if (r[0][0] > r[1][1] && r[0][0] > r[2][2]) {
        s = 2.0 * sqrt(1.0 + r[0][0] - r[1][1] - r[2][2]);
        q[0] = (r[2][1] - r[1][2]) / s;
        q[1] = 0.25 * s;
        q[2] = (r[0][1] + r[1][0]) / s;
        q[3] = (r[0][2] + r[2][0]) / s;
    } else if (r[1][1] > r[2][2]) {
        s = 2.0 * sqrt(1.0 + r[1][1] - r[0][0] - r[2][2]);
        q[0] = (r[0][2] - r[2][0]) / s;
        q[1] = (r[0][1] + r[1][0]) / s;
        q[2] = 0.25 * s;
        q[3] = (r[1][2] + r[2][1]) / s;
    } else {
        s = 2.0 * sqrt(1.0 + r[2][2] - r[0][0] - r[1][1]);
        q[0] = (r[1][0] - r[0][1]) / s;
        q[1] = (r[0][2] + r[2][0]) / s;
        q[2] = (r[1][2] + r[2][1]) / s;
        q[3] = 0.25 * s;
    }
    /* A sheared matrix gives a non-unit result: normalise; a >= 0 as NIfTI implies. */
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    double sign = q[0] < 0 ? -1.0 : 1.0;
    for (int i = 0; i < 4; i++) {
        q[i] = n > 0 ? sign * q[i] / n : (i == 0);
    }
}

/* Fills the 352 bytes before the voxels (header + empty extension flag). */
static void
nii_header_make(uint8_t b[NII_DATA_OFFSET], const Vol *v, bool pair, bool swap)
{
    memset(b, 0, NII_DATA_OFFSET);
    nii_put32(b, 0, NII_HDR_SIZE, swap);
    b[38] = 'r';                /* "regular", as Analyze readers expect */
    int code = 0, bits = 0;
    for (size_t t = 0; t < NII_N_TYPES; t++) {
        if (nii_types[t].type == v->type) {
            code = nii_types[t].code;
            bits = nii_types[t].bits;
            break;
        }
    }
    nii_put16(b, NII_OFF_DIM, v->dim[2] == 1 ? 2 : 3, swap);
    for (int i = 1; i < 8; i++) {
        nii_put16(b, NII_OFF_DIM + 2 * (size_t)i, i <= 3 ? (int)v->dim[i - 1] : 1, swap);
    }
    nii_put16(b, NII_OFF_DATATYPE, code, swap);
    nii_put16(b, NII_OFF_BITPIX, bits, swap);

    const Mat4 *m = &v->ijk_to_ras;
    bool oriented = v->xform != VOL_XFORM_NONE && mat4_is_valid_affine(m);
    double sp[3], qfac = 1.0;
    for (int c = 0; c < 3; c++) {
        sp[c] = oriented ? mat4_col_norm(m, c) : nii_pos_or_one(v->spacing[c]);
    }
    if (oriented) {
        double r[3][3], q[4];
        for (int i = 0; i < 3; i++) {
            for (int c = 0; c < 3; c++) {
                r[i][c] = m->m[i][c] / sp[c];
            }
        }
        double det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
                   - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
                   + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
        if (det < 0) {
            qfac = -1.0;
            for (int i = 0; i < 3; i++) {
                r[i][2] = -r[i][2];
            }
        }
        nii_quatern(r, q);
        for (int i = 0; i < 3; i++) {
            nii_putf(b, NII_OFF_QUATERN + 4 * (size_t)i, q[i + 1], swap);
            nii_putf(b, NII_OFF_QUATERN + 12 + 4 * (size_t)i, m->m[i][3], swap);
            for (int j = 0; j < 4; j++) {
                nii_putf(b, NII_OFF_SROW + 16 * (size_t)i + 4 * (size_t)j, m->m[i][j], swap);
            }
        }
        nii_put16(b, NII_OFF_QFORM_CODE, 1, swap);
        nii_put16(b, NII_OFF_SFORM_CODE, 1, swap);
    }
    nii_putf(b, NII_OFF_PIXDIM, qfac, swap);
    for (int i = 1; i < 8; i++) {
        nii_putf(b, NII_OFF_PIXDIM + 4 * (size_t)i, i <= 3 ? sp[i - 1] : 1.0, swap);
    }
    nii_putf(b, NII_OFF_VOX_OFFSET, pair ? 0 : NII_DATA_OFFSET, swap);
    nii_putf(b, NII_OFF_SCL_SLOPE, v->slope, swap);
    nii_putf(b, NII_OFF_SCL_INTER, v->inter, swap);
    b[NII_OFF_XYZT_UNITS] = 2; /* mm, time unknown */
    size_t n = strnlen(v->descrip, 80);
    memcpy(b + NII_OFF_DESCRIP, v->descrip, n);
    memcpy(b + NII_OFF_MAGIC, pair ? "ni1" : "n+1", 4);
}

/* Writes the samples in the requested byte order without touching v. */
static int
nii_data_write(AFile *af, const Vol *v, bool swap, Err *e)
{
    size_t size = vol_type_size(v->type), total = vol_bytes(v);
    if (!swap || size == 1) {
        return afile_write(af, v->data, total, e);
    }
    size_t chunk = NII_SWAP_CHUNK < total ? NII_SWAP_CHUNK : total;
    uint8_t *buf = alloc_array(chunk, 1, "byte-swap buffer", e);
    if (!buf) {
        return ERR_NOMEM;
    }
    int rc = ERR_OK;
    for (size_t off = 0; off < total && !rc; off += chunk) {
        size_t n = total - off < chunk ? total - off : chunk;
        memcpy(buf, (const uint8_t *)v->data + off, n);
        bswap_array(buf, n / size, size);
        rc = afile_write(af, buf, n, e);
    }
    alloc_free(buf);
    return rc;
}

int
nii_write_ex(const char *path, const Vol *v, bool big_endian, Err *e)
{
    if (vol_type_size(v->type) == 0) {
        return err_set(e, ERR_UNSUPPORTED, "%s: cannot write samples of unknown type", path);
    }
    if (v->dim[0] > 32767 || v->dim[1] > 32767 || v->dim[2] > 32767) {
        return err_set(e, ERR_RANGE, "%s: %zux%zux%zu is too large for NIfTI-1 (at most "
                       "32767 per axis)", path, v->dim[0], v->dim[1], v->dim[2]);
    }
    bool swap = big_endian == (bool)bswap_host_is_little();
    char base[NII_PATH_MAX], hdr[NII_PATH_MAX + 8], img[NII_PATH_MAX + 8];
    bool gz = rfile_has_suffix(path, ".gz");
    bool pair = nii_strip(path, gz ? ".hdr.gz" : ".hdr", base, sizeof base)
                || nii_strip(path, gz ? ".img.gz" : ".img", base, sizeof base);
    uint8_t h[NII_DATA_OFFSET];
    nii_header_make(h, v, pair, swap);
    AFile ah, ai;
    int rc;
    if (!pair) {
        rc = afile_open(&ah, path, gz, e);
        if (!rc) {
            rc = afile_write(&ah, h, sizeof h, e);
        }
        if (!rc) {
            rc = nii_data_write(&ah, v, swap, e);
        }
        if (rc) {
            afile_abort(&ah);
            return rc;
        }
        return afile_commit(&ah, e);
    }
    snprintf(hdr, sizeof hdr, "%s%s", base, gz ? ".hdr.gz" : ".hdr");
    snprintf(img, sizeof img, "%s%s", base, gz ? ".img.gz" : ".img");
    /* Both temporaries are complete before either is renamed into place. */
    rc = afile_open(&ah, hdr, gz, e);
    if (rc) {
        return rc;
    }
    rc = afile_write(&ah, h, sizeof h, e);
    if (!rc) {
        rc = afile_open(&ai, img, gz, e);
        if (!rc) {
            rc = nii_data_write(&ai, v, swap, e);
            if (!rc) {
                rc = afile_commit(&ai, e);
            } else {
                afile_abort(&ai);
            }
        }
    }
    if (rc) {
        afile_abort(&ah);
        return rc;
    }
    return afile_commit(&ah, e);
}

int
nii_write(const char *path, const Vol *v, Err *e)
{
    return nii_write_ex(path, v, !bswap_host_is_little(), e);
}
