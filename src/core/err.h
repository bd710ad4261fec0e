/* err.h - error codes and the caller-owned error record.
 *
 * Layer: core (libc only).  Every fallible function in anamica returns an
 * int (0 = ERR_OK) and fills an Err that the caller owns; nothing in the
 * core prints.  Err may be NULL: the message is then dropped.  Messages are
 * one line, lower case, name the file, and say what is wrong.
 * Thread safety: an Err belongs to one call chain; never share one between
 * threads (each job has its own).
 */
#ifndef ANAMICA_ERR_H
#define ANAMICA_ERR_H

typedef enum {
    ERR_OK = 0,
    ERR_NOMEM,       /* allocation failed or would exceed the memory limit */
    ERR_IO,          /* open/read/write/rename failed */
    ERR_FORMAT,      /* the file is malformed or truncated */
    ERR_RANGE,       /* an argument or header value is out of range */
    ERR_UNSUPPORTED, /* valid input that anamica does not handle */
    ERR_CANCELLED,   /* the job was cancelled */
    ERR_USAGE,       /* bad command-line usage */
    ERR_COUNT
} ErrCode;

#define ERR_MSG_MAX 512

typedef struct Err {
    ErrCode code;
    char msg[ERR_MSG_MAX];
} Err;

/* Clears e (code ERR_OK, empty message).  e may be NULL. */
void err_clear(Err *e);

/* Sets code and a printf-style message; returns code, so that
 * `return err_set(e, ERR_FORMAT, "%s: ...", path);` keeps failures to one line. */
int err_set(Err *e, ErrCode code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Prefixes context ("ctx: old message") and keeps the code; returns it. */
int err_wrap(Err *e, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Short name of a code, e.g. "format error". */
const char *err_code_name(ErrCode code);

#endif
