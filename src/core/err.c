#include "err.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void
err_clear(Err *e)
{
    if (e) {
        e->code = ERR_OK;
        e->msg[0] = '\0';
    }
}

int
err_set(Err *e, ErrCode code, const char *fmt, ...)
{
    if (e) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(e->msg, sizeof e->msg, fmt, ap);
        va_end(ap);
        e->code = code;
    }
    return (int)code;
}

int
err_wrap(Err *e, const char *fmt, ...)
{
    if (!e) {
        return ERR_COUNT; /* caller had no Err; any non-zero code will do */
    }
    char ctx[ERR_MSG_MAX / 2], old[ERR_MSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ctx, sizeof ctx, fmt, ap);
    va_end(ap);
    memcpy(old, e->msg, sizeof old);
    /* Truncating an overlong message is fine: its start says what failed. */
    size_t n = strlen(ctx);
    memcpy(e->msg, ctx, n);
    size_t room = sizeof e->msg - n - 1, m = strlen(old) + 2;
    if (m > room) {
        m = room;
    }
    memcpy(e->msg + n, ": ", 2 < m ? 2 : m);
    if (m > 2) {
        memcpy(e->msg + n + 2, old, m - 2);
    }
    e->msg[n + m] = '\0';
    if (e->code == ERR_OK) {
        e->code = ERR_IO;
    }
    return (int)e->code;
}

const char *
err_code_name(ErrCode code)
{
    static const char *const names[] = {
        "ok", "out of memory", "i/o error", "format error", "out of range",
        "unsupported", "cancelled", "usage error",
    };
    _Static_assert(sizeof names / sizeof names[0] == ERR_COUNT, "err names");
    return (code >= 0 && code < ERR_COUNT) ? names[code] : "unknown error";
}
