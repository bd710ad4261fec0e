/* text.c - owned printf strings and JSON string quoting (text.h). */
#include "text.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* Appends to *s; returns 0, or -1 (nothing changed) when memory runs out. */
static int
vcatf(char **s, const char *fmt, va_list ap)
{
    va_list ap2;
    va_copy(ap2, ap);
    int add = vsnprintf(NULL, 0, fmt, ap2);
    va_end(ap2);
    size_t old = *s ? strlen(*s) : 0;
    char *n = add < 0 ? NULL : realloc(*s, old + (size_t)add + 1);
    if (!n) {
        return -1;
    }
    vsnprintf(n + old, (size_t)add + 1, fmt, ap);
    *s = n;
    return 0;
}

char *
text_printf(const char *fmt, ...)
{
    char *s = NULL;
    va_list ap;
    va_start(ap, fmt);
    vcatf(&s, fmt, ap);
    va_end(ap);
    return s;
}

int
text_catf(char **s, Err *e, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int rc = vcatf(s, fmt, ap);
    va_end(ap);
    return rc ? err_set(e, ERR_NOMEM, "out of memory") : ERR_OK;
}

/* Byte c as it stands inside a JSON string (at most 6 characters). */
static const char *
json_char(unsigned char c, char buf[8])
{
    if (c == '"' || c == '\\') {
        buf[0] = '\\';
        buf[1] = (char)c;
        buf[2] = '\0';
    } else if (c < 0x20) {
        snprintf(buf, 8, "\\u%04x", c);
    } else {
        buf[0] = (char)c;
        buf[1] = '\0';
    }
    return buf;
}

void
text_json_put(FILE *fp, const char *s)
{
    char buf[8];
    fputc('"', fp);
    for (; s && *s; s++) {
        fputs(json_char((unsigned char)*s, buf), fp);
    }
    fputc('"', fp);
}

char *
text_json(const char *s)
{
    char *q = malloc((s ? strlen(s) : 0) * 6 + 3), *p = q, buf[8];
    if (!q) {
        return NULL;
    }
    *p++ = '"';
    for (; s && *s; s++) {
        p = stpcpy(p, json_char((unsigned char)*s, buf));
    }
    strcpy(p, "\"");
    return q;
}
