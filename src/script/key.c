/* key.c - the key-name table and its parser. */
#include "key.h"

#include <stdio.h>
#include <string.h>

typedef struct KeyName {
    const char *name;
    int base;
} KeyName;

/* Canonical names first: key_to_name() takes the first entry of a base. */
static const KeyName key_names[] = {
    { "space", KEYC_SPACE },
    { "enter", KEYC_ENTER },
    { "esc", KEYC_ESC },
    { "tab", KEYC_TAB },
    { "backspace", KEYC_BACKSPACE },
    { "delete", KEYC_DELETE },
    { "insert", KEYC_INSERT },
    { "home", KEYC_HOME },
    { "end", KEYC_END },
    { "pgup", KEYC_PGUP },
    { "pgdn", KEYC_PGDN },
    { "up", KEYC_UP },
    { "down", KEYC_DOWN },
    { "left", KEYC_LEFT },
    { "right", KEYC_RIGHT },
    /* punctuation that reads badly or clashes with the script syntax */
    { "plus", '+' },
    { "minus", '-' },
    { "equal", '=' },
    { "hash", '#' },
    { "quote", '"' },
    /* aliases */
    { "return", KEYC_ENTER },
    { "escape", KEYC_ESC },
    { "del", KEYC_DELETE },
    { "ins", KEYC_INSERT },
    { "pageup", KEYC_PGUP },
    { "pagedown", KEYC_PGDN },
    { "bs", KEYC_BACKSPACE },
};

#define KEY_N_NAMES ((int)(sizeof key_names / sizeof key_names[0]))

static bool
key_is_letter(int c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

/* The base of a name without modifiers, or -1. */
static int
key_base(const char *s, size_t n)
{
    if (n == 1 && s[0] > 0x20 && s[0] < 0x7f) {
        return s[0];
    }
    if (n >= 2 && n <= 3 && s[0] == 'f' && s[1] >= '1' && s[1] <= '9') {
        int k = s[1] - '0';
        if (n == 3) {
            if (s[2] < '0' || s[2] > '9') {
                return -1;
            }
            k = k * 10 + (s[2] - '0');
        }
        return k >= 1 && k <= 12 ? KEYC_F1 + k - 1 : -1;
    }
    for (int i = 0; i < KEY_N_NAMES; i++) {
        if (strlen(key_names[i].name) == n && memcmp(key_names[i].name, s, n) == 0) {
            return key_names[i].base;
        }
    }
    return -1;
}

int
key_parse(const char *s, size_t n, KeyCode *out, Err *e)
{
    static const struct {
        const char *pre;
        int bit;
    } mods[] = { { "ctrl-", KEYC_CTRL }, { "alt-", KEYC_ALT }, { "shift-", KEYC_SHIFT } };
    *out = KEYC_NONE;
    int show = n > 40 ? 40 : (int)n;
    const char *p = s;
    size_t left = n;
    int m = 0;
    for (;;) {
        bool found = false;
        for (int i = 0; i < 3; i++) {
            size_t pl = strlen(mods[i].pre);
            /* why left > pl: "-" alone and "ctrl--" keep their last '-' as the base */
            if (left > pl && memcmp(p, mods[i].pre, pl) == 0) {
                if (m & mods[i].bit) {
                    return err_set(e, ERR_FORMAT, "key '%.*s' gives %.*s twice", show, s,
                                   (int)pl - 1, mods[i].pre);
                }
                m |= mods[i].bit;
                p += pl;
                left -= pl;
                found = true;
                break;
            }
        }
        if (!found) {
            break;
        }
    }
    if (left == 0) {
        return err_set(e, ERR_FORMAT, "empty key name");
    }
    int b = key_base(p, left);
    if (b < 0) {
        return err_set(e, ERR_FORMAT, "unknown key '%.*s'", show, s);
    }
    bool ch = b < 0x100 && b != KEYC_SPACE;
    if ((m & KEYC_SHIFT) && ch) {
        if (!key_is_letter(b)) {
            return err_set(e, ERR_FORMAT, "key '%.*s': shift- works on letters and named "
                           "keys; type the shifted character itself", show, s);
        }
        if (m & KEYC_CTRL) {
            return err_set(e, ERR_FORMAT, "key '%.*s': terminals send ctrl-shift-%c as "
                           "ctrl-%c", show, s, b | 0x20, b | 0x20);
        }
        b &= ~0x20;   /* shift-a is A */
        m &= ~KEYC_SHIFT;
    }
    if ((m & KEYC_CTRL) && ch) {
        if (!key_is_letter(b)) {
            return err_set(e, ERR_FORMAT, "key '%.*s': terminals send no distinct code for "
                           "ctrl with '%c'", show, s, b);
        }
        b |= 0x20;    /* ctrl-A is ctrl-a */
        if (b == 'i' || b == 'm') {
            return err_set(e, ERR_FORMAT, "key '%.*s' is the same as %s; write '%s%s'", show,
                           s, b == 'i' ? "tab" : "enter", (m & KEYC_ALT) ? "alt-" : "",
                           b == 'i' ? "tab" : "enter");
        }
    }
    *out = (KeyCode)(b | m);
    return ERR_OK;
}

bool
key_valid(KeyCode k)
{
    int b = (int)(k & KEYC_BASE_MASK);
    int m = (int)k & ~KEYC_BASE_MASK;
    if (m & ~(KEYC_CTRL | KEYC_ALT | KEYC_SHIFT)) {
        return false;
    }
    if (b == KEYC_SPACE || (b >= KEYC_ENTER && b < KEYC_BASE_END)) {
        return true;
    }
    if (b <= 0x20 || b >= 0x7f || (m & KEYC_SHIFT)) {
        return false;
    }
    if (m & KEYC_CTRL) {
        return b >= 'a' && b <= 'z' && b != 'i' && b != 'm';
    }
    return true;
}

const char *
key_to_name(KeyCode k, char *buf, size_t len)
{
    if (!key_valid(k)) {
        snprintf(buf, len, "?");
        return buf;
    }
    int b = (int)(k & KEYC_BASE_MASK);
    const char *base = NULL;
    char one[2] = { (char)b, 0 };
    char fk[4];
    for (int i = 0; i < KEY_N_NAMES && !base; i++) {
        if (key_names[i].base == b) {
            base = key_names[i].name;
        }
    }
    if (!base && b >= KEYC_F1 && b <= KEYC_F12) {
        snprintf(fk, sizeof fk, "f%d", b - KEYC_F1 + 1);
        base = fk;
    }
    if (!base) {
        base = one;
    }
    snprintf(buf, len, "%s%s%s%s", (k & KEYC_CTRL) ? "ctrl-" : "", (k & KEYC_ALT) ? "alt-" : "",
             (k & KEYC_SHIFT) ? "shift-" : "", base);
    return buf;
}
