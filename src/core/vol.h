/* vol.h - the scalar volume: samples, geometry and value scaling.
 *
 * Layer: core.  A Vol holds nx*ny*nz samples (x fastest, then y, then z) in
 * their original storage type (uint8 ... float64), the affine map from voxel
 * index (i,j,k) to patient coordinates (RAS+, mm) and the linear value scaling
 * value = raw * slope + inter.  Keeping the native type makes every format
 * round trip bit-exact and keeps a 512x512x400 int16 CT at 200 MiB; kernels
 * that want floats ask for vol_values(), a float32 view made once on demand
 * and shared (it is the data itself for unscaled float32 volumes).
 *
 * Ownership: volumes are reference counted (vol_ref/vol_unref) because a
 * window and several jobs read the same scan at once.  A volume is mutable
 * only until it is published (handed to a second owner); after that treat it
 * as read-only -- a change makes a new volume.
 * Thread safety: vol_ref, vol_unref and vol_values may be called from any
 * thread on a published volume.
 */
#ifndef ANAMICA_VOL_H
#define ANAMICA_VOL_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "err.h"
#include "mat.h"

typedef enum {
    VOL_TYPE_NONE = 0,
    VOL_U8,
    VOL_I8,
    VOL_I16,
    VOL_U16,
    VOL_I32,
    VOL_U32,
    VOL_F32,
    VOL_F64,
    VOL_TYPE_COUNT
} VolType;

/* Where the index-to-patient matrix came from, best first for display. */
typedef enum {
    VOL_XFORM_NONE = 0,   /* spacing only: orientation unknown, shown as RAS */
    VOL_XFORM_QFORM,      /* NIfTI qform */
    VOL_XFORM_SFORM,      /* NIfTI sform */
    VOL_XFORM_HEADER,     /* MetaImage TransformMatrix/Offset */
    VOL_XFORM_DICOM,      /* DICOM Image Position/Orientation (Patient) */
    VOL_XFORM_COUNT
} VolXform;

/* Largest size of one axis.  Bigger than any scanner makes (DICOM allows
 * 65535 rows), small enough that index arithmetic in int never overflows. */
#define VOL_DIM_MAX 65535

/* Bounds of a usable voxel size, mm: a nanometre to a kilometre.  Beyond
 * them the step arithmetic of renderers and meshers overflows or spins
 * (issue 14: Pixel Spacing 1e200 crashed `render`). */
#define VOL_SPACING_MIN 1e-6
#define VOL_SPACING_MAX 1e6

typedef struct Vol {
    atomic_int refs;
    size_t dim[3];           /* nx, ny, nz, each >= 1 */
    double spacing[3];       /* mm; kept equal to the column norms of ijk_to_ras */
    Mat4 ijk_to_ras;         /* voxel index -> patient RAS+ mm */
    VolXform xform;          /* how ijk_to_ras was obtained */
    VolType type;            /* storage type of data (the file's datatype) */
    double slope, inter;     /* value = raw * slope + inter */
    void *data;              /* owned: dim product samples of `type` */
    _Atomic(float *) fview;  /* lazily made float values; may alias data */
    atomic_int range_state;  /* vol_range_once: 0 not yet, 2 range_c holds it */
    double range_c[2];
    int n_frames;            /* frames (4th dimension) in the file; 1 for 3-D */
    int frame;               /* which frame this volume holds */
    char format[64];         /* e.g. "NIfTI-1 (gzip)", "DICOM series (5 files)" */
    char descrip[81];        /* free text from the header, may be empty */
    /* Why the voxel size is a stand-in (1 mm along that axis): the header
     * gave none that can be used.  Empty when the spacing is known.  Measures
     * in mm refuse such a volume (vol_mm_check). */
    char spacing_unknown[128];
    /* What the reader noticed and the user must hear (the core never
     * prints; `info` and the command-line driver show it).  Empty if none. */
    char warn[256];
} Vol;

/* Bytes per sample, short name ("int16"), or VOL_TYPE_NONE for an unknown name. */
size_t vol_type_size(VolType t);
const char *vol_type_name(VolType t);
VolType vol_type_from_name(const char *name);

/* Checks dims before anything is allocated: each in 1..VOL_DIM_MAX, the
 * sample count and byte size without overflow and within the memory limit.
 * `what` names the file in the message. */
int vol_dims_check(const int64_t dim[3], VolType t, const char *what, Err *e);

/* New volume with refs = 1, uninitialised samples, identity scaling,
 * 1 mm spacing and an identity orientation.  NULL + e on failure. */
Vol *vol_new(VolType t, const size_t dim[3], const char *what, Err *e);

/* New volume with the same dims, geometry and scaling as `like`, of type t. */
Vol *vol_new_like(const Vol *like, VolType t, Err *e);

Vol *vol_ref(Vol *v);           /* returns v; NULL-safe */
void vol_unref(Vol *v);         /* frees at zero; NULL-safe */

size_t vol_count(const Vol *v); /* nx*ny*nz */
size_t vol_bytes(const Vol *v); /* vol_count * sample size */

/* Sets the index->patient matrix and refreshes spacing from it. */
void vol_geometry_set(Vol *v, const Mat4 *ijk_to_ras, VolXform src);

/* Sets a diagonal geometry: spacing sx,sy,sz and origin 0, axes RAS. */
void vol_spacing_set(Vol *v, double sx, double sy, double sz);

/* The one check that a volume made from outside data is usable, run by
 * vio_read after every reader: dims 1..VOL_DIM_MAX, spacing finite and
 * within VOL_SPACING_MIN..VOL_SPACING_MAX, the index-to-patient matrix
 * finite with independent columns.  `what` names the file in the message
 * ("FILE: voxel spacing 1e+200 mm is out of range 1e-06 .. 1e+06"). */
int vol_check(const Vol *v, const char *what, Err *e);

/* True unless a reader marked the spacing unknown (spacing_unknown). */
bool vol_spacing_known(const Vol *v);

/* ERR_UNSUPPORTED naming `what` (a measure) when the spacing is unknown, so
 * that no result in mm rests on a stand-in 1 mm. */
int vol_mm_check(const Vol *v, const char *what, Err *e);

/* Marks the spacing unknown with the reason, and adds the reason to warn. */
void vol_spacing_unknown_set(Vol *v, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* Appends a warning ("; " between two); a full buffer keeps what fits. */
void vol_warn(Vol *v, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Raw (unscaled) sample i as double; value (scaled) sample i. */
double vol_raw_at(const Vol *v, size_t i);
double vol_value_at(const Vol *v, size_t i);

static inline size_t
vol_index(const Vol *v, size_t x, size_t y, size_t z)
{
    return x + v->dim[0] * (y + v->dim[1] * z);
}

/* Float32 view of the scaled values, made on first use and kept with the
 * volume (thread-safe; two racing callers agree on one buffer).  NULL + e
 * if memory runs out. */
const float *vol_values(Vol *v, Err *e);

/* Range of the scaled values (NaN samples skipped; both NaN if none). */
void vol_range(const Vol *v, double *lo, double *hi);
/* The same, computed on the first call and kept: for a volume whose samples
 * no longer change (one that was read or made and handed on).  Renderers ask
 * for it per frame; a full pass each time is too slow. */
void vol_range_once(const Vol *v, double *lo, double *hi);

/* Patient position (RAS mm) of a voxel index (fractional indices allowed). */
void vol_index_to_ras(const Vol *v, const double ijk[3], double ras[3]);

#endif
