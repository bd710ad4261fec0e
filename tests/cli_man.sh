#!/bin/sh
# The man page against the table: doc/anamica.1's generated sections must be
# what doc/man.py makes from `anamica ops --json` and --help now (a changed
# field, range or default without `make man` fails here), and the page must
# be well-formed roff.  Last line: "N passed, N failed".
B=${1:-build}
A="$B/anamica"
M=doc/anamica.1
T=$(mktemp -d "${TMPDIR:-/tmp}/anamica-man.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL cli_man: $*"; }
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3

# the generator runs, and rewriting the page would change nothing
if "$PY" doc/man.py "$A" "$M" --stdout >"$T/new.1" 2>"$T/err"; then
    ok
else
    bad "doc/man.py failed: $(head -c 300 "$T/err")"
fi
if cmp -s "$M" "$T/new.1"; then
    ok
else
    bad "$M is stale (regenerate: $PY doc/man.py $A $M):"
    diff -u "$M" "$T/new.1" | head -n 30
fi

# every command of the table has its section, every own field its entry
"$A" ops --json >"$T/ops.json" || bad "ops --json failed"
"$PY" - "$T/ops.json" "$M" >"$T/miss" <<'EOF'
import json, sys
ops = json.load(open(sys.argv[1]))['ops']
page = open(sys.argv[2], encoding='utf-8').read()
for op in ops:
    if op['command']:
        sec = '.SS ' + op['command'].replace('-', '\\-')
        print('ok' if sec + '\n' in page else 'section %s' % op['command'])
        for f in op['fields']:
            tag = '\\fB%s\\fR' % f['option'].replace('-', '\\-')
            print('ok' if tag in page else '%s %s' % (op['command'], f['option']))
EOF
while read -r what; do
    if [ "$what" = ok ]; then ok; else bad "$M lacks $what"; fi
done <"$T/miss"

# well-formed: every request is one the page means to use, markers paired
"$PY" - "$M" >"$T/req" <<'EOF'
import re, sys
known = {'TH', 'SH', 'SS', 'TP', 'PP', 'B', 'I', 'BR', 'IR', 'RS', 'RE', 'br', 'nf', 'fi',
         'nh', 'ad', '\\"'}
begin = end = 0
for n, ln in enumerate(open(sys.argv[1], encoding='utf-8'), 1):
    if ln.startswith('.\\" BEGIN GENERATED'):
        begin += 1
    if ln.startswith('.\\" END GENERATED'):
        end += 1
    m = re.match(r'^\.(\S+)', ln)
    if m and m.group(1) not in known:
        print('line %d: unknown request .%s' % (n, m.group(1)))
    if '\t' in ln:
        print('line %d: a tab' % n)
print('markers %d %d' % (begin, end))
EOF
if [ "$(cat "$T/req")" = "markers 2 2" ]; then ok; else bad "$M: $(head -c 300 "$T/req")"; fi
# groff's own warnings where it is installed (groff-base; not needed to build)
if command -v groff >/dev/null 2>&1; then
    if groff -man -Tutf8 -ww -z "$M" >"$T/groff" 2>&1 && [ ! -s "$T/groff" ]; then
        ok
    else
        bad "groff warns: $(head -c 300 "$T/groff")"
    fi
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
