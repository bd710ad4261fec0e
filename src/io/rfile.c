#define _POSIX_C_SOURCE 200809L
#include "rfile.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "../core/alloc.h"

/* zlib's message without its "<fd:3>: " prefix, which means nothing to users. */
static const char *
rfile_zmsg(gzFile gz, int *zerr)
{
    const char *m = gzerror(gz, zerr);
    if (m && m[0] == '<') {
        const char *c = strstr(m, ">: ");
        m = c ? c + 3 : m;
    }
    return m && *m ? m : "unknown error";
}

int
rfile_open(RFile *f, const char *path, Err *e)
{
    memset(f, 0, sizeof *f);
    snprintf(f->path, sizeof f->path, "%s", path);
    int fd = open(path, O_RDONLY);
    if (fd < 0) {
        return err_set(e, ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    }
    struct stat st;
    if (fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
        close(fd);
        return err_set(e, ERR_IO, "%s: is a directory, not a file", path);
    }
    unsigned char magic[2] = { 0, 0 };
    ssize_t got = pread(fd, magic, 2, 0);
    f->compressed = got == 2 && magic[0] == 0x1f && magic[1] == 0x8b;
    gzFile gz = gzdopen(fd, "rb");
    if (!gz) {
        close(fd);
        return err_set(e, ERR_NOMEM, "%s: cannot start reading (out of memory)", path);
    }
    gzbuffer(gz, 1u << 17);
    f->gz = gz;
    return ERR_OK;
}

void
rfile_close(RFile *f)
{
    if (f->gz) {
        gzclose_r((gzFile)f->gz);
        f->gz = NULL;
    }
}

int
rfile_read_some(RFile *f, void *buf, size_t n, size_t *got, Err *e)
{
    size_t total = 0;
    unsigned char *p = buf;
    *got = 0;
    while (total < n) {
        unsigned chunk = (n - total) > (1u << 30) ? (1u << 30) : (unsigned)(n - total);
        int r = gzread((gzFile)f->gz, p + total, chunk);
        if (r < 0) {
            int zerr;
            const char *msg = rfile_zmsg((gzFile)f->gz, &zerr);
            return err_set(e, ERR_FORMAT, "%s: corrupt gzip data (%s) after %llu bytes", f->path,
                           msg, (unsigned long long)(f->pos + total));
        }
        if (r == 0) {
            int zerr;
            const char *msg = rfile_zmsg((gzFile)f->gz, &zerr);
            if (zerr != Z_OK && zerr != Z_BUF_ERROR) {
                return err_set(e, ERR_FORMAT, "%s: corrupt gzip data (%s) after %llu bytes",
                               f->path, msg, (unsigned long long)(f->pos + total));
            }
            if (zerr == Z_BUF_ERROR && f->compressed) {
                return err_set(e, ERR_FORMAT, "%s: gzip stream is truncated after %llu bytes",
                               f->path, (unsigned long long)(f->pos + total));
            }
            break;
        }
        total += (size_t)r;
    }
    f->pos += total;
    *got = total;
    return ERR_OK;
}

int
rfile_read(RFile *f, void *buf, size_t n, const char *what, Err *e)
{
    size_t got;
    uint64_t start = f->pos;
    int rc = rfile_read_some(f, buf, n, &got, e);
    if (rc) {
        return rc;
    }
    if (got < n) {
        return err_set(e, ERR_FORMAT, "%s: file ends after %llu bytes while reading %s "
                       "(needs %llu)", f->path, (unsigned long long)f->pos, what,
                       (unsigned long long)(start + n));
    }
    return ERR_OK;
}

int
rfile_seek(RFile *f, uint64_t off, const char *what, Err *e)
{
    if (off < f->pos) {
        return err_set(e, ERR_FORMAT, "%s: %s at offset %llu lies inside data already read",
                       f->path, what, (unsigned long long)off);
    }
    unsigned char tmp[8192];
    while (f->pos < off) {
        uint64_t left = off - f->pos;
        size_t n = left > sizeof tmp ? sizeof tmp : (size_t)left, got;
        int rc = rfile_read_some(f, tmp, n, &got, e);
        if (rc) {
            return rc;
        }
        /* the offset wanted, not the end of the chunk that came up short */
        if (got < n) {
            return err_set(e, ERR_FORMAT, "%s: file ends after %llu bytes, short of offset "
                           "%llu (%s)", f->path, (unsigned long long)f->pos,
                           (unsigned long long)off, what);
        }
    }
    return ERR_OK;
}

int
rfile_slurp(const char *path, size_t max, char **buf, size_t *len, Err *e)
{
    RFile f;
    *buf = NULL;
    *len = 0;
    int rc = rfile_open(&f, path, e);
    if (rc) {
        return rc;
    }
    size_t cap = 65536, n = 0;
    char *b = alloc_array(cap + 1, 1, path, e);
    if (!b) {
        rfile_close(&f);
        return ERR_NOMEM;
    }
    for (;;) {
        size_t got;
        rc = rfile_read_some(&f, b + n, cap - n, &got, e);
        if (rc) {
            break;
        }
        n += got;
        if (n < cap) {
            break;
        }
        if (cap >= max) {
            rc = err_set(e, ERR_RANGE, "%s: file is larger than the %zu bytes allowed", path, max);
            break;
        }
        size_t ncap = cap * 2 > max ? max : cap * 2;
        char *nb = alloc_array(ncap + 1, 1, path, e);
        if (!nb) {
            rc = ERR_NOMEM;
            break;
        }
        memcpy(nb, b, n);
        alloc_free(b);
        b = nb;
        cap = ncap;
    }
    rfile_close(&f);
    if (rc) {
        alloc_free(b);
        return rc;
    }
    b[n] = '\0';
    *buf = b;
    *len = n;
    return ERR_OK;
}

bool
rfile_is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

bool
rfile_is_file(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

bool
rfile_has_suffix(const char *path, const char *suffix)
{
    size_t n = strlen(path), m = strlen(suffix);
    return n >= m && strcasecmp(path + n - m, suffix) == 0;
}
