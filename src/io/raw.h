/* raw.h - headerless raw volumes described by explicit flags.
 *
 * Layer: io.  `--raw DIMX,DIMY,DIMZ --type int16 --endian little
 * --spacing SX,SY,SZ --skip BYTES`: the data must hold at least
 * skip + nx*ny*nz*size bytes (gzip allowed); fewer is an error naming both
 * sizes.  Geometry: diagonal spacing, RAS axes, origin 0.
 */
#ifndef ANAMICA_RAW_H
#define ANAMICA_RAW_H

#include <stdbool.h>
#include <stdint.h>

#include "../core/err.h"
#include "../core/vol.h"

typedef struct RawSpec {
    int64_t dim[3];
    VolType type;
    bool big_endian;
    double spacing[3];   /* mm; 0 means 1 */
    uint64_t skip;       /* header bytes before the samples */
} RawSpec;

/* Fills spec from text flags (any may be NULL to keep the default:
 * type uint8, little endian, spacing 1, skip 0).  dims is required. */
int raw_spec_parse(RawSpec *spec, const char *dims, const char *type, const char *endian,
                   const char *spacing, const char *skip, Err *e);

int raw_read(Vol **out, const char *path, const RawSpec *spec, Err *e);

/* Writes the samples only (native type, host byte order unless big_endian). */
int raw_write(const char *path, const Vol *v, bool big_endian, Err *e);

#endif
