/* calc.h - image algebra: an expression language over named images and numbers.
 *
 * Layer: alg.  `b = a + sobel(a)`; `m = gauss(a, 2); b = clamp(a - m, 0, 500)`.
 * The grammar (EBNF), the functions and the error rules are in doc/calc.md;
 * in short: + - * / with the usual precedence (left-associative), unary
 * minus, parentheses, numbers (1, 2.5, .5, 1e-3), names of images, function
 * calls, statements separated by ';', each optionally assigning `name = `.
 * The value of the last statement is the result; calc_output_name tells its
 * name.  An image combined with a number broadcasts the number.
 *
 * Arithmetic is IEEE: a / 0 gives +-Inf (0 / 0 and NaN inputs give NaN),
 * sqrt of a negative gives NaN; NaN ("no data") propagates through every
 * operation, min, max and clamp included.  Filters (filt.h) take grey images.
 *
 * Errors are one line, "calc: column C: what was expected, found what",
 * with C the 1-based byte column in the source; ERR_USAGE for mistakes in
 * the expression, ERR_RANGE for images of different sizes.  Parsing checks syntax,
 * function names and argument counts; calc_eval first checks names, kinds
 * (image or number) and sizes of the whole program, then computes, so a
 * mistake is reported before any filter runs.  Limits: source at most
 * CALC_SRC_MAX bytes, nesting (parentheses, calls, unary minus) at most
 * CALC_DEPTH_MAX levels, names at most CALC_NAME_MAX characters: a clean
 * error, never deep recursion.
 * Evaluation keeps few temporaries: an operation writes into an operand it
 * owns (an intermediate result) rather than allocating, and frees the
 * others at once; everything is freed on error.
 * Thread safety: a CalcProg is read-only after calc_parse; several threads
 * may evaluate it at once.
 */
#ifndef ANAMICA_CALC_H
#define ANAMICA_CALC_H

#include <stdbool.h>
#include <stddef.h>

#include "../core/err.h"
#include "../core/img.h"

#define CALC_SRC_MAX 65536
#define CALC_DEPTH_MAX 256
#define CALC_NAME_MAX 63
#define CALC_INPUTS_MAX 256

typedef struct CalcProg CalcProg;

/* Parses src (NUL-terminated).  Errors: ERR_USAGE with the column. */
int calc_parse(CalcProg **out, const char *src, Err *e);
void calc_free(CalcProg *p);

/* The name assigned by the last statement, or NULL when it has none. */
const char *calc_output_name(const CalcProg *p);

/* The parse tree as an S-expression, e.g. "(= b (+ a (sobel a)))" for
 * `b = a + sobel(a)`; chains print left-nested: "(- (- a b) c)".
 * Statements are joined by "; ".  Truncated to cap - 1 characters.  For
 * tests and debugging (quadratic in the length of a chain). */
void calc_dump(const CalcProg *p, char *buf, size_t cap);

/* Evaluates with n named inputs (names[i] is imgs[i]); *out is a new image
 * with the size, spacing and position of the first image the result
 * derives from.  A result that is a number is an error (ERR_USAGE).
 * threads: passed to each filter the expression calls (filt.h: 0 = the
 * online processors); every count gives bit-identical results. */
int calc_eval(Img **out, const CalcProg *p, const char *const *names,
              const Img *const *imgs, int n, int threads, Err *e);

/* calc_parse + calc_eval + calc_free. */
int calc_run(Img **out, const char *src, const char *const *names, const Img *const *imgs,
             int n, int threads, Err *e);

/* A valid image name: [A-Za-z_][A-Za-z0-9_]*, at most CALC_NAME_MAX
 * characters, and not a function name. */
bool calc_name_ok(const char *s);
bool calc_is_function(const char *s);

/* The function list for help texts: "sobel(a), sobelx(a), ...". */
const char *calc_function_list(void);

#endif
