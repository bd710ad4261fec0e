/* contour.c - the contours file of `measure volume`: a small strict JSON
 * reader for exactly the shape contour.h describes (other keys skipped). */
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "../core/alloc.h"
#include "../core/vol.h"
#include "contour.h"
#include "rfile.h"

typedef struct Js {
    const char *start, *p, *end, *name;
    Err *e;
} Js;

/* While parsing: each contour's offset into pts (pts may move as it grows). */
typedef struct Build {
    Contours *ct;
    size_t *off;
    size_t cap_pts;
} Build;

static int
js_fail(Js *j, const char *what)
{
    int line = 1;
    for (const char *q = j->start; q < j->p && q < j->end; q++) {
        line += *q == '\n';
    }
    return err_set(j->e, ERR_FORMAT, "%s: line %d: %s", j->name, line, what);
}

static void
js_ws(Js *j)
{
    while (j->p < j->end && (*j->p == ' ' || *j->p == '\t' || *j->p == '\n' || *j->p == '\r')) {
        j->p++;
    }
}

static bool
js_peek(Js *j, char c)
{
    js_ws(j);
    return j->p < j->end && *j->p == c;
}

static int
js_expect(Js *j, char c, const char *what)
{
    if (!js_peek(j, c)) {
        return js_fail(j, what);
    }
    j->p++;
    return ERR_OK;
}

/* A string; its first cap-1 bytes (no escapes decoded) into buf. */
static int
js_string(Js *j, char *buf, size_t cap)
{
    if (js_expect(j, '"', "expected a string")) {
        return ERR_FORMAT;
    }
    size_t k = 0;
    while (j->p < j->end && *j->p != '"') {
        if ((unsigned char)*j->p < 0x20) {
            return js_fail(j, "control character inside a string");
        }
        if (*j->p == '\\') {
            j->p++;
            if (j->p >= j->end) {
                break;
            }
        }
        if (k + 1 < cap) {
            buf[k++] = *j->p;
        }
        j->p++;
    }
    if (j->p >= j->end) {
        return js_fail(j, "the file ends inside a string");
    }
    j->p++;
    if (cap) {
        buf[k] = 0;
    }
    return ERR_OK;
}

static int
js_number(Js *j, double *v)
{
    js_ws(j);
    if (j->p >= j->end || !(*j->p == '-' || (*j->p >= '0' && *j->p <= '9'))) {
        return js_fail(j, "expected a number");
    }
    char tmp[64];
    size_t k = 0;
    while (j->p + k < j->end && k < sizeof tmp - 1 && strchr("+-.eE0123456789", j->p[k])) {
        tmp[k] = j->p[k];
        k++;
    }
    tmp[k] = 0;
    char *endp;
    *v = strtod(tmp, &endp);
    if (endp != tmp + k || !isfinite(*v)) {
        return js_fail(j, "malformed number");
    }
    j->p += k;
    return ERR_OK;
}

static int
js_skip(Js *j, int depth)
{
    if (depth > CONTOUR_MAX_DEPTH) {
        return js_fail(j, "values nested too deep");
    }
    js_ws(j);
    if (j->p >= j->end) {
        return js_fail(j, "the file ends where a value should be");
    }
    char c = *j->p;
    if (c == '"') {
        return js_string(j, NULL, 0);
    }
    if (c == '{' || c == '[') {
        char close = c == '{' ? '}' : ']';
        j->p++;
        if (js_peek(j, close)) {
            j->p++;
            return ERR_OK;
        }
        for (;;) {
            if (c == '{' && (js_string(j, NULL, 0) || js_expect(j, ':', "expected ':'"))) {
                return ERR_FORMAT;
            }
            if (js_skip(j, depth + 1)) {
                return ERR_FORMAT;
            }
            if (js_peek(j, ',')) {
                j->p++;
                continue;
            }
            return js_expect(j, close, c == '{' ? "expected ',' or '}'" : "expected ',' or ']'");
        }
    }
    static const char *const words[] = { "true", "false", "null" };
    for (int w = 0; w < 3; w++) {
        size_t L = strlen(words[w]);
        if ((size_t)(j->end - j->p) >= L && memcmp(j->p, words[w], L) == 0) {
            j->p += L;
            return ERR_OK;
        }
    }
    double v;
    return js_number(j, &v);
}

static int
push(Build *b, Js *j, double x, double y)
{
    Contours *ct = b->ct;
    if (ct->n_pts >= CONTOUR_MAX_POINTS) {
        return js_fail(j, "more than 4000000 points in all");
    }
    if (ct->n_pts == b->cap_pts) {
        size_t cap = b->cap_pts ? 2 * b->cap_pts : 1024;
        double *np = alloc_array(cap, 2 * sizeof *np, "contour points", j->e);
        if (!np) {
            return ERR_NOMEM;
        }
        if (ct->n_pts) {
            memcpy(np, ct->pts, ct->n_pts * 2 * sizeof *np);
        }
        alloc_free(ct->pts);
        ct->pts = np;
        b->cap_pts = cap;
    }
    ct->pts[2 * ct->n_pts] = x;
    ct->pts[2 * ct->n_pts + 1] = y;
    ct->n_pts++;
    return ERR_OK;
}

static int
points(Build *b, Js *j, ContourSlice *c)
{
    if (js_expect(j, '[', "\"points\" must be a list of [x, y] pairs")) {
        return ERR_FORMAT;
    }
    while (!js_peek(j, ']')) {
        double x, y;
        if (js_expect(j, '[', "expected a point [x, y]") || js_number(j, &x)
            || js_expect(j, ',', "a point is [x, y]") || js_number(j, &y)
            || js_expect(j, ']', "a point is [x, y] (two numbers)")) {
            return ERR_FORMAT;
        }
        if (c->n >= CONTOUR_MAX_ONE) {
            return js_fail(j, "more than 65536 points in one contour");
        }
        int rc = push(b, j, x, y);
        if (rc) {
            return rc;
        }
        c->n++;
        if (!js_peek(j, ',')) {
            break;
        }
        j->p++;
    }
    return js_expect(j, ']', "expected ',' or ']' after a point");
}

static int
contour(Build *b, Js *j)
{
    Contours *ct = b->ct;
    if (ct->n >= CONTOUR_MAX) {
        return js_fail(j, "more than 4096 contours");
    }
    ContourSlice *c = &ct->c[ct->n];
    bool have_slice = false, have_pts = false;
    b->off[ct->n] = ct->n_pts;
    c->n = 0;
    if (js_expect(j, '{', "a contour must be an object {\"slice\": K, \"points\": [...]}")) {
        return ERR_FORMAT;
    }
    if (js_peek(j, '}')) {
        return js_fail(j, "a contour needs \"slice\" and \"points\"");
    }
    for (;;) {
        char key[32];
        int rc;
        if (js_string(j, key, sizeof key) || js_expect(j, ':', "expected ':'")) {
            return ERR_FORMAT;
        }
        if (strcmp(key, "slice") == 0) {
            double v;
            if (js_number(j, &v)) {
                return ERR_FORMAT;
            }
            if (v != floor(v) || fabs(v) > VOL_DIM_MAX) {
                return js_fail(j, "\"slice\" must be a whole slice index");
            }
            c->slice = (int)v;
            have_slice = true;
        } else if (strcmp(key, "points") == 0) {
            if (have_pts) {
                return js_fail(j, "\"points\" given twice");
            }
            have_pts = true;
            if ((rc = points(b, j, c))) {
                return rc;
            }
        } else if (js_skip(j, 2)) {
            return ERR_FORMAT;
        }
        if (js_peek(j, ',')) {
            j->p++;
            continue;
        }
        if (js_expect(j, '}', "expected ',' or '}' in a contour")) {
            return ERR_FORMAT;
        }
        break;
    }
    if (!have_slice || !have_pts) {
        return js_fail(j, have_slice ? "a contour has no \"points\""
                                     : "a contour has no \"slice\"");
    }
    ct->n++;
    return ERR_OK;
}

static int
top(Build *b, Js *j)
{
    Contours *ct = b->ct;
    bool have = false;
    int rc;
    if ((rc = js_expect(j, '{', "the contours file must be a JSON object"))) {
        return rc;
    }
    while (!js_peek(j, '}')) {
        char key[32];
        if ((rc = js_string(j, key, sizeof key)) || (rc = js_expect(j, ':', "expected ':'"))) {
            return rc;
        }
        if (strcmp(key, "axis") == 0) {
            char ax[8];
            if ((rc = js_string(j, ax, sizeof ax))) {
                return rc;
            }
            if (strlen(ax) != 1 || !strchr("xyz", ax[0])) {
                return js_fail(j, "\"axis\" must be \"x\", \"y\" or \"z\"");
            }
            ct->axis = ax[0] - 'x';
        } else if (strcmp(key, "contours") == 0) {
            if (have) {
                return js_fail(j, "\"contours\" given twice");
            }
            have = true;
            if ((rc = js_expect(j, '[', "\"contours\" must be a list"))) {
                return rc;
            }
            while (!js_peek(j, ']')) {
                if ((rc = contour(b, j))) {
                    return rc;
                }
                if (!js_peek(j, ',')) {
                    break;
                }
                j->p++;
            }
            if ((rc = js_expect(j, ']', "expected ',' or ']' after a contour"))) {
                return rc;
            }
        } else if ((rc = js_skip(j, 1))) {
            return rc;
        }
        if (!js_peek(j, ',')) {
            break;
        }
        j->p++;
    }
    if ((rc = js_expect(j, '}', "expected ',' or '}'"))) {
        return rc;
    }
    js_ws(j);
    if (j->p != j->end) {
        return js_fail(j, "text after the closing '}'");
    }
    if (!have || ct->n == 0) {
        return err_set(j->e, ERR_FORMAT, "%s: no contours (give \"contours\": [{\"slice\": K, "
                       "\"points\": [[x, y], ...]}, ...])", j->name);
    }
    return ERR_OK;
}

void
contour_free(Contours *ct)
{
    alloc_free(ct->c);
    alloc_free(ct->pts);
    memset(ct, 0, sizeof *ct);
}

int
contour_parse(Contours *ct, const char *buf, size_t len, const char *name, Err *e)
{
    memset(ct, 0, sizeof *ct);
    ct->axis = 2;
    Js j = { buf, buf, buf + len, name ? name : "contours", e };
    Build b = { ct, NULL, 0 };
    ct->c = alloc_zero(CONTOUR_MAX, sizeof *ct->c, "contours", e);
    b.off = alloc_zero(CONTOUR_MAX, sizeof *b.off, "contours", e);
    int rc = !ct->c || !b.off ? ERR_NOMEM : top(&b, &j);
    if (rc == ERR_OK) {
        for (int i = 0; i < ct->n; i++) {
            ct->c[i].xy = ct->pts + 2 * b.off[i];
        }
    } else {
        contour_free(ct);
    }
    alloc_free(b.off);
    return rc;
}

int
contour_read(Contours *ct, const char *path, Err *e)
{
    memset(ct, 0, sizeof *ct);
    char *buf;
    size_t len;
    int rc = rfile_slurp(path, CONTOUR_MAX_FILE, &buf, &len, e);
    if (rc) {
        return rc;
    }
    rc = contour_parse(ct, buf, len, path, e);
    alloc_free(buf);
    return rc;
}
