/* key.h - key names <-> key codes, without curses.
 *
 * Layer: script (libc only; no curses: the TUI maps its curses input onto
 * these codes, so menu scripts are checked without a terminal).  Constants
 * are KEYC_* (why: curses owns KEY_*, and src/ui includes both).
 *
 * A KeyCode is a base key in the low 16 bits plus modifier bits:
 *   - a printable ASCII character 0x21..0x7e is its own base ('a', 'A', '+');
 *   - KEYC_SPACE and the named keys (KEYC_ENTER ... KEYC_F12) are >= 0x100
 *     except space (0x20);
 *   - KEYC_CTRL, KEYC_ALT, KEYC_SHIFT are or-ed on.
 *
 * Names (case-sensitive, modifiers first, joined by '-'):
 *   a..z, A..Z, 0..9, punctuation as itself or by name (plus minus equal hash
 *   quote), space, enter, esc, tab, backspace, delete, insert, home, end,
 *   pgup, pgdn, up, down, left, right, f1..f12; modifiers ctrl-, alt-, shift-.
 *   Aliases: return (enter), escape (esc), del, ins, pageup, pagedown, bs.
 * Normalisation: shift-a is 'A'; ctrl-A is ctrl-a.  Refused with a reason:
 *   shift- on a digit or punctuation (type the character itself), ctrl- on a
 *   digit or punctuation (terminals send nothing distinct), ctrl-shift-LETTER
 *   (the same bytes as ctrl-LETTER), ctrl-i and ctrl-m (they are tab and
 *   enter), a modifier given twice.
 * key_to_name() writes the canonical name; key_parse(key_to_name(k)) == k for every
 * valid k.
 * Thread safety: all functions are pure.
 */
#ifndef ANAMICA_KEY_H
#define ANAMICA_KEY_H

#include <stdbool.h>
#include <stddef.h>

#include "../core/err.h"

typedef enum {
    KEYC_NONE = 0,
    KEYC_SPACE = 0x20,
    KEYC_ENTER = 0x100,
    KEYC_ESC,
    KEYC_TAB,
    KEYC_BACKSPACE,
    KEYC_DELETE,
    KEYC_INSERT,
    KEYC_HOME,
    KEYC_END,
    KEYC_PGUP,
    KEYC_PGDN,
    KEYC_UP,
    KEYC_DOWN,
    KEYC_LEFT,
    KEYC_RIGHT,
    KEYC_F1,
    KEYC_F12 = KEYC_F1 + 11,
    KEYC_BASE_END,           /* one past the last named base key */
    KEYC_BASE_MASK = 0xffff,
    KEYC_CTRL = 1 << 16,
    KEYC_ALT = 1 << 17,
    KEYC_SHIFT = 1 << 18,    /* only on named keys; shifted characters are themselves */
} KeyCode;

/* Longest canonical name ("ctrl-alt-shift-backspace" and a NUL). */
#define KEY_NAME_MAX 32

/* Parses the n bytes of s as a key name into *out.  ERR_FORMAT with a
 * one-line reason ("unknown key 'ctlr-o'", "ctrl-m is enter; write 'enter'")
 * on error; the message does not name a file (the caller adds file:line:col). */
int key_parse(const char *s, size_t n, KeyCode *out, Err *e);

/* Writes the canonical name of k into buf (at least KEY_NAME_MAX bytes is
 * always enough) and returns buf; "?" for an invalid code. */
const char *key_to_name(KeyCode k, char *buf, size_t len);

/* True for a code key_parse can produce. */
bool key_valid(KeyCode k);

#endif
