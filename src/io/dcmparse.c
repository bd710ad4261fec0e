#include "dcmparse.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DCM_UNDEF 0xFFFFFFFFu
#define DCM_TS_IMPLICIT "1.2.840.10008.1.2"
#define DCM_TS_EXPLICIT "1.2.840.10008.1.2.1"
#define DCM_CONVERT "(convert with e.g. gdcmconv --raw)"

typedef struct DcmParser {
    const uint8_t *b;
    size_t len;
    size_t pos;
    const char *path;
} DcmParser;

typedef struct DcmElem {
    uint16_t group, elem;
    char vr[3];      /* "" for implicit VR and for item tags */
    uint32_t len;    /* DCM_UNDEF for undefined length */
    size_t off;      /* offset of the value */
} DcmElem;

/* Every VR of PS3.5 (2023); used to tell explicit from implicit encoding. */
static const char dcm_vrs[][3] = {
    "AE", "AS", "AT", "CS", "DA", "DS", "DT", "FD", "FL", "IS", "LO", "LT", "OB", "OD",
    "OF", "OL", "OV", "OW", "PN", "SH", "SL", "SQ", "SS", "ST", "SV", "TM", "UC", "UI",
    "UL", "UN", "UR", "US", "UT", "UV",
};

/* VRs whose explicit encoding has 2 reserved bytes and a 4-byte length. */
static const char dcm_long_vrs[][3] = {
    "OB", "OD", "OF", "OL", "OV", "OW", "SQ", "SV", "UC", "UN", "UR", "UT", "UV",
};

typedef enum { DCM_TS_COMPRESSED, DCM_TS_BIG_ENDIAN } DcmTsKind;

static const struct {
    const char *uid;
    const char *name;
    DcmTsKind kind;
} dcm_refused[] = {
    { "1.2.840.10008.1.2.2", "Explicit VR Big Endian", DCM_TS_BIG_ENDIAN },
    { "1.2.840.10008.1.2.1.99", "Deflated Explicit VR Little Endian", DCM_TS_COMPRESSED },
    { "1.2.840.10008.1.2.4.50", "JPEG Baseline", DCM_TS_COMPRESSED },
    { "1.2.840.10008.1.2.4.51", "JPEG Extended", DCM_TS_COMPRESSED },
    { "1.2.840.10008.1.2.4.57", "JPEG Lossless", DCM_TS_COMPRESSED },
    { "1.2.840.10008.1.2.4.70", "JPEG Lossless SV1", DCM_TS_COMPRESSED },
    { "1.2.840.10008.1.2.4.80", "JPEG-LS Lossless", DCM_TS_COMPRESSED },
    { "1.2.840.10008.1.2.4.81", "JPEG-LS Near-Lossless", DCM_TS_COMPRESSED },
    { "1.2.840.10008.1.2.4.90", "JPEG 2000 Lossless", DCM_TS_COMPRESSED },
    { "1.2.840.10008.1.2.4.91", "JPEG 2000", DCM_TS_COMPRESSED },
    { "1.2.840.10008.1.2.4.100", "MPEG2", DCM_TS_COMPRESSED },
    { "1.2.840.10008.1.2.4.102", "MPEG-4 AVC/H.264", DCM_TS_COMPRESSED },
    { "1.2.840.10008.1.2.4.107", "HEVC/H.265", DCM_TS_COMPRESSED },
    { "1.2.840.10008.1.2.4.201", "HTJ2K Lossless", DCM_TS_COMPRESSED },
    { "1.2.840.10008.1.2.4.203", "HTJ2K", DCM_TS_COMPRESSED },
    { "1.2.840.10008.1.2.5", "RLE Lossless", DCM_TS_COMPRESSED },
};

static uint16_t
dcm_u16(const uint8_t *p)
{
    return (uint16_t)(p[0] | (p[1] << 8));
}

static uint32_t
dcm_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16)
           | ((uint32_t)p[3] << 24);
}

static bool
dcm_vr_known(const uint8_t *p)
{
    for (size_t i = 0; i < sizeof dcm_vrs / sizeof dcm_vrs[0]; i++) {
        if (p[0] == (uint8_t)dcm_vrs[i][0] && p[1] == (uint8_t)dcm_vrs[i][1]) {
            return true;
        }
    }
    return false;
}

static bool
dcm_vr_long(const char *vr)
{
    for (size_t i = 0; i < sizeof dcm_long_vrs / sizeof dcm_long_vrs[0]; i++) {
        if (strcmp(vr, dcm_long_vrs[i]) == 0) {
            return true;
        }
    }
    return false;
}

static bool
dcm_is_upper(uint8_t c)
{
    return c >= 'A' && c <= 'Z';
}

bool
dcm_detect(const uint8_t *b, size_t len)
{
    if (len >= 132 && memcmp(b + 128, "DICM", 4) == 0) {
        return true;
    }
    if (len < 8) {
        return false;
    }
    uint16_t g = dcm_u16(b);
    if (g == 0x0002) {
        return dcm_vr_known(b + 4); /* a meta header without the preamble */
    }
    if (g != 0x0008) {
        return false;
    }
    if (dcm_vr_known(b + 4)) {
        return true; /* explicit VR without a meta header */
    }
    /* Implicit VR: group 0008 elements are short strings, so the length must
     * be small and even (a random binary rarely passes both tests). */
    uint32_t n = dcm_u32(b + 4);
    return dcm_u16(b + 2) < 0x2000 && (n % 2 == 0) && n <= 1024;
}

/* Copies a string value, trimming spaces and NULs at both ends, replacing
 * non-printable bytes (a terminal will show these strings). */
static void
dcm_str(const uint8_t *v, size_t n, char *out, size_t cap)
{
    while (n > 0 && (v[n - 1] == ' ' || v[n - 1] == '\0')) {
        n--;
    }
    while (n > 0 && (v[0] == ' ' || v[0] == '\0')) {
        v++;
        n--;
    }
    if (n > cap - 1) {
        n = cap - 1;
    }
    for (size_t i = 0; i < n; i++) {
        out[i] = (v[i] >= 0x20 && v[i] < 0x7f) ? (char)v[i] : '?';
    }
    out[n] = '\0';
}

/* Parses one decimal number without strtod, whose decimal point follows
 * the locale (the UI sets one for ncursesw).  Up to 19 significant digits;
 * exact (one rounding) whenever the mantissa and the power of ten are exact
 * doubles, as for every value a scanner writes. */
static bool
dcm_num(const char **sp, double *out)
{
    const char *s = *sp;
    while (*s == ' ') {
        s++;
    }
    bool neg = *s == '-';
    if (*s == '+' || *s == '-') {
        s++;
    }
    uint64_t mant = 0;
    int exp10 = 0, digits = 0, sig = 0;
    bool frac = false;
    for (;; s++) {
        if (*s == '.' && !frac) {
            frac = true;
            continue;
        }
        if (*s < '0' || *s > '9') {
            break;
        }
        digits++;
        if (sig < 19) {
            mant = mant * 10 + (uint64_t)(*s - '0');
            sig += mant != 0;
            exp10 -= frac;
        } else if (!frac) {
            exp10++;
        }
    }
    if (digits == 0) {
        return false;
    }
    if (*s == 'e' || *s == 'E') {
        s++;
        int esign = *s == '-' ? -1 : 1;
        if (*s == '+' || *s == '-') {
            s++;
        }
        if (*s < '0' || *s > '9') {
            return false;
        }
        int x = 0;
        for (; *s >= '0' && *s <= '9'; s++) {
            x = x < 10000 ? x * 10 + (*s - '0') : x;
        }
        exp10 += esign * x;
    }
    double v = (double)mant;
    int ax = exp10 < 0 ? -exp10 : exp10;
    if (ax <= 22 && mant < ((uint64_t)1 << 53)) {
        double p10 = 1.0;
        for (int i = 0; i < ax; i++) {
            p10 *= 10.0; /* exact up to 1e22 */
        }
        v = exp10 < 0 ? v / p10 : v * p10;
    } else {
        v *= pow(10.0, exp10);
    }
    *out = neg ? -v : v;
    *sp = s;
    return isfinite(v);
}

/* Parses a backslash-separated decimal string of exactly `want` values.
 * Returns 0 if the value is empty (absent), 1 if parsed, -1 if malformed. */
static int
dcm_ds(const uint8_t *v, size_t n, double *out, int want)
{
    char s[256];
    if (n >= sizeof s) {
        return -1;
    }
    dcm_str(v, n, s, sizeof s);
    if (s[0] == '\0') {
        return 0;
    }
    const char *p = s;
    for (int i = 0; i < want; i++) {
        if (!dcm_num(&p, &out[i])) {
            return -1;
        }
        while (*p == ' ') {
            p++;
        }
        if (i + 1 < want) {
            if (*p != '\\') {
                return -1;
            }
            p++;
        } else if (*p != '\0') {
            return -1;
        }
    }
    return 1;
}

static int
dcm_ds_err(const DcmParser *p, const DcmElem *el, const char *name, int want, Err *e)
{
    return err_set(e, ERR_FORMAT, "%s: %s (%04X,%04X) is not %d decimal number%s", p->path,
                   name, el->group, el->elem, want, want > 1 ? "s separated by '\\'" : "");
}

/* Reads the element header at p->pos, leaves p->pos at its value. */
static int
dcm_elem_read(DcmParser *p, bool explicit_vr, DcmElem *el, Err *e)
{
    size_t left = p->len - p->pos;
    const uint8_t *h = p->b + p->pos;
    if (left < 8) {
        return err_set(e, ERR_FORMAT, "%s: file ends inside an element header at byte %zu",
                       p->path, p->pos);
    }
    el->group = dcm_u16(h);
    el->elem = dcm_u16(h + 2);
    el->vr[0] = '\0';
    size_t hdr = 8;
    if (el->group == 0xFFFE || !explicit_vr) {
        el->len = dcm_u32(h + 4);
    } else {
        if (!dcm_is_upper(h[4]) || !dcm_is_upper(h[5])) {
            return err_set(e, ERR_FORMAT,
                           "%s: element (%04X,%04X) at byte %zu has no valid VR "
                           "(bytes 0x%02X 0x%02X) in an explicit VR data set",
                           p->path, el->group, el->elem, p->pos, h[4], h[5]);
        }
        el->vr[0] = (char)h[4];
        el->vr[1] = (char)h[5];
        el->vr[2] = '\0';
        /* VRs newer than this reader use the long form, as PS3.5 requires. */
        if (dcm_vr_long(el->vr) || !dcm_vr_known(h + 4)) {
            if (left < 12) {
                return err_set(e, ERR_FORMAT,
                               "%s: file ends inside an element header at byte %zu", p->path,
                               p->pos);
            }
            el->len = dcm_u32(h + 8);
            hdr = 12;
        } else {
            el->len = dcm_u16(h + 6);
        }
    }
    el->off = p->pos + hdr;
    if (el->len != DCM_UNDEF && el->len > p->len - el->off) {
        return err_set(e, ERR_FORMAT,
                       "%s: element (%04X,%04X) at byte %zu has length %lu but only %zu bytes "
                       "remain in the file",
                       p->path, el->group, el->elem, p->pos, (unsigned long)el->len,
                       p->len - el->off);
    }
    p->pos = el->off;
    return ERR_OK;
}

static int dcm_seq_skip(DcmParser *p, bool explicit_vr, int depth, Err *e);

/* Skips the elements of an undefined-length item up to its delimiter. */
static int
dcm_item_skip(DcmParser *p, bool explicit_vr, int depth, Err *e)
{
    for (;;) {
        if (p->pos >= p->len) {
            return err_set(e, ERR_FORMAT,
                           "%s: file ends inside a sequence item (no item delimiter)", p->path);
        }
        DcmElem el;
        int rc = dcm_elem_read(p, explicit_vr, &el, e);
        if (rc) {
            return rc;
        }
        if (el.group == 0xFFFE && el.elem == 0xE00D) {
            return ERR_OK;
        }
        if (el.len == DCM_UNDEF) {
            /* An undefined-length UN holds an implicit VR LE sequence (PS3.5 6.2.2). */
            bool ex = explicit_vr && strcmp(el.vr, "UN") != 0;
            rc = dcm_seq_skip(p, ex, depth + 1, e);
            if (rc) {
                return rc;
            }
        } else {
            p->pos += el.len;
        }
    }
}

/* Skips the items of an undefined-length sequence (or encapsulated pixel
 * data, which has the same layout) up to the sequence delimiter. */
static int
dcm_seq_skip(DcmParser *p, bool explicit_vr, int depth, Err *e)
{
    if (depth > DCM_DEPTH_MAX) {
        return err_set(e, ERR_FORMAT, "%s: sequences are nested more than %d deep at byte %zu",
                       p->path, DCM_DEPTH_MAX, p->pos);
    }
    for (;;) {
        if (p->pos >= p->len) {
            return err_set(e, ERR_FORMAT,
                           "%s: file ends inside a sequence (no sequence delimiter)", p->path);
        }
        DcmElem it;
        size_t at = p->pos;
        int rc = dcm_elem_read(p, explicit_vr, &it, e);
        if (rc) {
            return rc;
        }
        if (it.group != 0xFFFE || (it.elem != 0xE000 && it.elem != 0xE0DD)) {
            return err_set(e, ERR_FORMAT,
                           "%s: sequence item expected at byte %zu, found (%04X,%04X)", p->path,
                           at, it.group, it.elem);
        }
        if (it.elem == 0xE0DD) {
            return ERR_OK;
        }
        if (it.len != DCM_UNDEF) {
            p->pos += it.len;
            continue;
        }
        rc = dcm_item_skip(p, explicit_vr, depth, e);
        if (rc) {
            return rc;
        }
    }
}

static int
dcm_ts_check(const char *ts, const char *path, Err *e)
{
    if (strcmp(ts, DCM_TS_IMPLICIT) == 0 || strcmp(ts, DCM_TS_EXPLICIT) == 0) {
        return ERR_OK;
    }
    for (size_t i = 0; i < sizeof dcm_refused / sizeof dcm_refused[0]; i++) {
        if (strcmp(ts, dcm_refused[i].uid) != 0) {
            continue;
        }
        if (dcm_refused[i].kind == DCM_TS_BIG_ENDIAN) {
            return err_set(e, ERR_UNSUPPORTED,
                           "%s: transfer syntax %s (%s) is not supported; anamica reads "
                           "little-endian uncompressed DICOM only " DCM_CONVERT,
                           path, dcm_refused[i].name, ts);
        }
        return err_set(e, ERR_UNSUPPORTED,
                       "%s: transfer syntax %s (%s) is compressed; anamica reads uncompressed "
                       "DICOM only " DCM_CONVERT,
                       path, dcm_refused[i].name, ts);
    }
    if (strncmp(ts, "1.2.840.10008.1.2.4.", 20) == 0) {
        return err_set(e, ERR_UNSUPPORTED,
                       "%s: transfer syntax %s is compressed (JPEG/MPEG family); anamica reads "
                       "uncompressed DICOM only " DCM_CONVERT,
                       path, ts);
    }
    return err_set(e, ERR_UNSUPPORTED,
                   "%s: unknown transfer syntax UID %s; anamica reads uncompressed DICOM only "
                   DCM_CONVERT,
                   path, ts);
}

/* Reads the group 0002 meta header (explicit VR LE; an implicit element is
 * tolerated, some old writers made them) and leaves p->pos after it. */
static int
dcm_meta_read(DcmParser *p, DcmInfo *info, Err *e)
{
    while (p->len - p->pos >= 8 && dcm_u16(p->b + p->pos) == 0x0002) {
        DcmElem el;
        bool ex = dcm_vr_known(p->b + p->pos + 4);
        int rc = dcm_elem_read(p, ex, &el, e);
        if (rc) {
            return rc;
        }
        if (el.len == DCM_UNDEF) {
            return err_set(e, ERR_FORMAT,
                           "%s: meta header element (0002,%04X) has undefined length", p->path,
                           el.elem);
        }
        if (el.elem == 0x0010) {
            dcm_str(p->b + el.off, el.len, info->ts, sizeof info->ts);
        }
        p->pos += el.len;
    }
    return ERR_OK;
}

static int
dcm_us(const DcmParser *p, const DcmElem *el, int *out)
{
    if (el->len >= 2) {
        *out = dcm_u16(p->b + el->off);
    }
    return ERR_OK;
}

/* Stores the value of one top-level element we care about. */
static int
dcm_elem_take(const DcmParser *p, const DcmElem *el, DcmInfo *in, Err *e)
{
    const uint8_t *v = p->b + el->off;
    size_t n = el->len;
    uint32_t tag = ((uint32_t)el->group << 16) | el->elem;
    char s[32];
    int r;
    switch (tag) {
    case 0x00080060:
        dcm_str(v, n, in->modality, sizeof in->modality);
        break;
    case 0x0008103E:
        dcm_str(v, n, in->series_desc, sizeof in->series_desc);
        break;
    case 0x00180050:
        r = dcm_ds(v, n, &in->thick, 1);
        in->has_thick = r == 1 && in->thick > 0; /* 0 or junk: thickness is only a hint */
        break;
    case 0x00180088:
        r = dcm_ds(v, n, &in->sbs, 1);
        in->sbs = fabs(in->sbs); /* old files write it negative */
        in->has_sbs = r == 1 && in->sbs > 0;
        break;
    case 0x0020000E:
        dcm_str(v, n, in->series_uid, sizeof in->series_uid);
        break;
    case 0x00200013: {
        dcm_str(v, n, s, sizeof s);
        char *end;
        long k = strtol(s, &end, 10);
        in->has_instance = end != s && *end == '\0';
        in->instance = in->has_instance ? k : 0;
        break;
    }
    case 0x00200032:
        r = dcm_ds(v, n, in->ipp, 3);
        if (r < 0) {
            return dcm_ds_err(p, el, "Image Position (Patient)", 3, e);
        }
        in->has_ipp = r == 1;
        break;
    case 0x00200037:
        r = dcm_ds(v, n, in->iop, 6);
        if (r < 0) {
            return dcm_ds_err(p, el, "Image Orientation (Patient)", 6, e);
        }
        in->has_iop = r == 1;
        break;
    case 0x00280002:
        return dcm_us(p, el, &in->spp);
    case 0x00280004:
        dcm_str(v, n, in->photometric, sizeof in->photometric);
        break;
    case 0x00280008: {
        dcm_str(v, n, s, sizeof s);
        char *end;
        long k = strtol(s, &end, 10);
        if (s[0] != '\0' && (end == s || *end != '\0')) {
            return err_set(e, ERR_FORMAT, "%s: Number of Frames (0028,0008) is '%s', not a number",
                           p->path, s);
        }
        in->frames = s[0] != '\0' ? k : 1;
        break;
    }
    case 0x00280010:
        return dcm_us(p, el, &in->rows);
    case 0x00280011:
        return dcm_us(p, el, &in->cols);
    case 0x00280030:
        r = dcm_ds(v, n, in->ps, 2);
        if (r < 0) {
            return dcm_ds_err(p, el, "Pixel Spacing", 2, e);
        }
        if (r == 1 && !(in->ps[0] > 0 && in->ps[1] > 0)) {
            return err_set(e, ERR_FORMAT, "%s: Pixel Spacing (0028,0030) %g\\%g is not positive",
                           p->path, in->ps[0], in->ps[1]);
        }
        in->has_ps = r == 1;
        break;
    case 0x00280100:
        return dcm_us(p, el, &in->bits_alloc);
    case 0x00280101:
        return dcm_us(p, el, &in->bits_stored);
    case 0x00280102:
        return dcm_us(p, el, &in->high_bit);
    case 0x00280103:
        return dcm_us(p, el, &in->pixel_rep);
    case 0x00281052:
        if (dcm_ds(v, n, &in->inter, 1) < 0) {
            return dcm_ds_err(p, el, "Rescale Intercept", 1, e);
        }
        break;
    case 0x00281053: {
        double k = 1.0;
        if (dcm_ds(v, n, &k, 1) < 0) {
            return dcm_ds_err(p, el, "Rescale Slope", 1, e);
        }
        in->slope = k != 0.0 ? k : 1.0; /* a zero slope would erase the image: ignore it */
        break;
    }
    default:
        break;
    }
    return ERR_OK;
}

static void
dcm_info_init(DcmInfo *in)
{
    memset(in, 0, sizeof *in);
    in->spp = 1;
    in->bits_stored = -1;
    in->high_bit = -1;
    in->frames = 1;
    in->slope = 1.0;
    snprintf(in->photometric, sizeof in->photometric, "MONOCHROME2");
}

int
dcm_parse(const uint8_t *b, size_t len, const char *path, DcmInfo *info, Err *e)
{
    dcm_info_init(info);
    if (!dcm_detect(b, len)) {
        return err_set(e, ERR_FORMAT,
                       "%s: not a DICOM file (no DICM magic at byte 128 and no data set at the "
                       "start)",
                       path);
    }
    DcmParser p = { b, len, 0, path };
    bool part10 = len >= 132 && memcmp(b + 128, "DICM", 4) == 0;
    if (part10) {
        p.pos = 132;
    }
    int rc = dcm_meta_read(&p, info, e);
    if (rc) {
        return rc;
    }
    if (info->ts[0] == '\0') {
        /* No meta header (or one without the syntax): tell by the VR bytes. */
        bool ex = p.len - p.pos >= 8 && dcm_vr_known(p.b + p.pos + 4);
        snprintf(info->ts, sizeof info->ts, "%s", ex ? DCM_TS_EXPLICIT : DCM_TS_IMPLICIT);
    }
    rc = dcm_ts_check(info->ts, path, e);
    if (rc) {
        return rc;
    }
    info->explicit_vr = strcmp(info->ts, DCM_TS_EXPLICIT) == 0;
    while (p.pos < p.len) {
        DcmElem el;
        rc = dcm_elem_read(&p, info->explicit_vr, &el, e);
        if (rc) {
            return rc;
        }
        if (el.group == 0x7FE0 && el.elem == 0x0010) {
            if (el.len == DCM_UNDEF) {
                return err_set(e, ERR_FORMAT,
                               "%s: Pixel Data is encapsulated (undefined length) but the "
                               "transfer syntax %s is uncompressed",
                               path, info->ts);
            }
            info->has_pixels = true;
            info->pixel_off = el.off;
            info->pixel_len = el.len;
            break; /* nothing after the pixels matters */
        }
        if (el.len == DCM_UNDEF) {
            bool ex = info->explicit_vr && strcmp(el.vr, "UN") != 0;
            rc = dcm_seq_skip(&p, ex, 1, e);
            if (rc) {
                return rc;
            }
            continue;
        }
        if (strcmp(el.vr, "SQ") != 0) {
            rc = dcm_elem_take(&p, &el, info, e);
            if (rc) {
                return rc;
            }
        }
        p.pos += el.len;
    }
    if (info->bits_stored < 0) {
        info->bits_stored = info->bits_alloc;
    }
    return ERR_OK;
}
