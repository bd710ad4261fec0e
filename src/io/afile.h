/* afile.h - atomic output files: write a temporary file, then rename.
 *
 * Layer: io.  Every file anamica writes goes through here, so a failed or
 * cancelled write leaves the old file exactly as it was: the data go to a
 * temporary file in the same folder (same file system, so rename is atomic)
 * and only afile_commit() renames it over the target.  Optional gzip.
 * `-` as path means standard output (written directly, no rename).
 */
#ifndef ANAMICA_AFILE_H
#define ANAMICA_AFILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "../core/err.h"

typedef struct AFile {
    FILE *fp;          /* the temporary file (or stdout) */
    void *gz;          /* gzFile when compressing */
    char path[1024];   /* target */
    char tmp[1040];    /* temporary name; "" for stdout */
    bool failed;
} AFile;

/* Opens a temporary file beside path; gzip compresses the stream. */
int afile_open(AFile *af, const char *path, bool gzip, Err *e);

/* Writes n bytes (errors are sticky and reported here and at commit). */
int afile_write(AFile *af, const void *buf, size_t n, Err *e);

/* The stdio stream, for libraries that want a FILE * (not with gzip). */
FILE *afile_stdio(AFile *af);

/* Flushes, syncs and renames over the target.  On failure the temporary
 * file is removed and the target is untouched.  Always closes. */
int afile_commit(AFile *af, Err *e);

/* Removes the temporary file; the target is untouched.  Safe after commit. */
void afile_abort(AFile *af);

#endif
