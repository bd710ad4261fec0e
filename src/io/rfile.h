/* rfile.h - reading input files, plain or gzip, with exact-length reads.
 *
 * Layer: io.  One reader for every format: zlib's gz stream reads plain files
 * transparently, so .nii and .nii.gz share a code path, and a read never
 * pulls more than the header promised (a gzip bomb cannot make us allocate).
 * Inputs are opened read-only and never modified.
 * Every error message names the file and says what was being read.
 */
#ifndef ANAMICA_RFILE_H
#define ANAMICA_RFILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "../core/err.h"

typedef struct RFile {
    void *gz;          /* gzFile */
    char path[1024];
    uint64_t pos;      /* bytes of (decompressed) content consumed */
    bool compressed;   /* the file is gzip */
} RFile;

int rfile_open(RFile *f, const char *path, Err *e);
void rfile_close(RFile *f);

/* Reads exactly n bytes or fails with ERR_FORMAT ("PATH: file ends after N
 * bytes while reading WHAT (needs M)") or ERR_IO for a corrupt gzip stream. */
int rfile_read(RFile *f, void *buf, size_t n, const char *what, Err *e);

/* Reads up to n bytes; *got receives how many (0 at end of file). */
int rfile_read_some(RFile *f, void *buf, size_t n, size_t *got, Err *e);

/* Moves forward to absolute offset off (off >= pos), failing at end of file
 * with ERR_FORMAT ("PATH: file ends after N bytes, short of offset OFF (WHAT)"). */
int rfile_seek(RFile *f, uint64_t off, const char *what, Err *e);

/* Reads a whole file (decompressing gzip) of at most max bytes into a new
 * buffer with a terminating NUL (not counted in *len).  Free with alloc_free. */
int rfile_slurp(const char *path, size_t max, char **buf, size_t *len, Err *e);

/* True when path names an existing directory / regular file. */
bool rfile_is_dir(const char *path);
bool rfile_is_file(const char *path);

/* True if path ends with suffix, ignoring case. */
bool rfile_has_suffix(const char *path, const char *suffix);

#endif
