/* op_vol.h - small value parsers shared by the volume operations (iso,
 * section, cutout): a picture size WxH and a box X0:X1,Y0:Y1,Z0:Z1, both
 * TEXT fields checked in the run (ERR_USAGE naming the option). */
#ifndef ANAMICA_OP_VOL_H
#define ANAMICA_OP_VOL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "../core/text.h"
#include "op.h"

#define OP_STR_(x) #x
#define OP_STR(x) OP_STR_(x)   /* a numeric macro as a field's default text */
#define OP_PIC_MAX 16384       /* the largest picture side, pixels */

/* --name WxH (1 .. OP_PIC_MAX each). */
static inline int
op_vol_size(const OpArgs *a, const char *name, int *w, int *h, Err *e)
{
    const char *s = op_str(a, name);
    char *end;
    long x = s ? strtol(s, &end, 10) : 0, y = 0;
    if (s && end != s && (*end == 'x' || *end == 'X')) {
        const char *q = end + 1;
        y = strtol(q, &end, 10);
        y = end == q || *end ? 0 : y;
    }
    if (x < 1 || y < 1 || x > OP_PIC_MAX || y > OP_PIC_MAX) {
        return err_set(e, ERR_USAGE, "--%s '%s' is not WxH (pixels, 1 to %d)", name,
                       s ? s : "", OP_PIC_MAX);
    }
    *w = (int)x;
    *h = (int)y;
    return ERR_OK;
}

/* --name X0:X1,Y0:Y1,Z0:Z1 into lo[3], hi[3] (lo <= hi, finite). */
static inline int
op_vol_box(const OpArgs *a, const char *name, double lo[3], double hi[3], Err *e)
{
    const char *s = op_str(a, name), *p = s;
    char *end;
    for (int k = 0; p && k < 3; k++) {
        lo[k] = strtod(p, &end);
        if (end == p || *end != ':') {
            p = NULL;
            break;
        }
        p = end + 1;
        hi[k] = strtod(p, &end);
        if (end == p || *end != (k == 2 ? '\0' : ',') || !isfinite(lo[k]) || !isfinite(hi[k])
            || lo[k] > hi[k]) {
            p = NULL;
            break;
        }
        p = end + 1;
    }
    if (!p) {
        return err_set(e, ERR_USAGE, "--%s '%s' is not X0:X1,Y0:Y1,Z0:Z1 (X0 <= X1)", name,
                       s ? s : "");
    }
    return ERR_OK;
}

#endif
