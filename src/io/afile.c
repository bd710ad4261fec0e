#define _POSIX_C_SOURCE 200809L
#include "afile.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

int
afile_open(AFile *af, const char *path, bool gzip, Err *e)
{
    memset(af, 0, sizeof *af);
    if (strlen(path) >= sizeof af->path - 1) {
        return err_set(e, ERR_RANGE, "%s: path is too long", path);
    }
    snprintf(af->path, sizeof af->path, "%s", path);
    int fd;
    if (strcmp(path, "-") == 0) {
        fd = dup(STDOUT_FILENO);
        if (fd < 0) {
            return err_set(e, ERR_IO, "standard output: %s", strerror(errno));
        }
    } else {
        snprintf(af->tmp, sizeof af->tmp, "%s.tmpXXXXXX", path);
        fd = mkstemp(af->tmp);
        if (fd < 0) {
            int er = errno;
            af->tmp[0] = '\0';
            return err_set(e, ERR_IO, "%s: cannot create a file in its folder: %s", path,
                           strerror(er));
        }
        /* mkstemp makes 0600; an output is an ordinary file, so give it the
         * mode open() would have: 0666 less the umask */
        mode_t um = umask(0);
        umask(um);
        fchmod(fd, 0666 & ~um);
    }
    if (gzip) {
        af->gz = gzdopen(fd, "wb6");
        if (!af->gz) {
            close(fd);
            afile_abort(af);
            return err_set(e, ERR_NOMEM, "%s: cannot start gzip stream", path);
        }
    } else {
        af->fp = fdopen(fd, "wb");
        if (!af->fp) {
            close(fd);
            afile_abort(af);
            return err_set(e, ERR_IO, "%s: %s", path, strerror(errno));
        }
    }
    return ERR_OK;
}

int
afile_write(AFile *af, const void *buf, size_t n, Err *e)
{
    if (af->failed) {
        return err_set(e, ERR_IO, "%s: an earlier write failed", af->path);
    }
    if (n == 0) {
        return ERR_OK;
    }
    if (af->gz) {
        const char *p = buf;
        while (n) {
            unsigned chunk = n > (1u << 30) ? (1u << 30) : (unsigned)n;
            int w = gzwrite((gzFile)af->gz, p, chunk);
            if (w <= 0) {
                af->failed = true;
                return err_set(e, ERR_IO, "%s: write failed (disk full?)", af->path);
            }
            p += w;
            n -= (size_t)w;
        }
        return ERR_OK;
    }
    if (fwrite(buf, 1, n, af->fp) != n) {
        af->failed = true;
        return err_set(e, ERR_IO, "%s: write failed: %s", af->path, strerror(errno));
    }
    return ERR_OK;
}

FILE *
afile_stdio(AFile *af)
{
    return af->fp;
}

int
afile_commit(AFile *af, Err *e)
{
    int rc = ERR_OK;
    if (af->gz) {
        if (gzclose_w((gzFile)af->gz) != Z_OK) {
            rc = err_set(e, ERR_IO, "%s: write failed while finishing gzip stream", af->path);
        }
        af->gz = NULL;
    } else if (af->fp) {
        if (fflush(af->fp) != 0 || (af->tmp[0] && fsync(fileno(af->fp)) != 0)) {
            rc = err_set(e, ERR_IO, "%s: write failed: %s", af->path, strerror(errno));
        }
        if (fclose(af->fp) != 0 && !rc) {
            rc = err_set(e, ERR_IO, "%s: write failed: %s", af->path, strerror(errno));
        }
        af->fp = NULL;
    }
    if (!rc && af->failed) {
        rc = err_set(e, ERR_IO, "%s: an earlier write failed", af->path);
    }
    if (rc) {
        afile_abort(af);
        return rc;
    }
    if (af->tmp[0]) {
        if (rename(af->tmp, af->path) != 0) {
            rc = err_set(e, ERR_IO, "%s: cannot replace file: %s", af->path, strerror(errno));
            afile_abort(af);
            return rc;
        }
        af->tmp[0] = '\0';
    }
    return ERR_OK;
}

void
afile_abort(AFile *af)
{
    if (af->gz) {
        gzclose_w((gzFile)af->gz);
        af->gz = NULL;
    }
    if (af->fp) {
        fclose(af->fp);
        af->fp = NULL;
    }
    if (af->tmp[0]) {
        unlink(af->tmp);
        af->tmp[0] = '\0';
    }
}
