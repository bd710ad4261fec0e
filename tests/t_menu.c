/* Tests of the menu script: structure, every error with line and column,
 * caps, forms filled from the operation table, includes, round trips of the
 * shipped scripts, the user-override lookup. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "core/alloc.h"
#include "io/rfile.h"
#include "script/menu.h"
#include "script/optable.h"
#include "t.h"

/* A small operation table, as the TUI's real one but independent of it. */
static const MenuOpField tf_open[] = {
    { .name = "file", .kind = MENU_FIELD_FILE, .help = "the scan" },
};
static const MenuOpField tf_filter[] = {
    { .name = "op", .kind = MENU_FIELD_CHOICE, .choices = "gaussian|sobel|lowpass",
      .def = "gaussian", .help = "filter" },
    { .name = "sigma", .kind = MENU_FIELD_NUMBER, .min = 0.1, .max = 50, .def = "1.50",
      .step = 0.1, .help = "width" },
    { .name = "size", .kind = MENU_FIELD_NUMBER, .min = 3, .max = 99, .integer = true,
      .def = "3", .help = "box size" },
    { .name = "amount", .kind = MENU_FIELD_NUMBER, .min = 0, .max = 30, .def = "1",
      .help = "how much" },   /* no step: a round one near a tenth of the range */
};
static const MenuOpField tf_probe[] = {
    { .name = "at", .kind = MENU_FIELD_POINT, .help = "where" },
};
static const MenuOpField tf_hist[] = {
    { .name = "region", .kind = MENU_FIELD_ROI, .help = "the region" },
    { .name = "bins", .kind = MENU_FIELD_NUMBER, .min = 2, .max = 4096, .integer = true,
      .def = "64", .help = "bins" },
};
static const MenuOpField tf_calc[] = {
    { .name = "expr", .kind = MENU_FIELD_TEXT, .def = "b = a", .help = "expression" },
};
static const MenuOp tops[] = {
    { "open", "open", tf_open, 1 },
    { "quit", "quit", NULL, 0 },
    { "filter", "filter", tf_filter, 4 },
    { "probe", "probe", tf_probe, 1 },
    { "hist", "hist", tf_hist, 2 },
    { "calc", "calc", tf_calc, 1 },
    { "jobs", "jobs", NULL, 0 },
};
#define N_TOPS ((int)(sizeof tops / sizeof tops[0]))

static const char good[] =
    "anamica-menu 1\n"
    "# a comment\n"
    "form smooth filter \"Smoothing\"\n"
    "  field sigma \"Sigma\"\n"
    "  field op \"Filter\"   # a comment\n"
    "  field amount \"How \\\"much\\\"\"\n"
    "form where probe \"Probe\"\n"
    "  field at \"Point\"\n"
    "\n"
    "menu f \"File\"\n"
    "  item o \"Open...\" open key ctrl-o\n"
    "  sep\n"
    "  item q \"Quit\" quit key f10   # trailing comment\n"
    "menu i \"Image\"\n"
    "  menu f \"Filter\"\n"
    "    menu s \"Smooth\"\n"
    "      item g \"Gaussian\" filter form smooth\n"
    "      item b \"Box\" filter op=lowpass size=5\n"
    "    item e \"Sobel\" filter op=sobel\n"
    "  item c \"Calc\" calc expr=\"b = a * 2\"\n"
    "  item h \"Histogram\" hist region=1,2,30,40 bins=128\n"
    "bind image p probe form where\n"
    "bind image plus filter op=gaussian sigma=1e-1\n"
    "bind joblist x jobs\n";

static Menu *
parse_ok(const char *text, const MenuOp *ops, int n_ops)
{
    Menu *m = NULL;
    MenuErrors errs;
    memset(&errs, 0, sizeof errs);
    Err e;
    err_clear(&e);
    int rc = menu_parse(&m, text, strlen(text), "t.menu", ops, n_ops, &errs, &e);
    T_EQ(rc, ERR_OK);
    for (int i = 0; i < errs.n; i++) {
        T_STREQ(errs.v[i].text, "(no error expected)");
    }
    menu_errors_free(&errs);
    return m;
}

static void
good_script_structure(void)
{
    Menu *m = parse_ok(good, tops, N_TOPS);
    T_CHECK(m != NULL);
    if (!m) {
        return;
    }
    T_EQ(m->n_entries, 12);
    T_EQ(m->n_forms, 2);
    T_EQ(m->n_binds, 3);
    const MenuEntry *en = m->entries;
    /* the bar: File (0) and Image (4) */
    T_EQ(en[0].kind, MENU_SUB);
    T_STREQ(en[0].label, "File");
    T_EQ(en[0].key, 'f');
    T_EQ(en[0].parent, -1);
    T_EQ(en[0].next, 4);
    T_EQ(en[0].first_child, 1);
    T_EQ(en[1].accel, KEYC_CTRL | 'o');
    T_EQ(en[1].op, 0);
    T_EQ(en[1].next, 2);
    T_EQ(en[2].kind, MENU_SEP);
    T_EQ(en[3].accel, KEYC_F1 + 9);
    T_EQ(en[3].next, -1);
    T_EQ(en[4].next, -1);
    /* three levels: Image > Filter > Smooth */
    T_EQ(en[6].depth, 3);
    T_STREQ(en[6].label, "Smooth");
    T_EQ(en[6].parent, 5);
    T_EQ(en[7].depth, 4);   /* items of a level-3 menu */
    T_EQ(en[7].form, 0);
    T_EQ(en[7].n_args, 0);
    T_EQ(en[8].n_args, 2);
    T_STREQ(en[8].args[0].name, "op");
    T_STREQ(en[8].args[0].value, "lowpass");
    T_STREQ(en[8].args[1].value, "5");
    T_EQ(en[9].parent, 5);
    T_EQ(en[6].next, 9);
    T_STREQ(en[10].args[0].value, "b = a * 2");
    T_STREQ(en[11].args[0].value, "1,2,30,40");
    /* forms: the script's order and labels; kind, range, step, default (in
     * canonical form), choices and help from the op table */
    T_EQ(m->forms[0].n_fields, 3);
    const MenuField *fd = &m->forms[0].fields[0];
    T_EQ(fd->kind, MENU_FIELD_NUMBER);
    T_STREQ(fd->name, "sigma");
    T_STREQ(fd->label, "Sigma");
    T_NEAR(fd->min, 0.1, 0);
    T_NEAR(fd->max, 50, 0);
    T_NEAR(fd->step, 0.1, 0);
    T_STREQ(fd->def, "1.5");
    T_STREQ(fd->help, "width");
    fd = &m->forms[0].fields[1];
    T_EQ(fd->kind, MENU_FIELD_CHOICE);
    T_EQ(fd->n_choices, 3);
    T_CHECK(fd->n_choices == 3 && strcmp(fd->choices[0], "gaussian") == 0 &&
            strcmp(fd->choices[2], "lowpass") == 0);
    T_STREQ(fd->def, "gaussian");
    T_NEAR(fd->min + fd->max + fd->step, 0, 0);
    fd = &m->forms[0].fields[2];
    T_STREQ(fd->label, "How \"much\"");
    T_NEAR(fd->step, 2, 0);   /* 30 / 10 = 3, rounded down to 2 */
    T_STREQ(m->forms[1].fields[0].help, "where");
    T_EQ(m->forms[1].fields[0].kind, MENU_FIELD_POINT);
    T_CHECK(m->forms[1].fields[0].def == NULL);
    /* bindings */
    T_EQ(m->binds[0].ctx, MENU_CTX_IMAGE);
    T_EQ(m->binds[0].key, 'p');
    T_EQ(m->binds[0].form, 1);
    T_EQ(m->binds[1].key, '+');
    T_STREQ(m->binds[1].args[1].value, "0.1");
    T_EQ(m->binds[2].ctx, MENU_CTX_JOBLIST);
    menu_free(m);
}

typedef struct WantErr {
    int line, col;
    const char *msg;
} WantErr;

typedef struct BadCase {
    const char *text;
    int n;               /* errors in all */
    WantErr want[4];     /* the first ones, in order */
} BadCase;

#define H "anamica-menu 1\n"
#define F "menu f \"File\"\n  item q \"Quit\" quit\n"

static const BadCase bad_cases[] = {
    /* 1 header */
    { "menu f \"File\"\n  item q \"Quit\" quit\n", 1,
      { { 1, 1, "must start with 'anamica-menu 1'" } } },
    { "anamica-menu 2\n" F, 1, { { 1, 14, "version 2 is newer" } } },
    { "anamica-menu x\n" F, 1, { { 1, 14, "not a whole number" } } },
    { H F "anamica-menu 1\n", 1, { { 4, 1, "must be the first line" } } },
    /* 5 unknown names, with suggestions */
    { H "menu f \"File\"\n  item q \"Quit\" quitt\n", 1,
      { { 3, 17, "unknown operation 'quitt' (did you mean 'quit'?)" } } },
    { H F "bind imge x quit\n", 1, { { 4, 6, "unknown context 'imge' (did you mean 'image'?)" } } },
    { H F "bind image ctlr-x quit\n", 1, { { 4, 12, "unknown key 'ctlr-x'" } } },
    { H F "itme x \"X\" quit\n", 1,
      { { 4, 1, "unknown statement 'itme' (did you mean 'item'?)" } } },
    { H "menu f \"File\"\n  item g \"G\" filter sigam=2\n", 1,
      { { 3, 21, "has no field 'sigam' (did you mean 'sigma'?)" } } },
    /* 10 values */
    { H "menu f \"File\"\n  item g \"G\" filter sigma=99 size=4.5 op=blur\n", 3,
      { { 3, 27, "99 is outside 0.1..50" }, { 3, 35, "whole numbers, not 4.5" },
        { 3, 42, "'blur' is not a choice" } } },
    { H "menu f \"File\"\n  item p \"P\" probe at=1\n", 1, { { 3, 23, "takes x,y, not '1'" } } },
    /* 12 layout */
    { H "menu f \"File\"\n\titem q \"Quit\" quit\n", 1, { { 3, 1, "tab in indentation" } } },
    { H "menu f \"File\"\n   item q \"Quit\" quit\n  item r \"R\" quit\n", 1,
      { { 3, 4, "indented by 3 spaces" } } },
    { H "item q \"Quit\" quit\n" F, 1, { { 2, 1, "'item' outside a menu" } } },
    { H "menu a \"A\"\n  menu b \"B\"\n    menu c \"C\"\n      menu d \"D\"\n"
        "        item q \"Q\" quit\n", 1,
      { { 5, 7, "at most 3 levels deep; this one would be level 4" } } },
    { H "menu f \"File\"\n    item q \"Quit\" quit\n", 2,
      { { 2, 1, "menu 'File' is empty" }, { 3, 5, "no menu is open at level 2" } } },
    /* 17 duplicates */
    { H "menu f \"File\"\n  item q \"Quit\" quit\n  item q \"Again\" jobs\n", 1,
      { { 4, 8, "hot key 'q' is already used in this menu on line 3" } } },
    { H "menu f \"File\"\n  item q \"Quit\" quit key ctrl-q\n  item j \"Jobs\" jobs\n"
        "bind global ctrl-q jobs\n", 1,
      { { 5, 13, "key 'ctrl-q' is already bound in context global on line 3" } } },
    { H F "bind image x quit\nbind image x jobs\nbind surface x jobs\n", 1,
      { { 5, 12, "already bound in context image on line 4" } } },
    /* 20 strings and tokens */
    { H "menu f \"File\n  item q \"Quit\" quit\n", 1, { { 2, 8, "string is not closed" } } },
    { H "menu f \"Fi\\le\"\n  item q \"Quit\" quit\n", 1, { { 2, 11, "unknown escape '\\l'" } } },
    { H "menu f \"File\"x\n  item q \"Quit\" quit\n", 1,
      { { 2, 14, "expected a space after the string" } } },
    { H "menu f File\n  item q \"Quit\" quit\n", 1,
      { { 2, 8, "a quoted label expected, found a word" } } },
    { H "menu f\n  item q \"Quit\" quit\n", 1,
      { { 2, 7, "a quoted label expected at the end of the line" } } },
    /* 25 forms: a field line names a field and a label, nothing more */
    { H "form s filter \"S\"\n  field sigma \"S\" min=0 max=5 step=9\n" F, 3,
      { { 3, 19, "'min=' cannot be set here: ranges and defaults come from the operation "
                 "table" }, { 3, 25, "'max=' cannot" }, { 3, 31, "'step=' cannot" } } },
    { H "form s filter \"S\"\n  choice op \"S\"\n" F, 1,
      { { 3, 3, "'choice' field lines are gone: write 'field NAME \"LABEL\"'" } } },
    { H "form s filter \"S\"\n  field op \"Op\" values=sobel default=sobel help=\"x\"\n" F,
      3, { { 3, 17, "'values=' cannot be set here" }, { 3, 30, "'default=' cannot" },
           { 3, 44, "'help=' cannot" } } },
    { H "form s filter \"S\"\n  field sigma \"S\" colour=red wide\n" F, 2,
      { { 3, 19, "unexpected name=value 'colour' after the field's label" },
        { 3, 30, "unexpected a word 'wide'" } } },
    { H "form s filter \"S\"\n  field sigma \"S\"\n" "menu f \"File\"\n"
        "  item g \"G\" filter sigma=2 form s\n  item h \"H\" quit form s\n"
        "  item k \"K\" filter form nosuch\n", 3,
      { { 5, 34, "field 'sigma' is both preset here and in form 's' (line 3)" },
        { 6, 24, "form 's' is for 'filter', not 'quit'" }, { 7, 26, "no form named 'nosuch'" } } },
    { H "  field sigma \"S\"\n" F, 1, { { 2, 3, "'field' outside a form" } } },
    { H "form s filter \"S\"\n" F, 1, { { 2, 1, "form 's' has no fields" } } },
    { H "form s filter \"S\"\n  field sigam \"S\"\n  field size \"A\"\n  field size \"B\"\n"
        "  field op S\n" F, 3,
      { { 3, 9, "operation 'filter' has no field 'sigam' (did you mean 'sigma'?)" },
        { 5, 9, "field 'size' is already in this form on line 4" },
        { 6, 12, "a quoted label expected, found a word" } } },
    { H "include\n" F "include a b\n  include x\n", 3,
      { { 2, 8, "a script's file name after 'include' expected at the end of the line" },
        { 5, 11, "unexpected 'b' after the file name" },
        { 6, 1, "'include' lines are not indented" } } },
    /* several errors in one script, all reported, in line order */
    { H "menu f \"File\"\n  item o \"Open\" opne\n  item o \"Again\" quit\n"
        "bind image ctrl-m quit\nbind nowhere x quit\n", 4,
      { { 3, 17, "unknown operation 'opne'" }, { 4, 8, "hot key 'o' is already used" },
        { 5, 12, "same as enter" }, { 6, 6, "unknown context 'nowhere'" } } },
    { H, 1, { { 1, 0, "defines no menu" } } },
    { "", 1, { { 1, 1, "empty script" } } },
    { H "menu f \"File\"\n  item q \"Quit\" quit \x01\n", 1,
      { { 3, 22, "control character 0x01" } } },
};

static void
malformed_scripts_report_line_and_column(void)
{
    int n_cases = (int)(sizeof bad_cases / sizeof bad_cases[0]);
    for (int c = 0; c < n_cases; c++) {
        const BadCase *bc = &bad_cases[c];
        Menu *m = (Menu *)1;
        MenuErrors errs;
        memset(&errs, 0, sizeof errs);
        Err e;
        char where[32];
        snprintf(where, sizeof where, "case %d", c + 1);
        int rc = menu_parse(&m, bc->text, strlen(bc->text), "bad.menu", tops, N_TOPS, &errs,
                            &e);
        T_EQ(rc, ERR_FORMAT);
        T_CHECK(m == NULL);
        T_EQ(errs.n, bc->n);
        bool ok = errs.n == bc->n;
        for (int i = 0; i < 4 && bc->want[i].msg; i++) {
            if (i >= errs.n) {
                ok = false;
                break;
            }
            T_EQ(errs.v[i].line, bc->want[i].line);
            T_EQ(errs.v[i].col, bc->want[i].col);
            T_CONTAINS(errs.v[i].text, bc->want[i].msg);
            ok = ok && errs.v[i].line == bc->want[i].line && errs.v[i].col == bc->want[i].col &&
                 strstr(errs.v[i].text, bc->want[i].msg);
            char pre[64];
            if (bc->want[i].col > 0) {
                snprintf(pre, sizeof pre, "bad.menu:%d:%d: ", bc->want[i].line,
                         bc->want[i].col);
                T_CHECK(strncmp(errs.v[i].text, pre, strlen(pre)) == 0);
            }
        }
        if (!ok) {
            for (int i = 0; i < errs.n; i++) {
                printf("  %s: got %s\n", where, errs.v[i].text);
            }
        }
        T_CONTAINS(e.msg, errs.n ? errs.v[0].text : "?");
        menu_errors_free(&errs);
    }
}

static void
error_cap_long_lines_and_size(void)
{
    /* 300 bad lines: 100 errors and the note, no more */
    size_t cap = 300 * 32 + 64;
    char *text = malloc(cap);
    size_t n = (size_t)snprintf(text, cap, H F);
    for (int i = 0; i < 300; i++) {
        n += (size_t)snprintf(text + n, cap - n, "bind image x%d quit\n", i);
    }
    Menu *m;
    MenuErrors errs;
    memset(&errs, 0, sizeof errs);
    Err e;
    T_EQ(menu_parse(&m, text, n, "cap.menu", tops, N_TOPS, &errs, &e), ERR_FORMAT);
    T_EQ(errs.n, MENU_MAX_ERRORS + 1);
    T_CHECK(errs.truncated);
    T_CONTAINS(errs.v[errs.n - 1].text, "too many errors (100)");
    T_EQ(errs.v[0].line, 4);
    T_EQ(errs.v[99].line, 103);
    T_CONTAINS(e.msg, "(100 errors in all)");
    menu_errors_free(&errs);
    free(text);

    /* an absurdly long line is refused and the rest still checked */
    size_t ll = 5000;
    text = malloc(ll + 200);
    n = (size_t)snprintf(text, ll + 200, H "# ");
    memset(text + n, 'x', ll);
    n += ll;
    n += (size_t)snprintf(text + n, 200, "\n" F "bind image q quitt\n");
    T_EQ(menu_parse(&m, text, n, "long.menu", tops, N_TOPS, &errs, &e), ERR_FORMAT);
    T_EQ(errs.n, 2);
    T_CONTAINS(errs.v[0].text, "long.menu:2:1025: line is 5002 bytes long; the limit is 1024");
    T_CONTAINS(errs.v[1].text, "long.menu:5:14: unknown operation 'quitt'");
    menu_errors_free(&errs);
    free(text);

    /* a huge script is refused before it is read */
    T_EQ(menu_parse(&m, "", (size_t)MENU_MAX_BYTES + 1, "huge.menu", tops, N_TOPS, &errs, &e),
         ERR_FORMAT);
    T_EQ(errs.n, 1);
    T_CONTAINS(errs.v[0].text, "huge.menu: script is 1048577 bytes; the limit is 1048576");
    menu_errors_free(&errs);
    const char *big = t_tmp("menu_big.menu");
    FILE *fp = fopen(big, "wb");
    T_CHECK(fp != NULL);
    if (fp) {
        T_EQ(fseek(fp, MENU_MAX_BYTES + 10, SEEK_SET), 0);
        fputc('\n', fp);
        fclose(fp);
        T_EQ(menu_load(&m, big, tops, N_TOPS, &errs, &e), ERR_FORMAT);
        T_EQ(errs.n, 1);
        T_CONTAINS(errs.v[0].text, "the limit is 1048576");
        menu_errors_free(&errs);
    }
    /* NULL errs: still every error counted in e */
    const char *two = H "menu f \"F\"\n  item a \"A\" nope\n  item b \"B\" nope2\n";
    T_EQ(menu_parse(&m, two, strlen(two), "x.menu", tops, N_TOPS, NULL, &e), ERR_FORMAT);
    T_CONTAINS(e.msg, "x.menu:3:14: unknown operation 'nope'");
    T_CONTAINS(e.msg, "(2 errors in all)");
    T_EQ(menu_load(&m, t_tmp("menu_absent.menu"), tops, N_TOPS, NULL, &e), ERR_IO);
}

/* Writes text to t_tmp(name) and gives the path (a static buffer per slot). */
static const char *
put(int slot, const char *name, const char *text)
{
    static char paths[8][1024];
    snprintf(paths[slot], sizeof paths[slot], "%s", t_tmp(name));
    t_write_file(paths[slot], text, strlen(text));
    return paths[slot];
}

/* Loads path; returns the errors (caller frees) and the Menu in *m. */
static int
load(const char *path, Menu **m, MenuErrors *errs)
{
    memset(errs, 0, sizeof *errs);
    Err e;
    err_clear(&e);
    return menu_load(m, path, tops, N_TOPS, errs, &e);
}

static void
includes_read_scripts_next_to_the_includer(void)
{
    /* a forms-only script is a valid one, to be included */
    put(0, "inc_forms.menu", H "form smooth filter \"Smoothing\"\n  field sigma \"Sigma\"\n"
        "menu x \"Extra\"\n  item q \"Quit\" quit key ctrl-q\n");
    const char *main_path = put(1, "inc_main.menu", H "include inc_forms.menu\n"
                                "menu f \"File\"\n  item g \"Gauss\" filter form smooth\n"
                                "bind image g filter form smooth\n");
    Menu *m = NULL;
    MenuErrors errs;
    T_EQ(load(main_path, &m, &errs), ERR_OK);
    for (int i = 0; i < errs.n; i++) {
        T_STREQ(errs.v[i].text, "(no error expected)");
    }
    menu_errors_free(&errs);
    T_CHECK(m != NULL);
    if (m) {
        T_EQ(m->n_forms, 1);
        T_EQ(m->n_entries, 4);                 /* Extra, Quit, File, Gauss: in reading order */
        T_STREQ(m->entries[0].label, "Extra");
        T_EQ(m->entries[3].form, 0);
        T_EQ(m->binds[0].form, 0);
        T_NEAR(m->forms[0].fields[0].max, 50, 0);
        /* the dump expands the include: it parses alone, to the same menu */
        size_t len;
        Err e;
        char *d = menu_dump(m, &len, &e);
        T_CHECK(d && strstr(d, "include") == NULL);
        Menu *b = NULL;
        T_EQ(menu_parse(&b, d, len, NULL, tops, N_TOPS, NULL, &e), ERR_OK);
        T_CHECK(b && menu_equal(m, b));
        menu_free(b);
        free(d);
    }
    menu_free(m);

    /* errors in the included script name it and its lines; a key bound in
     * both says where the first one is */
    put(0, "inc_bad.menu", H "form s filter \"S\"\n  field sigma \"S\" max=3\n"
        "bind image x quit\n");
    main_path = put(1, "inc_main2.menu", H "include inc_bad.menu\n" F "bind image x jobs\n"
                    "include inc_nothere.menu\n");
    T_EQ(load(main_path, &m, &errs), ERR_FORMAT);
    T_EQ(errs.n, 3);
    if (errs.n == 3) {
        char want[1200];
        T_CONTAINS(errs.v[0].text, "key 'x' is already bound in context image on line 4 of ");
        T_CONTAINS(errs.v[0].text, "inc_bad.menu");
        snprintf(want, sizeof want, "%s:5:12: ", main_path);
        T_CHECK(strncmp(errs.v[0].text, want, strlen(want)) == 0);
        T_CONTAINS(errs.v[1].text, "inc_nothere.menu': no such file");
        T_EQ(errs.v[2].file, 1);
        snprintf(want, sizeof want, "%s:3:19: 'max=' cannot be set here", t_tmp("inc_bad.menu"));
        T_CONTAINS(errs.v[2].text, want);
    }
    menu_errors_free(&errs);

    /* cycles: a script that includes itself, directly or through another */
    const char *self = put(0, "inc_self.menu", H "include inc_self.menu\n" F);
    T_EQ(load(self, &m, &errs), ERR_FORMAT);
    T_EQ(errs.n, 1);
    T_CONTAINS(errs.n ? errs.v[0].text : "", ":2:9: 'inc_self.menu' includes itself (it is "
               "this script)");
    menu_errors_free(&errs);
    put(0, "inc_a.menu", H "include inc_b.menu\n" F);
    put(1, "inc_b.menu", H "include inc_a.menu\n");
    T_EQ(load(t_tmp("inc_a.menu"), &m, &errs), ERR_FORMAT);
    T_EQ(errs.n, 1);
    T_CONTAINS(errs.n ? errs.v[0].text : "", "inc_b.menu:2:9: 'inc_a.menu' includes itself "
               "(it is being read already)");
    menu_errors_free(&errs);

    /* the depth limit: d0 includes d1 ... d5; d5 is one level too deep */
    for (int i = 0; i <= MENU_MAX_INCLUDE + 1; i++) {
        char name[32], text[128];
        snprintf(name, sizeof name, "inc_d%d.menu", i);
        snprintf(text, sizeof text, H "include inc_d%d.menu\n%s", i + 1, i == 0 ? F : "");
        put(0, name, text);
    }
    T_EQ(load(t_tmp("inc_d0.menu"), &m, &errs), ERR_FORMAT);
    T_EQ(errs.n, 1);
    T_CONTAINS(errs.n ? errs.v[0].text : "", "inc_d4.menu:2:9: includes nest at most 4 deep; "
               "'inc_d5.menu' would be level 5");
    menu_errors_free(&errs);

    /* without a file name there is nothing to include next to */
    const char *t = H "include x.menu\n" F;
    Err e;
    T_EQ(menu_parse(&m, t, strlen(t), NULL, tops, N_TOPS, &errs, &e), ERR_FORMAT);
    T_CONTAINS(errs.n ? errs.v[0].text : "", "(menu):2:9: 'include' needs the script's own "
               "file name");
    menu_errors_free(&errs);
}

static void
crlf_and_comments_accepted(void)
{
    const char *t = "# top comment\r\nanamica-menu 1\r\n\r\nmenu f \"File\" # c\r\n"
                    "  # indented comment\r\n  item q \"Quit\" quit\r\n";
    Menu *m = parse_ok(t, tops, N_TOPS);
    T_CHECK(m && m->n_entries == 2 && strcmp(m->entries[1].label, "Quit") == 0);
    menu_free(m);
}

/* parse -> dump -> parse is the same structure; dumping again, the same bytes. */
static void
round_trip(const char *text, size_t len, const MenuOp *ops, int n_ops, const char *what)
{
    Menu *a = NULL, *b = NULL, *c = NULL;
    MenuErrors errs;
    memset(&errs, 0, sizeof errs);
    Err e;
    T_EQ(menu_parse(&a, text, len, what, ops, n_ops, &errs, &e), ERR_OK);
    for (int i = 0; i < errs.n; i++) {
        T_STREQ(errs.v[i].text, "(no error expected)");
    }
    menu_errors_free(&errs);
    if (!a) {
        return;
    }
    size_t l1, l2;
    char *d1 = menu_dump(a, &l1, &e);
    T_CHECK(d1 != NULL);
    T_EQ(menu_parse(&b, d1, l1, "dump1", ops, n_ops, &errs, &e), ERR_OK);
    for (int i = 0; i < errs.n; i++) {
        T_STREQ(errs.v[i].text, "(dump must parse)");
    }
    menu_errors_free(&errs);
    if (b) {
        T_CHECK(menu_equal(a, b));
        char *d2 = menu_dump(b, &l2, &e);
        T_EQ(l2, l1);
        T_CHECK(d2 && memcmp(d1, d2, l1) == 0);
        T_EQ(menu_parse(&c, d2, l2, "dump2", ops, n_ops, NULL, &e), ERR_OK);
        T_CHECK(c && menu_equal(b, c));
        free(d2);
    }
    /* menu_equal is not blind: one changed label differs */
    if (b && b->n_entries > 0) {
        char *old = b->entries[b->n_entries - 1].label;
        b->entries[b->n_entries - 1].label = (char *)"changed";
        T_CHECK(!menu_equal(a, b));
        b->entries[b->n_entries - 1].label = old;
    }
    free(d1);
    menu_free(a);
    menu_free(b);
    menu_free(c);
}

static void
round_trip_test_script(void)
{
    round_trip(good, strlen(good), tops, N_TOPS, "good");
    Menu *m = parse_ok(good, tops, N_TOPS);
    size_t len;
    Err e;
    char *d = menu_dump(m, &len, &e);
    T_CONTAINS(d, "form smooth filter \"Smoothing\"\n  field sigma \"Sigma\"\n"
               "  field op \"Filter\"\n  field amount \"How \\\"much\\\"\"\n");
    T_CONTAINS(d, "  field at \"Point\"\n");
    T_CONTAINS(d, "      item g \"Gaussian\" filter form smooth\n");
    T_CONTAINS(d, "  item c \"Calc\" calc expr=\"b = a * 2\"\n");
    T_CONTAINS(d, "  item o \"Open...\" open key ctrl-o\n");
    T_CONTAINS(d, "bind image plus filter op=gaussian sigma=0.1\n");
    T_CHECK(strncmp(d, "anamica-menu 1\n", 15) == 0);
    T_CHECK(strstr(d, "comment") == NULL);
    free(d);
    menu_free(m);
}

static void
round_trip_shipped_scripts(void)
{
    const char *files[] = { "keymaps/anamica.menu", "keymaps/vi.menu" };
    for (int i = 0; i < 2; i++) {
        char *buf;
        size_t len;
        Err e;
        if (!rfile_is_file(files[i])) {
            t_skip("shipped keymaps not found (run from the source tree)");
            return;
        }
        T_EQ(rfile_slurp(files[i], MENU_MAX_BYTES, &buf, &len, &e), ERR_OK);
        round_trip(buf, len, optable_ops, optable_n_ops, files[i]);
        Menu *m = NULL;
        T_EQ(menu_load(&m, files[i], optable_ops, optable_n_ops, NULL, &e), ERR_OK);
        if (m) {
            /* every top-level menu the issue asks for is there */
            const char *want[] = { "File", "View", "Image", "Measure", "Surface", "Jobs" };
            int found = 0;
            for (int k = 0; k < 6; k++) {
                for (int j = 0; j < m->n_entries; j++) {
                    found += m->entries[j].parent < 0 && strcmp(m->entries[j].label,
                                                                want[k]) == 0;
                }
            }
            T_EQ(found, 6);
            T_CHECK(m->n_binds > 20);
            /* both take their forms from forms.menu, and a form's default is
             * the table's (the one the command line has) */
            T_CHECK(m->n_forms > 20);
            int differ = 0;
            for (int f = 0; f < m->n_forms; f++) {
                const MenuOp *o = &optable_ops[m->forms[f].op];
                for (int k = 0; k < m->forms[f].n_fields; k++) {
                    const MenuField *fd = &m->forms[f].fields[k];
                    const MenuOpField *of = &o->fields[menu_op_field(o, fd->name)];
                    bool num = of->kind == MENU_FIELD_NUMBER;
                    double v = of->def ? atof(of->def) : 0, w = fd->def ? atof(fd->def) : 0;
                    differ += fd->kind != of->kind || !of->def != !fd->def ||
                              (num && (fd->min != of->min || fd->max != of->max || v != w)) ||
                              (!num && of->def && strcmp(of->def, fd->def) != 0);
                }
            }
            T_EQ(differ, 0);
        }
        menu_free(m);
        alloc_free(buf);
    }
    /* forms.menu is the only place of the forms: the two scripts have them all */
    Menu *a = NULL, *b = NULL;
    Err e;
    T_EQ(menu_load(&a, "keymaps/anamica.menu", optable_ops, optable_n_ops, NULL, &e), ERR_OK);
    T_EQ(menu_load(&b, "keymaps/vi.menu", optable_ops, optable_n_ops, NULL, &e), ERR_OK);
    T_CHECK(a && b && a->n_forms == b->n_forms);
    for (int f = 0; a && b && f < a->n_forms && f < b->n_forms; f++) {
        T_STREQ(a->forms[f].name, b->forms[f].name);
        T_EQ(a->forms[f].n_fields, b->forms[f].n_fields);
    }
    menu_free(a);
    menu_free(b);
}

static void
op_table_is_consistent(void)
{
    int bad = 0;
    for (int i = 0; i < optable_n_ops; i++) {
        const MenuOp *o = &optable_ops[i];
        bad += menu_op_find(optable_ops, optable_n_ops, o->name) != i;   /* unique */
        bad += !o->help || !*o->help;
        for (int k = 0; k < o->n_fields; k++) {
            const MenuOpField *f = &o->fields[k];
            bad += !f->help || !*f->help;
            bad += menu_op_field(o, f->name) != k;
            bad += f->kind == MENU_FIELD_NUMBER && !(f->min < f->max);
            bad += f->kind == MENU_FIELD_CHOICE && (!f->choices || !*f->choices);
            /* a default the form shows must be one the field takes */
            char *end = NULL;
            double v = f->def ? strtod(f->def, &end) : 0;
            bad += f->def && f->kind == MENU_FIELD_NUMBER &&
                   (*end || v < f->min || v > f->max || (f->integer && v != (long long)v));
            bad += f->def && f->kind == MENU_FIELD_CHOICE &&
                   !strstr(f->choices ? f->choices : "", f->def);
        }
    }
    T_EQ(bad, 0);
    T_CHECK(menu_op_find(optable_ops, optable_n_ops, "filter") >= 0);
    T_CHECK(menu_op_find(optable_ops, optable_n_ops, "iso") >= 0);
    T_EQ(menu_op_find(optable_ops, optable_n_ops, "nope"), -1);
}

static void
find_prefers_the_users_copy(void)
{
    char got[1024];
    Err e;
    const char *old_xdg = getenv("XDG_CONFIG_HOME");
    const char *old_home = getenv("HOME");
    char save_xdg[1024] = "", save_home[1024] = "";
    if (old_xdg) {
        snprintf(save_xdg, sizeof save_xdg, "%s", old_xdg);
    }
    if (old_home) {
        snprintf(save_home, sizeof save_home, "%s", old_home);
    }
    char dir[1024], sub[1100], file[1200], ship[1100], shipfile[1200];
    snprintf(dir, sizeof dir, "%s", t_tmp("menu_cfg"));
    snprintf(sub, sizeof sub, "%s/anamica", dir);
    snprintf(file, sizeof file, "%s/t.menu", sub);
    snprintf(ship, sizeof ship, "%s", t_tmp("menu_ship"));
    snprintf(shipfile, sizeof shipfile, "%s/t.menu", ship);
    mkdir(dir, 0755);
    mkdir(sub, 0755);
    mkdir(ship, 0755);
    t_write_file(shipfile, "x", 1);

    setenv("XDG_CONFIG_HOME", dir, 1);
    T_EQ(menu_find(got, sizeof got, "t.menu", ship, &e), ERR_OK);
    T_STREQ(got, shipfile);                  /* no user copy yet */
    t_write_file(file, "x", 1);
    T_EQ(menu_find(got, sizeof got, "t.menu", ship, &e), ERR_OK);
    T_STREQ(got, file);                      /* the user's copy wins */
    T_EQ(menu_find(got, 8, "t.menu", ship, &e), ERR_RANGE);
    /* a relative XDG_CONFIG_HOME is ignored: $HOME/.config is used */
    setenv("XDG_CONFIG_HOME", "relative", 1);
    setenv("HOME", dir, 1);
    T_EQ(menu_find(got, sizeof got, "t.menu", ship, &e), ERR_OK);
    T_STREQ(got, shipfile);
    T_EQ(menu_find(got, sizeof got, "none.menu", ship, &e), ERR_IO);
    T_CONTAINS(e.msg, "none.menu");
    T_CONTAINS(e.msg, "/.config/anamica/none.menu");

    if (old_xdg) {
        setenv("XDG_CONFIG_HOME", save_xdg, 1);
    } else {
        unsetenv("XDG_CONFIG_HOME");
    }
    if (old_home) {
        setenv("HOME", save_home, 1);
    } else {
        unsetenv("HOME");
    }
}

void t_menu(void);

void
t_menu(void)
{
    T_RUN(good_script_structure);
    T_RUN(malformed_scripts_report_line_and_column);
    T_RUN(error_cap_long_lines_and_size);
    T_RUN(includes_read_scripts_next_to_the_includer);
    T_RUN(crlf_and_comments_accepted);
    T_RUN(round_trip_test_script);
    T_RUN(round_trip_shipped_scripts);
    T_RUN(op_table_is_consistent);
    T_RUN(find_prefers_the_users_copy);
}
