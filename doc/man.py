#!/usr/bin/python3
"""doc/man.py - the command sections of doc/anamica.1, made from the table.

    python3 doc/man.py BIN [MAN]          rewrite MAN (default doc/anamica.1)
    python3 doc/man.py BIN MAN --check    exit 1 (and a diff) when MAN is stale
    python3 doc/man.py BIN MAN --stdout   write the page to standard output

Every operation of `BIN ops --json` with a command gets a subsection: its
usage line, summary and details, and an entry for each of its own fields in
the order of the JSON, worded as `BIN CMD --help` words it (range, unit,
default, when), so the page and --help cannot say different things.  The shared groups
(output, slice of a volume input, input) are written once, in OPTIONS OF MANY
COMMANDS; which group a field belongs to is read from the headings of --help,
so nothing here names a field.  Only the text between the marker lines
  .\\" BEGIN GENERATED NAME   and   .\\" END GENERATED NAME
is replaced; the rest of the page is written by hand.
"""
import difflib
import json
import re
import subprocess
import sys

HEAD_RE = re.compile(r'^(?:(.*) )?options:$')
OPT_RE = re.compile(r'^  (?:-\w, )?--([\w-]+)')


def run(bin_, *args):
    return subprocess.run([bin_, *args], check=True, capture_output=True,
                          text=True).stdout


def esc(s):
    """Text for roff: backslashes and hyphens escaped."""
    return s.replace('\\', '\\e').replace('-', '\\-')


def line(s):
    """One roff text line: a leading '.' or "'" would read as a request."""
    return '\\&' + s if s[:1] in ('.', "'") else s


def help_parts(text):
    """usage, details lines, {option: group} and the trailing FILE note of --help."""
    lines = text.split('\n')
    usage = lines[0][len('usage: '):]
    groups, details, note = {}, [], []
    group = None
    i = 3  # usage, blank, summary
    while i < len(lines) and not HEAD_RE.match(lines[i]) \
            and not lines[i].startswith('FILE may be'):
        details.append(lines[i])
        i += 1
    for ln in lines[i:]:
        m = HEAD_RE.match(ln)
        if m:
            group = m.group(1) or ''
            continue
        m = OPT_RE.match(ln)
        if m and group is not None:
            groups[m.group(1)] = group
        if ln.startswith('FILE may be') or (note and ln):
            note.append(ln)
    while details and not details[0].strip():
        details.pop(0)
    while details and not details[-1].strip():
        details.pop()
    return usage, details, groups, ' '.join(note)


def help_options(text, flags):
    """{name: (tag, text)} of --help's option entries: the option as written
    ("-o, --output FILE") and its description, wrapped lines joined.  flags:
    the names that take no value (their next word is the description)."""
    out, cur = {}, None
    for ln in text.split('\n'):
        m = re.match(r'^  ((?:-\w, )?--([\w-]+))((?: \S+)?)(?: +(.*))?$', ln)
        if m:
            cur = m.group(2)
            mv, desc = m.group(3), m.group(4) or ''
            if cur in flags and mv:
                mv, desc = '', (mv.strip() + ' ' + desc).strip()
            out[cur] = [m.group(1) + mv, desc]
        elif cur and ln.startswith(' ' * 27) and ln.strip():
            out[cur][1] = (out[cur][1] + ' ' + ln.strip()).strip()
        else:
            cur = None
    return out


def tag_roff(tag):
    """\\fB\\-o\\fR, \\fB\\-\\-output\\fR \\fIFILE\\fR"""
    words = tag.split(' ')
    out = []
    for w in words:
        if w.startswith('-'):
            comma = w.endswith(',')
            out.append('\\fB%s\\fR%s' % (esc(w.rstrip(',')), ',' if comma else ''))
        else:
            out.append('\\fI%s\\fR' % esc(w))
    return line(' '.join(out))


def field_entry(f, opts):
    """The .TP entry of field f, in --help's words (so the two never differ)."""
    tag, text = opts.get(f['name'], ('--' + f['name'], f['help']))
    return ['.TP', tag_roff(tag), line(esc(text[:1].upper() + text[1:]) + '.')]


def paragraph(lines):
    """Details text: indented lines as they are (.nf), the rest filled."""
    out, nofill = ['.PP'], False
    for ln in lines:
        if not ln.strip():
            if nofill:
                out.append('.fi')
                nofill = False
            out.append('.PP')
            continue
        indented = ln.startswith('  ')
        if indented and not nofill:
            out += ['.nf'] if out[-1] == '.PP' else ['.PP', '.nf']
            nofill = True
        elif not indented and nofill:
            out += ['.fi', '.PP']
            nofill = False
        out.append(line(esc(ln)))
    if nofill:
        out.append('.fi')
    return out


def generate(bin_):
    ops = json.loads(run(bin_, 'ops', '--json'))['ops']
    commands, shared, order, note = [], {}, [], ''
    for op in ops:
        cmd = op['command']
        if not cmd:
            continue  # a viewer action
        text = run(bin_, *cmd.split(), '--help')
        usage, details, groups, n = help_parts(text)
        note = note or n
        opts_ = help_options(text, {f['name'] for f in op['fields'] if f['kind'] == 'flag'})
        rest = usage[len('anamica ' + cmd):].strip()
        out = ['.SS %s' % esc(cmd), line('\\fBanamica %s\\fR %s' % (esc(cmd), esc(rest))),
               '.br', line(esc(op['summary'][:1].upper() + op['summary'][1:] + '.'))]
        if details:
            out += paragraph(details)
        also = {}
        for f in op['fields']:
            g = groups.get(f['name'], '')
            if g:
                also.setdefault(g, []).append(f)
                key = json.dumps(f, sort_keys=True)
                shared.setdefault(g, {})
                if key not in shared[g]:
                    shared[g][key] = field_entry(f, opts_)
            else:
                out += field_entry(f, opts_)
        if also:
            words = []
            for g, fs in also.items():
                names = ', '.join('\\fB%s\\fR' % esc(f['option']) for f in fs)
                words.append('%s options %s' % (esc(g), names))
            out += ['.PP', line('Also: ' + '; '.join(words) + '.')]
            prev = -1
            for g in also:  # the groups in --help's order, merged over the ops
                if g not in order:
                    order.insert(prev + 1, g)
                prev = order.index(g)
        commands += out
    opts = []
    for g in order:
        opts += ['.SS %s options' % esc(g[:1].upper() + g[1:])]
        for entry in shared[g].values():
            opts += entry  # a field shared by many commands: listed once
    if note:
        opts += ['.PP', line(esc(note))]
    return {'commands': commands, 'options': opts}


def splice(page, blocks):
    out, skip = [], None
    for ln in page.split('\n'):
        m = re.match(r'^\.\\" (BEGIN|END) GENERATED (\w+)', ln)
        if m and m.group(1) == 'BEGIN':
            name = m.group(2)
            if name not in blocks:
                sys.exit('man.py: unknown block %s' % name)
            out.append(ln)
            out += blocks[name]
            skip = name
            continue
        if m and m.group(1) == 'END':
            skip = None
        if skip is None:
            out.append(ln)
    if skip is not None:
        sys.exit('man.py: no END GENERATED %s' % skip)
    return '\n'.join(out)


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    bin_ = argv[1]
    path = argv[2] if len(argv) > 2 and not argv[2].startswith('--') else 'doc/anamica.1'
    with open(path, encoding='utf-8') as fp:
        page = fp.read()
    new = splice(page, generate(bin_))
    if '--stdout' in argv:
        sys.stdout.write(new)
    elif '--check' in argv:
        if new != page:
            diff = difflib.unified_diff(page.split('\n'), new.split('\n'), path,
                                        'generated', lineterm='')
            print('\n'.join(list(diff)[:40]))
            print('%s is stale: python3 doc/man.py %s %s' % (path, bin_, path))
            return 1
    elif new != page:
        with open(path, 'w', encoding='utf-8') as fp:
            fp.write(new)
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
