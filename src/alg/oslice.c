#include "oslice.h"

#include <string.h>

#include "../core/orient.h"

static const char *const oslice_names[OSLICE_COUNT] = { "axial", "coronal", "sagittal" };
static const char *const oslice_short[OSLICE_COUNT] = { "ax", "cor", "sag" };

/* For each view: the patient axis along screen x and screen y, and the
 * patient direction (+1 toward R/A/S) screen x and y must run in for the
 * radiological convention. */
static const struct {
    int wx, wy, wn;
    int sx, sy;
} oslice_view[OSLICE_COUNT] = {
    [OSLICE_AXIAL] = { 0, 1, 2, -1, -1 },    /* x toward L, y toward P */
    [OSLICE_CORONAL] = { 0, 2, 1, -1, -1 },  /* x toward L, y toward I */
    [OSLICE_SAGITTAL] = { 1, 2, 0, -1, -1 }, /* x toward P, y toward I */
};

const char *
oslice_axis_name(OsliceAxis a)
{
    return (a >= 0 && a < OSLICE_COUNT) ? oslice_names[a] : "unknown";
}

OsliceAxis
oslice_axis_from_name(const char *name)
{
    for (int a = 0; a < OSLICE_COUNT; a++) {
        if (name && (strcmp(name, oslice_names[a]) == 0 || strcmp(name, oslice_short[a]) == 0)) {
            return (OsliceAxis)a;
        }
    }
    return OSLICE_COUNT;
}

int
oslice_voxel_axis(const Vol *v, OsliceAxis a)
{
    int axis_of[3], sign_of[3];
    orient_axis_map(&v->ijk_to_ras, axis_of, sign_of);
    return axis_of[oslice_view[a].wn];
}

long
oslice_count(const Vol *v, OsliceAxis a)
{
    return (long)v->dim[oslice_voxel_axis(v, a)];
}

int
oslice_extract(Img **out, Vol *v, OsliceAxis a, long index, OsliceConv conv, Err *e)
{
    *out = NULL;
    if (a < 0 || a >= OSLICE_COUNT) {
        return err_set(e, ERR_RANGE, "unknown slice axis");
    }
    int axis_of[3], sign_of[3];
    orient_axis_map(&v->ijk_to_ras, axis_of, sign_of);
    int wx = oslice_view[a].wx, wy = oslice_view[a].wy, wn = oslice_view[a].wn;
    int sx = oslice_view[a].sx, sy = oslice_view[a].sy;
    if (conv == OSLICE_NEUROLOGICAL && wx == 0) {
        sx = -sx;
    }
    int ax = axis_of[wx], ay = axis_of[wy], an = axis_of[wn];
    long n = (long)v->dim[an];
    if (index < 0 || index >= n) {
        return err_set(e, ERR_RANGE, "%s slice %ld is out of range: the volume has %ld "
                       "(0..%ld)", oslice_names[a], index, n, n - 1);
    }
    /* One slice needs no float copy of the whole volume: use the shared
     * view when some kernel already made it, else convert just these samples. */
    const float *f = atomic_load(&v->fview);
    int w = (int)v->dim[ax], h = (int)v->dim[ay];
    Img *im = img_new(w, h, 1, e);
    if (!im) {
        return ERR_NOMEM;
    }
    /* flip: the voxel index runs against the wanted screen direction */
    bool flip_x = sign_of[wx] != sx, flip_y = sign_of[wy] != sy;
    size_t stride[3] = { 1, v->dim[0], v->dim[0] * v->dim[1] };
    size_t base = (size_t)index * stride[an];
    for (int y = 0; y < h; y++) {
        size_t iy = (size_t)(flip_y ? h - 1 - y : y);
        float *row = im->data + (size_t)y * (size_t)w;
        for (int x = 0; x < w; x++) {
            size_t ix = (size_t)(flip_x ? w - 1 - x : x);
            size_t i = base + iy * stride[ay] + ix * stride[ax];
            row[x] = f ? f[i] : (float)vol_value_at(v, i);
        }
    }
    im->spacing[0] = v->spacing[ax];
    im->spacing[1] = v->spacing[ay];
    /* patient position of pixel (0,0) and of one step along x and y */
    double ijk[3] = { 0, 0, 0 };
    ijk[an] = (double)index;
    ijk[ax] = flip_x ? (double)(w - 1) : 0.0;
    ijk[ay] = flip_y ? (double)(h - 1) : 0.0;
    vol_index_to_ras(v, ijk, im->org);
    double dx[3] = { 0, 0, 0 }, dy[3] = { 0, 0, 0 };
    dx[ax] = flip_x ? -1.0 : 1.0;
    dy[ay] = flip_y ? -1.0 : 1.0;
    mat4_apply_dir(im->ux, &v->ijk_to_ras, dx);
    mat4_apply_dir(im->uy, &v->ijk_to_ras, dy);
    im->has_pos = true;
    double nux[3] = { -im->ux[0], -im->ux[1], -im->ux[2] };
    double nuy[3] = { -im->uy[0], -im->uy[1], -im->uy[2] };
    im->edge[IMG_EDGE_LEFT][0] = orient_letter(nux);
    im->edge[IMG_EDGE_RIGHT][0] = orient_letter(im->ux);
    im->edge[IMG_EDGE_TOP][0] = orient_letter(nuy);
    im->edge[IMG_EDGE_BOTTOM][0] = orient_letter(im->uy);
    *out = im;
    return ERR_OK;
}
