/* mha.h - MetaImage reader and writer (.mha single file, .mhd + raw data).
 *
 * Layer: io.  Header keys read: ObjectType, NDims (2 or 3; 4 with a frame
 * pick), DimSize, ElementType (MET_UCHAR, MET_CHAR, MET_SHORT, MET_USHORT,
 * MET_INT, MET_UINT, MET_FLOAT, MET_DOUBLE), ElementSpacing (or
 * ElementSize), Offset (or Position/Origin), TransformMatrix (or
 * Rotation/Orientation), BinaryDataByteOrderMSB (or ElementByteOrderMSB),
 * CompressedData (+ CompressedDataSize), HeaderSize (-1 = data at the end),
 * ElementNumberOfChannels (1 only), ElementDataFile (LOCAL or a file name;
 * LIST and %d patterns: a clear error).  MetaImage is in LPS: converted to
 * anamica's RAS on read and back on write.  Writes .mha or .mhd + .raw,
 * zlib-compressed (CompressedData = True) when asked.
 */
#ifndef ANAMICA_MHA_H
#define ANAMICA_MHA_H

#include <stdbool.h>

#include "../core/err.h"
#include "../core/vol.h"

bool mha_probe(const char *path);
int mha_read(Vol **out, const char *path, int frame, Err *e);
/* Writes .mha (data inline) or .mhd (+ NAME.raw, or NAME.zraw compressed),
 * little endian.  The native type is kept bit-exact, except that MetaImage
 * has no slope/intercept: a volume with slope != 1 or inter != 0 is written
 * as MET_FLOAT holding the scaled values.  TransformMatrix is written
 * column-major (ITK's convention), values with %.17g so doubles round trip.
 * A single slice gets NDims = 2 when its geometry fits in 2-D. */
int mha_write(const char *path, const Vol *v, bool compress, Err *e);

#endif
