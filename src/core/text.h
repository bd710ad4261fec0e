/* text.h - owned strings built with printf, and JSON string quoting.
 *
 * Layer: core (libc only).  The operations build their --json members and
 * texts with these, so every result string is made (and escaped) one way. */
#ifndef ANAMICA_TEXT_H
#define ANAMICA_TEXT_H

#include <stdio.h>

#include "err.h"

/* A new string (free()) made by printf; NULL when memory runs out. */
char *text_printf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* Appends printf text to the owned string *s (NULL at first); ERR_NOMEM
 * (*s unchanged) when memory runs out. */
int text_catf(char **s, Err *e, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* s as a JSON string: quoted, with quotes, backslashes and control bytes
 * escaped; NULL writes "". */
void text_json_put(FILE *fp, const char *s);
/* The same as a new string (free()); NULL when memory runs out. */
char *text_json(const char *s);

#endif
