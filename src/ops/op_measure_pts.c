/* op_measure_pts.c - helpers of the `measure` operations (op_measure.h). */
#include <stdlib.h>
#include <string.h>

#include "op_measure.h"

int
opm_point(const OpArgs *a, const Vol *v, const char *name, double ras[3], Err *e)
{
    char rn[40];
    snprintf(rn, sizeof rn, "%s-ras", name);
    bool vox = op_given(a, name), mm = op_given(a, rn);
    if (vox == mm) {
        return err_set(e, ERR_USAGE, "give --%s I,J,K (voxel indices; patient mm with --ras) "
                       "or --%s X,Y,Z (patient mm)%s", name, rn, vox ? ", not both" : "");
    }
    int n;
    const double *p = op_vec(a, vox ? name : rn, &n);
    if (!p || n != 3) {
        return err_set(e, ERR_USAGE, "--%s: not a point", vox ? name : rn);
    }
    if (mm || op_flag(a, "ras")) {
        memcpy(ras, p, 3 * sizeof *ras);
    } else {
        vol_index_to_ras(v, p, ras);
    }
    return ERR_OK;
}
