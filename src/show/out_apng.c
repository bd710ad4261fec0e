#include "out_apng.h"

#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "../core/alloc.h"
#include "../io/afile.h"

#define OUT_APNG_ZBUF (256u << 10)   /* deflate output: one IDAT/fdAT each time it fills */

struct OutApng {
    AFile af;
    Err *e;               /* where the first write error went */
    int w, h, nc, n_frames, added, delay_ms;
    uint32_t seq;         /* next fcTL/fdAT sequence number */
    int code;             /* sticky error */
    size_t stride;
    uint8_t *prev, *cur;  /* unfiltered rows (prev starts as zeros) */
    uint8_t *filt;        /* 5 candidate filtered rows, each 1 + stride bytes */
    uint8_t *rgb;         /* a grey row expanded for an RGB writer */
    uint8_t *zbuf;
};

static void
out_apng_be32(uint8_t *b, uint32_t v)
{
    b[0] = (uint8_t)(v >> 24);
    b[1] = (uint8_t)(v >> 16);
    b[2] = (uint8_t)(v >> 8);
    b[3] = (uint8_t)v;
}

/* One chunk: length, type, [seq], data, CRC of type + seq + data. */
static int
out_apng_chunk(OutApng *a, const char *type, const uint8_t *seq4, const uint8_t *data,
               size_t n, Err *e)
{
    size_t len = n + (seq4 ? 4 : 0);
    if (len > 0x7fffffffu) {
        return err_set(e, ERR_RANGE, "%s: PNG chunk too large", a->af.path);
    }
    uint8_t hd[8];
    out_apng_be32(hd, (uint32_t)len);
    memcpy(hd + 4, type, 4);
    uLong crc = crc32(0L, Z_NULL, 0);
    crc = crc32(crc, hd + 4, 4);
    if (seq4) {
        crc = crc32(crc, seq4, 4);
    }
    if (n) {
        crc = crc32_z(crc, data, n);
    }
    uint8_t tl[4];
    out_apng_be32(tl, (uint32_t)crc);
    int rc = afile_write(&a->af, hd, 8, e);
    if (!rc && seq4) {
        rc = afile_write(&a->af, seq4, 4, e);
    }
    if (!rc && n) {
        rc = afile_write(&a->af, data, n, e);
    }
    if (!rc) {
        rc = afile_write(&a->af, tl, 4, e);
    }
    return rc;
}

static int
out_apng_text(OutApng *a, const char *key, const char *val, Err *e)
{
    size_t kl = strlen(key), vl = strlen(val);
    uint8_t *b = alloc_array(kl + 1 + vl + 1, 1, "PNG text", e);
    if (!b) {
        return ERR_NOMEM;
    }
    memcpy(b, key, kl + 1);   /* keyword, NUL, text (no NUL) */
    memcpy(b + kl + 1, val, vl);
    int rc = out_apng_chunk(a, "tEXt", NULL, b, kl + 1 + vl, e);
    alloc_free(b);
    return rc;
}

/* Emits the deflate output gathered so far as IDAT (frame 1) or fdAT. */
static int
out_apng_flush_z(OutApng *a, z_stream *zs, Err *e)
{
    size_t n = OUT_APNG_ZBUF - zs->avail_out;
    if (n == 0) {
        return ERR_OK;
    }
    int rc;
    if (a->added == 0) {
        rc = out_apng_chunk(a, "IDAT", NULL, a->zbuf, n, e);
    } else {
        uint8_t s[4];
        out_apng_be32(s, a->seq++);
        rc = out_apng_chunk(a, "fdAT", s, a->zbuf, n, e);
    }
    zs->next_out = a->zbuf;
    zs->avail_out = OUT_APNG_ZBUF;
    return rc;
}

static int
out_apng_paeth(int l, int u, int ul)
{
    int p = l + u - ul;
    int pa = abs(p - l), pb = abs(p - u), pc = abs(p - ul);
    return (pa <= pb && pa <= pc) ? l : (pb <= pc ? u : ul);
}

/* Filters row cur (prev above) every way; returns the best candidate. */
static const uint8_t *
out_apng_filter(OutApng *a)
{
    size_t s = a->stride, bpp = (size_t)a->nc, best = 0;
    unsigned long best_sum = 0;
    for (int f = 0; f < 5; f++) {
        uint8_t *o = a->filt + (size_t)f * (s + 1);
        o[0] = (uint8_t)f;
        unsigned long sum = 0;
        for (size_t i = 0; i < s; i++) {
            int x = a->cur[i], l = i >= bpp ? a->cur[i - bpp] : 0, u = a->prev[i];
            int ul = i >= bpp ? a->prev[i - bpp] : 0, pr = 0;
            switch (f) {
            case 1: pr = l; break;
            case 2: pr = u; break;
            case 3: pr = (l + u) / 2; break;
            case 4: pr = out_apng_paeth(l, u, ul); break;
            default: break;
            }
            uint8_t v = (uint8_t)(x - pr);
            o[i + 1] = v;
            sum += v < 128 ? v : 256u - v;   /* |signed byte| */
        }
        if (f == 0 || sum < best_sum) {
            best_sum = sum;
            best = (size_t)f;
        }
    }
    return a->filt + best * (s + 1);
}

void
out_apng_abort(OutApng *a)
{
    if (!a) {
        return;
    }
    afile_abort(&a->af);
    alloc_free(a->prev);
    alloc_free(a->cur);
    alloc_free(a->filt);
    alloc_free(a->rgb);
    alloc_free(a->zbuf);
    alloc_free(a);
}

int
out_apng_open(OutApng **out, const char *path, int w, int h, int nc, int n_frames,
              int delay_ms, const char *cmdline, Err *e)
{
    *out = NULL;
    if (w < 1 || h < 1 || w > IMG_DIM_MAX || h > IMG_DIM_MAX || (nc != 1 && nc != 3)) {
        return err_set(e, ERR_RANGE, "%s: cannot write a %dx%d %d-channel animation", path, w,
                       h, nc);
    }
    if (n_frames < 1 || n_frames > 100000) {
        return err_set(e, ERR_RANGE, "%s: %d frames: an animation has 1 to 100000", path,
                       n_frames);
    }
    if (delay_ms < 0 || delay_ms > 65535) {
        return err_set(e, ERR_RANGE, "%s: frame delay %d ms: want 0 to 65535", path, delay_ms);
    }
    OutApng *a = alloc_zero(1, sizeof *a, "APNG writer", e);
    if (!a) {
        return ERR_NOMEM;
    }
    a->w = w;
    a->h = h;
    a->nc = nc;
    a->n_frames = n_frames;
    a->delay_ms = delay_ms;
    a->stride = (size_t)w * (size_t)nc;
    a->prev = alloc_zero(a->stride, 1, "APNG rows", e);
    a->cur = alloc_array(a->stride, 1, "APNG rows", e);
    a->filt = alloc_array(5, a->stride + 1, "APNG rows", e);
    a->rgb = alloc_array((size_t)w, 3, "APNG rows", e);
    a->zbuf = alloc_array(OUT_APNG_ZBUF, 1, "APNG buffer", e);
    if (!a->prev || !a->cur || !a->filt || !a->rgb || !a->zbuf) {
        out_apng_abort(a);
        return ERR_NOMEM;
    }
    int rc = afile_open(&a->af, path, false, e);
    if (rc) {
        out_apng_abort(a);
        return rc;
    }
    static const uint8_t sig[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
    uint8_t ihdr[13], actl[8];
    out_apng_be32(ihdr, (uint32_t)w);
    out_apng_be32(ihdr + 4, (uint32_t)h);
    ihdr[8] = 8;                     /* bit depth */
    ihdr[9] = nc == 1 ? 0 : 2;       /* grey, RGB */
    ihdr[10] = ihdr[11] = ihdr[12] = 0;
    out_apng_be32(actl, (uint32_t)n_frames);
    out_apng_be32(actl + 4, 0);      /* num_plays: loop forever */
    rc = afile_write(&a->af, sig, sizeof sig, e);
    rc = rc ? rc : out_apng_chunk(a, "IHDR", NULL, ihdr, sizeof ihdr, e);
    rc = rc ? rc : out_apng_chunk(a, "acTL", NULL, actl, sizeof actl, e);
    rc = rc ? rc : out_apng_text(a, "Software", "anamica", e);
    if (!rc && cmdline) {
        rc = out_apng_text(a, "Comment", cmdline, e);
    }
    if (rc) {
        out_apng_abort(a);
        return rc;
    }
    *out = a;
    return ERR_OK;
}

static int
out_apng_frame(OutApng *a, const Pix *p, Err *e)
{
    uint8_t fc[26];
    out_apng_be32(fc, a->seq++);
    out_apng_be32(fc + 4, (uint32_t)a->w);
    out_apng_be32(fc + 8, (uint32_t)a->h);
    out_apng_be32(fc + 12, 0);               /* x, y offsets */
    out_apng_be32(fc + 16, 0);
    fc[20] = (uint8_t)(a->delay_ms >> 8);    /* delay_num / delay_den seconds */
    fc[21] = (uint8_t)a->delay_ms;
    fc[22] = 1000 >> 8;
    fc[23] = 1000 & 0xff;
    fc[24] = 0;                              /* dispose_op none */
    fc[25] = 0;                              /* blend_op source */
    int rc = out_apng_chunk(a, "fcTL", NULL, fc, sizeof fc, e);
    if (rc) {
        return rc;
    }
    z_stream zs;
    memset(&zs, 0, sizeof zs);
    if (deflateInit(&zs, 6) != Z_OK) {
        return err_set(e, ERR_NOMEM, "%s: cannot start the deflate encoder", a->af.path);
    }
    zs.next_out = a->zbuf;
    zs.avail_out = OUT_APNG_ZBUF;
    memset(a->prev, 0, a->stride);
    size_t pstride = (size_t)p->w * (size_t)p->nc;
    for (int y = 0; y <= a->h && !rc; y++) {
        int flush = y == a->h ? Z_FINISH : Z_NO_FLUSH;
        if (y < a->h) {
            const uint8_t *src = p->data + (size_t)y * pstride;
            if (p->nc == a->nc) {
                memcpy(a->cur, src, a->stride);
            } else {
                for (int x = 0; x < a->w; x++) {
                    memset(a->cur + 3 * (size_t)x, src[x], 3);
                }
            }
            zs.next_in = (Bytef *)out_apng_filter(a);
            zs.avail_in = (uInt)(a->stride + 1);
            uint8_t *t = a->prev;
            a->prev = a->cur;
            a->cur = t;
        } else {
            zs.next_in = NULL;
            zs.avail_in = 0;
        }
        for (;;) {
            int zr = deflate(&zs, flush);
            if (zr == Z_STREAM_ERROR) {
                rc = err_set(e, ERR_FORMAT, "%s: deflate failed", a->af.path);
                break;
            }
            if (zs.avail_out == 0) {
                if ((rc = out_apng_flush_z(a, &zs, e))) {
                    break;
                }
                continue;
            }
            if (flush == Z_FINISH ? zr == Z_STREAM_END : zs.avail_in == 0) {
                break;
            }
        }
    }
    if (!rc) {
        rc = out_apng_flush_z(a, &zs, e);
    }
    deflateEnd(&zs);
    return rc;
}

int
out_apng_add(OutApng *a, const Pix *p, Err *e)
{
    if (a->code) {
        return err_set(e, a->code, "%s: an earlier frame failed", a->af.path);
    }
    int rc;
    if (a->added >= a->n_frames) {
        rc = err_set(e, ERR_RANGE, "%s: frame %d is one too many (the animation has %d)",
                     a->af.path, a->added + 1, a->n_frames);
    } else if (!p || p->w != a->w || p->h != a->h) {
        rc = err_set(e, ERR_RANGE, "%s: frame %d is %dx%d, the animation's frames are %dx%d "
                     "(all frames must be the same size)", a->af.path, a->added + 1,
                     p ? p->w : 0, p ? p->h : 0, a->w, a->h);
    } else if (p->nc != a->nc && !(p->nc == 1 && a->nc == 3)) {
        rc = err_set(e, ERR_RANGE, "%s: frame %d has %d channels, the animation is grey "
                     "(1 channel)", a->af.path, a->added + 1, p->nc);
    } else {
        rc = out_apng_frame(a, p, e);
    }
    if (rc) {
        a->code = rc;
        return rc;
    }
    a->added++;
    return ERR_OK;
}

int
out_apng_close(OutApng *a, Err *e)
{
    int rc = a->code;
    if (rc) {
        err_set(e, rc, "%s: not written: a frame failed", a->af.path);
    } else if (a->added != a->n_frames) {
        rc = err_set(e, ERR_RANGE, "%s: %d of %d frames given: not written", a->af.path,
                     a->added, a->n_frames);
    } else {
        rc = out_apng_chunk(a, "IEND", NULL, NULL, 0, e);
        rc = rc ? rc : afile_commit(&a->af, e);
    }
    out_apng_abort(a);   /* after commit: frees only */
    return rc;
}

int
out_apng_write(const char *path, const Pix *const *frames, int n, int delay_ms,
               const char *cmdline, Err *e)
{
    if (n < 1 || !frames[0]) {
        return err_set(e, ERR_RANGE, "%s: an animation needs at least one frame", path);
    }
    OutApng *a;
    int nc = frames[0]->nc;
    for (int i = 1; i < n; i++) {
        nc = frames[i] && frames[i]->nc == 3 ? 3 : nc;
    }
    int rc = out_apng_open(&a, path, frames[0]->w, frames[0]->h, nc, n, delay_ms, cmdline, e);
    for (int i = 0; i < n && !rc; i++) {
        rc = out_apng_add(a, frames[i], e);
    }
    if (rc) {
        out_apng_abort(a);
        return rc;
    }
    return out_apng_close(a, e);
}
