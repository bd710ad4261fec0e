/* Tests of key names: parsing, normalisation, refusals, round trips. */
#include <string.h>

#include "script/key.h"
#include "t.h"

static KeyCode
kp(const char *s, int *rc)
{
    KeyCode k;
    Err e;
    *rc = key_parse(s, strlen(s), &k, &e);
    return k;
}

static void
names_parse_to_codes(void)
{
    static const struct {
        const char *name;
        int code;
    } cases[] = {
        { "a", 'a' },
        { "A", 'A' },
        { "shift-a", 'A' },
        { "7", '7' },
        { "ctrl-o", KEYC_CTRL | 'o' },
        { "ctrl-O", KEYC_CTRL | 'o' },
        { "alt-x", KEYC_ALT | 'x' },
        { "alt-shift-a", KEYC_ALT | 'A' },
        { "f1", KEYC_F1 },
        { "f5", KEYC_F1 + 4 },
        { "f12", KEYC_F12 },
        { "shift-tab", KEYC_SHIFT | KEYC_TAB },
        { "esc", KEYC_ESC },
        { "escape", KEYC_ESC },
        { "enter", KEYC_ENTER },
        { "return", KEYC_ENTER },
        { "up", KEYC_UP },
        { "pgdn", KEYC_PGDN },
        { "pagedown", KEYC_PGDN },
        { "plus", '+' },
        { "+", '+' },
        { "-", '-' },
        { "minus", '-' },
        { "alt--", KEYC_ALT | '-' },
        { "hash", '#' },
        { ":", ':' },
        { "space", KEYC_SPACE },
        { "ctrl-space", KEYC_CTRL | KEYC_SPACE },
        { "ctrl-alt-delete", KEYC_CTRL | KEYC_ALT | KEYC_DELETE },
        { "shift-f5", KEYC_SHIFT | (KEYC_F1 + 4) },
        { "bs", KEYC_BACKSPACE },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int rc;
        KeyCode k = kp(cases[i].name, &rc);
        T_EQ(rc, ERR_OK);
        T_EQ(k, cases[i].code);
        if (rc || (int)k != cases[i].code) {
            T_STREQ(cases[i].name, "(the failing name)");
        }
    }
}

static void
bad_names_refused_with_reason(void)
{
    static const struct {
        const char *name;
        const char *msg;
    } cases[] = {
        { "", "empty key name" },
        { "ctrl-", "unknown key 'ctrl-'" },
        { "f13", "unknown key 'f13'" },
        { "f0", "unknown key 'f0'" },
        { "ctlr-o", "unknown key 'ctlr-o'" },
        { "foo", "unknown key 'foo'" },
        { "\xc3\xa9", "unknown key" },
        { "ctrl-5", "no distinct code for ctrl with '5'" },
        { "ctrl-i", "same as tab; write 'tab'" },
        { "alt-ctrl-m", "same as enter; write 'alt-enter'" },
        { "shift-1", "type the shifted character itself" },
        { "ctrl-shift-a", "ctrl-shift-a as ctrl-a" },
        { "ctrl-ctrl-a", "gives ctrl twice" },
        { "Enter", "unknown key 'Enter'" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        KeyCode k = (KeyCode)1;
        Err e;
        err_clear(&e);
        T_EQ(key_parse(cases[i].name, strlen(cases[i].name), &k, &e), ERR_FORMAT);
        T_CONTAINS(e.msg, cases[i].msg);
        T_EQ(k, KEYC_NONE);
    }
    /* only n bytes are read: "ctrl-ox" cut to 6 is ctrl-o */
    KeyCode k;
    Err e;
    T_EQ(key_parse("ctrl-ox", 6, &k, &e), ERR_OK);
    T_EQ(k, KEYC_CTRL | 'o');
}

static void
canonical_names(void)
{
    char b[KEY_NAME_MAX];
    T_STREQ(key_to_name(KEYC_CTRL | 'o', b, sizeof b), "ctrl-o");
    T_STREQ(key_to_name('+', b, sizeof b), "plus");
    T_STREQ(key_to_name('A', b, sizeof b), "A");
    T_STREQ(key_to_name(KEYC_ALT | 'A', b, sizeof b), "alt-A");
    T_STREQ(key_to_name(KEYC_SHIFT | KEYC_TAB, b, sizeof b), "shift-tab");
    T_STREQ(key_to_name(KEYC_F1 + 4, b, sizeof b), "f5");
    T_STREQ(key_to_name(KEYC_F12, b, sizeof b), "f12");
    T_STREQ(key_to_name(KEYC_ENTER, b, sizeof b), "enter");
    T_STREQ(key_to_name(KEYC_CTRL | KEYC_ALT | KEYC_SHIFT | KEYC_BACKSPACE, b, sizeof b),
            "ctrl-alt-shift-backspace");
    T_STREQ(key_to_name(KEYC_SPACE, b, sizeof b), "space");
    T_STREQ(key_to_name(KEYC_NONE, b, sizeof b), "?");
    T_STREQ(key_to_name(KEYC_CTRL | 'i', b, sizeof b), "?");
    T_STREQ(key_to_name(KEYC_SHIFT | 'a', b, sizeof b), "?");
    T_STREQ(key_to_name((KeyCode)0x1f, b, sizeof b), "?");
    T_CHECK(!key_valid((KeyCode)(1 << 20 | 'a')));
}

/* Every valid code: its name parses back to it; the count is the size of the
 * key set (94 characters, 14 named keys + space + 12 f-keys, modifiers). */
static void
every_code_round_trips(void)
{
    int n_valid = 0, bad = 0;
    for (int m = 0; m < 8; m++) {
        int mods = m << 16;
        for (int b = 0x20; b < KEYC_BASE_END; b++) {
            if (b >= 0x7f && b < KEYC_ENTER) {
                continue;
            }
            KeyCode k = (KeyCode)(b | mods);
            if (!key_valid(k)) {
                continue;
            }
            n_valid++;
            char name[KEY_NAME_MAX];
            key_to_name(k, name, sizeof name);
            int rc;
            KeyCode back = kp(name, &rc);
            if (rc || back != k) {
                bad++;
                T_STREQ(name, "(does not round-trip)");
            }
        }
    }
    T_EQ(bad, 0);
    /* chars: 94 plain + 94 alt + 24 ctrl + 24 ctrl-alt (a-z less i, m);
     * named keys and space: 27 bases x 8 modifier sets */
    T_EQ(n_valid, 94 + 94 + 24 + 24 + 27 * 8);
}

void t_key(void);

void
t_key(void)
{
    T_RUN(names_parse_to_codes);
    T_RUN(bad_names_refused_with_reason);
    T_RUN(canonical_names);
    T_RUN(every_code_round_trips);
}
