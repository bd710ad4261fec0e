#include "vio.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dcm.h"
#include "img2d.h"
#include "mha.h"
#include "nii.h"
#include "npy.h"
#include "rfile.h"

static bool
vio_dir_has_dicom(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) {
        return false;
    }
    bool found = false;
    struct dirent *de;
    char path[2048];
    while (!found && (de = readdir(d)) != NULL) {
        if (de->d_name[0] == '.') {
            continue;
        }
        snprintf(path, sizeof path, "%s/%s", dir, de->d_name);
        found = rfile_is_file(path) && dcm_probe(path);
    }
    closedir(d);
    return found;
}

static int
vio_read_any(Vol **out, const char *path, const VioOpts *o, Err *e)
{
    static const VioOpts defaults = { -1, NULL, 0.0 };
    *out = NULL;
    if (!o) {
        o = &defaults;
    }
    if (o->raw) {
        return raw_read(out, path, o->raw, e);
    }
    if (rfile_is_dir(path)) {
        if (vio_dir_has_dicom(path)) {
            return dcm_read_series(out, path, e);
        }
        return img2d_stack_read(out, &path, 1, o->slice_mm, e);
    }
    if (!rfile_is_file(path)) {
        /* a .hdr/.img pair given by a name that does not exist itself */
        return err_set(e, ERR_IO, "%s: no such file or folder", path);
    }
    if (mha_probe(path)) {
        return mha_read(out, path, o->frame, e);
    }
    if (nii_probe(path)) {
        return nii_read(out, path, o->frame, e);
    }
    if (dcm_probe(path)) {
        return dcm_read_file(out, path, e);
    }
    if (npy_probe(path)) {
        return npy_read(out, path, NULL, e);
    }
    if (img2d_probe(path)) {
        return img2d_read(out, path, e);
    }
    return err_set(e, ERR_UNSUPPORTED, "%s: unknown file format (anamica reads NIfTI, MetaImage, "
                   "DICOM, PNG, PGM and NumPy; for headerless data give --raw DIMS)", path);
}

/* The choke point: whatever a reader made is checked once here, so every
 * algorithm after it may assume a sane geometry (vol_check). */
static int
vio_checked(int rc, Vol **out, const char *what, Err *e)
{
    if (rc == ERR_OK && vol_check(*out, what, e)) {
        vol_unref(*out);
        *out = NULL;
        return e ? (int)e->code : ERR_RANGE;
    }
    return rc;
}

int
vio_read(Vol **out, const char *path, const VioOpts *o, Err *e)
{
    return vio_checked(vio_read_any(out, path, o, e), out, path, e);
}

int
vio_read_many(Vol **out, const char *const *paths, int n, const VioOpts *o, Err *e)
{
    if (n == 1) {
        return vio_read(out, paths[0], o, e);
    }
    *out = NULL;
    return vio_checked(img2d_stack_read(out, paths, n, o ? o->slice_mm : 0.0, e), out, paths[0],
                       e);
}

bool
vio_is_volume_name(const char *path)
{
    static const char *const ext[] = { ".nii", ".nii.gz", ".hdr", ".mha", ".mhd" };
    for (size_t i = 0; i < sizeof ext / sizeof ext[0]; i++) {
        if (rfile_has_suffix(path, ext[i])) {
            return true;
        }
    }
    return false;
}

int
vio_write(const char *path, const Vol *v, Err *e)
{
    if (rfile_has_suffix(path, ".mha") || rfile_has_suffix(path, ".mhd")) {
        return mha_write(path, v, false, e);
    }
    if (rfile_has_suffix(path, ".nii") || rfile_has_suffix(path, ".nii.gz")
        || rfile_has_suffix(path, ".hdr")) {
        return nii_write(path, v, e);
    }
    return err_set(e, ERR_USAGE, "%s: cannot tell the format to write from the name (use .nii, "
                   ".nii.gz, .hdr, .mha or .mhd)", path);
}

int
vio_write_img(const char *path, const Img *im, Err *e)
{
    if (im->nc != 1) {
        return err_set(e, ERR_UNSUPPORTED, "%s: only grey images can be written as volumes; "
                       "write RGB images as .png", path);
    }
    size_t d[3] = { (size_t)im->w, (size_t)im->h, 1 };
    Vol *v = vol_new(VOL_F32, d, path, e);
    if (!v) {
        return ERR_NOMEM;
    }
    memcpy(v->data, im->data, (size_t)im->w * (size_t)im->h * sizeof(float));
    Mat4 m;
    mat4_identity(&m);
    if (im->has_pos) {
        double nrm[3] = {
            im->ux[1] * im->uy[2] - im->ux[2] * im->uy[1],
            im->ux[2] * im->uy[0] - im->ux[0] * im->uy[2],
            im->ux[0] * im->uy[1] - im->ux[1] * im->uy[0],
        };
        double len = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
        for (int r = 0; r < 3; r++) {
            m.m[r][0] = im->ux[r];
            m.m[r][1] = im->uy[r];
            /* slice normal, as long as the geometric mean of the pixel sizes */
            m.m[r][2] = len > 0 ? nrm[r] / sqrt(len) : (r == 2);
            m.m[r][3] = im->org[r];
        }
        vol_geometry_set(v, &m, VOL_XFORM_HEADER);
    } else {
        /* the 2-D file convention (img2d.h): +i toward L, +j toward P */
        double sx = im->spacing[0] > 0 ? im->spacing[0] : 1.0;
        double sy = im->spacing[1] > 0 ? im->spacing[1] : 1.0;
        m.m[0][0] = -sx;
        m.m[1][1] = -sy;
        vol_geometry_set(v, &m, VOL_XFORM_NONE);
    }
    int rc = vio_write(path, v, e);
    vol_unref(v);
    return rc;
}
