/* op_help.c - `anamica CMD --help`, `anamica ops --json` and shell completion,
 * all written from the table. */
#include <string.h>

#include "../core/text.h"
#include "op.h"
#include "op_groups.h"

/* The placeholder of a field's value in usage text. */
static const char *
metavar(const OpField *f, char *buf, size_t len)
{
    switch (f->kind) {
    case OPF_NUMBER:
    case OPF_INTEGER:
        snprintf(buf, len, "N");
        break;
    case OPF_CHOICE:
        snprintf(buf, len, "%s", f->choices);
        break;
    case OPF_FLAG:
        buf[0] = '\0';
        break;
    case OPF_POINT:
        snprintf(buf, len, "%s", f->dims == 2 ? "X,Y" : "X,Y,Z");
        break;
    case OPF_POINTS:
        snprintf(buf, len, "%s", f->dims == 2 ? "X,Y;X,Y;..." : "X,Y,Z;X,Y,Z;...");
        break;
    case OPF_ROI:
        snprintf(buf, len, "SHAPE:...");
        break;
    case OPF_RANGE:
        snprintf(buf, len, "LO:HI");
        break;
    case OPF_PATH:
        snprintf(buf, len, "FILE");
        break;
    default:
        snprintf(buf, len, "TEXT");
        break;
    }
    return buf;
}

/* Writes text wrapped at 79 columns, lines after the first indented by ind;
 * col is the column the first line starts at. */
static void
wrap(FILE *fp, const char *text, int col, int ind)
{
    const char *p = text;
    while (*p) {
        size_t w = strcspn(p, " ");
        if (col > ind && col + 1 + (int)w > 79) {
            fprintf(fp, "\n%*s", ind, "");
            col = ind;
        } else if (col > ind) {
            fputc(' ', fp);
            col++;
        }
        fprintf(fp, "%.*s", (int)w, p);
        col += (int)w;
        p += w;
        p += strspn(p, " ");
    }
    fputc('\n', fp);
}

static void
help_field(FILE *fp, const OpField *f)
{
    char mv[160], opt[200];
    metavar(f, mv, sizeof mv);
    if (f->short_opt) {
        snprintf(opt, sizeof opt, "-%c, --%s %s", f->short_opt, f->name, mv);
    } else {
        snprintf(opt, sizeof opt, "--%s%s%s", f->name, mv[0] ? " " : "", mv);
    }
    char more[512];
    size_t n = 0;
    more[0] = '\0';
    if ((f->kind == OPF_NUMBER || f->kind == OPF_INTEGER || f->kind == OPF_RANGE
         || f->kind == OPF_POINT || f->kind == OPF_POINTS)
        && !(f->min == 0 && f->max == 0) && f->max < 1e29) {
        n += (size_t)snprintf(more + n, sizeof more - n, "%s%g .. %g%s%s%s", n ? "; " : "",
                              f->min, f->max, f->unit ? " " : "", f->unit ? f->unit : "",
                              (f->flags & OPF_ODD) ? ", odd" : "");
    } else if (f->unit) {
        n += (size_t)snprintf(more + n, sizeof more - n, "%s", f->unit);
    }
    if (f->def && f->kind != OPF_FLAG && n < sizeof more) {
        n += (size_t)snprintf(more + n, sizeof more - n, "%sdefault %s", n ? "; " : "", f->def);
    } else if (f->rule && n < sizeof more) {
        n += (size_t)snprintf(more + n, sizeof more - n, "%sdefault: %s", n ? "; " : "",
                              f->rule);
    }
    if ((f->flags & OPF_REQUIRED) && n < sizeof more) {
        n += (size_t)snprintf(more + n, sizeof more - n, "%srequired", n ? "; " : "");
    }
    if (f->when && n < sizeof more) {
        /* "op=gaussian|invgauss": with --op gaussian|invgauss; "rehearse=yes" or
         * "rehearse" (a flag): with --rehearse */
        const char *eq = strchr(f->when, '=');
        bool flag = !eq || strcmp(eq + 1, "yes") == 0;
        n += (size_t)snprintf(more + n, sizeof more - n, "%swith --%.*s%s%s", n ? "; " : "",
                              eq ? (int)(eq - f->when) : (int)strlen(f->when), f->when,
                              flag ? "" : " ", flag ? "" : eq + 1);
    }
    char line[1024];
    snprintf(line, sizeof line, "%s%s%s%s", f->help, more[0] ? " (" : "", more,
             more[0] ? ")" : "");
    fprintf(fp, "  %s", opt);
    int col = 2 + (int)strlen(opt);
    if (col > 26) {
        fprintf(fp, "\n%*s", 27, "");
    } else {
        fprintf(fp, "%*s", 27 - col, "");
    }
    wrap(fp, line, 27, 27);
}

void
op_help(FILE *fp, const Op *op)
{
    char name[80];
    OpArgs a;
    op_args_init(&a, op);
    fprintf(fp, "usage: anamica %s%s%s [options]\n\n%s.\n", op_cli_name(op, name, sizeof name),
            op->usage ? " " : "", op->usage ? op->usage : "", op->summary);
    if (op->details) {
        fprintf(fp, "\n%s\n", op->details);
    }
    if (op->n_fields > 0) {
        fprintf(fp, "\noptions:\n");
        for (int i = 0; i < op->n_fields; i++) {
            help_field(fp, &op->fields[i]);
        }
    }
    const char *groups[] = { "output", "slice of a volume input", "input" };
    for (int g = 0; g < 3; g++) {
        bool head = false;
        for (int i = op->n_fields; i < a.n; i++) {
            const char *gn = op_field_group(a.f[i]);
            if (gn && strcmp(gn, groups[g]) == 0) {
                if (!head) {
                    fprintf(fp, "\n%s options:\n", groups[g]);
                    head = true;
                }
                help_field(fp, a.f[i]);
            }
        }
    }
    if (op->in != OPI_NONE) {
        fprintf(fp, "\nFILE may be NIfTI (.nii .nii.gz .hdr/.img), MetaImage (.mha .mhd), DICOM "
                "(a file, or a\nfolder holding a series), NumPy (.npy .npz), PNG or PGM; several "
                "2-D files or a\nfolder of them make a volume.\n");
    }
    op_args_free(&a);
}

/* ---- JSON ---- */

static void
jstr(FILE *fp, const char *s)
{
    if (!s) {
        fputs("null", fp);
        return;
    }
    text_json_put(fp, s);
}

static void
json_field(FILE *fp, const OpField *f)
{
    fprintf(fp, "{\"name\": ");
    jstr(fp, f->name);
    fprintf(fp, ", \"option\": \"--%s\", \"kind\": \"%s\", \"unit\": ", f->name,
            op_kind_name(f->kind));
    jstr(fp, f->unit);
    bool ranged = (f->kind == OPF_NUMBER || f->kind == OPF_INTEGER || f->kind == OPF_RANGE
                   || f->kind == OPF_POINT || f->kind == OPF_POINTS)
                  && !(f->min == 0 && f->max == 0);
    if (ranged) {
        fprintf(fp, ", \"min\": %.17g, \"max\": %.17g", f->min, f->max);
    } else {
        fprintf(fp, ", \"min\": null, \"max\": null");
    }
    fprintf(fp, ", \"choices\": ");
    if (f->kind == OPF_CHOICE) {
        fputc('[', fp);
        const char *p = f->choices;
        for (int k = 0; p && *p; k++) {
            const char *q = strchr(p, '|');
            size_t len = q ? (size_t)(q - p) : strlen(p);
            fprintf(fp, "%s\"%.*s\"", k ? ", " : "", (int)len, p);
            p = q ? q + 1 : NULL;
        }
        fputc(']', fp);
    } else {
        fputs("null", fp);
    }
    fprintf(fp, ", \"default\": ");
    jstr(fp, f->def);
    fprintf(fp, ", \"default_rule\": ");
    jstr(fp, f->rule);
    fprintf(fp, ", \"help\": ");
    jstr(fp, f->help);
    fprintf(fp, ", \"when\": ");
    jstr(fp, f->when);
    fprintf(fp, ", \"required\": %s, \"viewer\": %s", (f->flags & OPF_REQUIRED) ? "true" : "false",
            (f->flags & OPF_CLI) ? "false" : "true");
    if (f->kind == OPF_INTEGER) {
        fprintf(fp, ", \"odd\": %s", (f->flags & OPF_ODD) ? "true" : "false");
    }
    fputc('}', fp);
}

void
op_json(FILE *fp)
{
    fprintf(fp, "{\"ops\": [\n");
    for (int i = 0; i < op_table_n; i++) {
        const Op *op = op_table[i];
        char name[80];
        OpArgs a;
        op_args_init(&a, op);
        fprintf(fp, "  {\"name\": \"%s\", \"command\": ", op->name);
        if (op->flags & OP_UI) {
            fputs("null", fp);
        } else {
            jstr(fp, op_cli_name(op, name, sizeof name));
        }
        fprintf(fp, ", \"summary\": ");
        jstr(fp, op->summary);
        fprintf(fp, ", \"input\": \"%s\", \"result\": \"%s\", \"viewer\": %s, \"fields\": [",
                op_in_name(op->in), op_res_name(op->res), (op->flags & OP_NOUI) ? "false" : "true");
        for (int k = 0; k < a.n; k++) {
            fprintf(fp, "%s\n    ", k ? "," : "");
            json_field(fp, a.f[k]);
        }
        fprintf(fp, "]}%s\n", i + 1 < op_table_n ? "," : "");
        op_args_free(&a);
    }
    fprintf(fp, "]}\n");
}

/* ---- shell completion ---- */

static void
words_of(FILE *fp, const char *choices)
{
    for (const char *c = choices; *c; c++) {
        fputc(*c == '|' ? ' ' : *c, fp);
    }
}

int
op_completion(FILE *fp, const char *shell, Err *e)
{
    bool zsh = strcmp(shell, "zsh") == 0;
    if (!zsh && strcmp(shell, "bash") != 0) {
        return err_set(e, ERR_USAGE, "completion: '%s' is not bash or zsh", shell);
    }
    if (zsh) {
        fprintf(fp, "#compdef anamica\n# zsh: eval \"$(anamica completion zsh)\"\n"
                "autoload -U +X bashcompinit && bashcompinit\n");
    } else {
        fprintf(fp, "# bash: eval \"$(anamica completion bash)\"\n");
    }
    fprintf(fp, "_anamica() {\n"
            "    local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]}\n"
            "    local cmd=${COMP_WORDS[1]} sub=${COMP_WORDS[2]}\n"
            "    if [ \"$COMP_CWORD\" -eq 1 ]; then\n"
            "        COMPREPLY=($(compgen -W \"");
    char name[80];
    for (int i = 0; i < op_table_n; i++) {
        if (!(op_table[i]->flags & OP_UI)) {
            op_cli_name(op_table[i], name, sizeof name);
            char *sp = strchr(name, ' ');
            if (sp) {
                *sp = '\0';
            }
            fprintf(fp, "%s ", name);
        }
    }
    fprintf(fp, "help\" -- \"$cur\") $(compgen -f -- \"$cur\"))\n"
            "        return\n    fi\n    local opts= vals=\n    case \"$cmd\" in\n");
    /* the commands with sub-commands first: `measure area` */
    for (int i = 0; i < op_table_n; i++) {
        const Op *op = op_table[i];
        if (op->flags & OP_UI) {
            continue;
        }
        OpArgs a;
        op_args_init(&a, op);
        op_cli_name(op, name, sizeof name);
        char *sp = strchr(name, ' ');
        if (sp) {
            *sp = '\0';
            fprintf(fp, "    %s)\n        if [ \"$COMP_CWORD\" -eq 2 ]; then "
                    "COMPREPLY=($(compgen -W \"", name);
            for (int k = 0; k < op_table_n; k++) {
                char n2[80];
                op_cli_name(op_table[k], n2, sizeof n2);
                size_t l = strlen(name);
                if (!(op_table[k]->flags & OP_UI) && strncmp(n2, name, l) == 0 && n2[l] == ' ') {
                    fprintf(fp, "%s ", n2 + l + 1);
                }
            }
            fprintf(fp, "\" -- \"$cur\")); return; fi\n        case \"$sub\" in\n");
            for (int k = i; k < op_table_n; k++) {
                char n2[80];
                op_cli_name(op_table[k], n2, sizeof n2);
                size_t l = strlen(name);
                if ((op_table[k]->flags & OP_UI) || strncmp(n2, name, l) != 0 || n2[l] != ' ') {
                    continue;
                }
                OpArgs b;
                op_args_init(&b, op_table[k]);
                fprintf(fp, "        %s) opts=\"", n2 + l + 1);
                for (int f = 0; f < b.n; f++) {
                    fprintf(fp, "--%s ", b.f[f]->name);
                }
                fprintf(fp, "\"\n            case \"$prev\" in\n");
                for (int f = 0; f < b.n; f++) {
                    if (b.f[f]->kind == OPF_CHOICE) {
                        fprintf(fp, "            --%s) vals=\"", b.f[f]->name);
                        words_of(fp, b.f[f]->choices);
                        fprintf(fp, "\" ;;\n");
                    }
                }
                fprintf(fp, "            esac ;;\n");
                op_args_free(&b);
            }
            fprintf(fp, "        esac ;;\n");
            /* skip the others of this group: they were written above */
            size_t l = strlen(name);
            while (i + 1 < op_table_n) {
                char n2[80];
                op_cli_name(op_table[i + 1], n2, sizeof n2);
                if (strncmp(n2, name, l) != 0 || n2[l] != ' ') {
                    break;
                }
                i++;
            }
            op_args_free(&a);
            continue;
        }
        fprintf(fp, "    %s) opts=\"--help ", name);
        for (int f = 0; f < a.n; f++) {
            fprintf(fp, "--%s ", a.f[f]->name);
        }
        fprintf(fp, "\"\n        case \"$prev\" in\n");
        for (int f = 0; f < a.n; f++) {
            if (a.f[f]->kind == OPF_CHOICE) {
                fprintf(fp, "        --%s) vals=\"", a.f[f]->name);
                words_of(fp, a.f[f]->choices);
                fprintf(fp, "\" ;;\n");
            }
        }
        fprintf(fp, "        esac ;;\n");
        op_args_free(&a);
    }
    fprintf(fp, "    completion) vals=\"bash zsh\" ;;\n"
            "    esac\n"
            "    if [ -n \"$vals\" ]; then COMPREPLY=($(compgen -W \"$vals\" -- \"$cur\"));\n"
            "    elif [ \"${cur#-}\" != \"$cur\" ]; then COMPREPLY=($(compgen -W \"$opts\" -- "
            "\"$cur\"));\n"
            "    else COMPREPLY=($(compgen -f -- \"$cur\")); fi\n"
            "}\ncomplete -o filenames -F _anamica anamica\n");
    return ERR_OK;
}
