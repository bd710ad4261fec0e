#!/bin/sh
# Every command of the table, generically (the list is `anamica ops --json`):
# --help names each field; a value beyond a numeric field's range, and a
# choice that is not one, exit 2 naming the option; an unknown option exits 2.
# Then the completion script: `bash -n` passes, and in bash it completes
# commands, each command's options and each choice field's values.
# Last line: "N passed, N failed".
B=${1:-build}
A="$B/anamica"
T=$(mktemp -d "${TMPDIR:-/tmp}/anamica-ops.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL cli_ops: $*"; }
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3

if "$A" ops --json >"$T/ops.json"; then ok; else bad "ops --json exits $?"; fi
# one line per check, tab-separated: WHAT COMMAND [FIELD VALUE]
"$PY" - "$T/ops.json" >"$T/checks" <<'EOF' || bad "ops --json does not parse"
import json, sys
ops = json.load(open(sys.argv[1]))['ops']
def fmt(x):
    return str(int(x)) if x == int(x) and abs(x) < 1e18 else repr(x)
for op in ops:
    cmd = op['command']
    if not cmd:
        continue
    print('help\t%s\t%s' % (cmd, ' '.join(f['option'] for f in op['fields'])))
    print('unknown\t%s\t--no-such-option\t1' % cmd)
    for f in op['fields']:
        if f['kind'] in ('number', 'integer') and f['max'] is not None and f['max'] < 1e29:
            hi = f['max'] + max(1.0, abs(f['max']) * 1e-9)
            print('range\t%s\t%s\t%s' % (cmd, f['option'], fmt(hi)))
            if f['min'] > -1e29:
                lo = f['min'] - max(1.0, abs(f['min']) * 1e-9)
                print('range\t%s\t%s\t%s' % (cmd, f['option'], fmt(lo)))
        if f['kind'] == 'choice':
            print('choice\t%s\t%s\tno-such-choice' % (cmd, f['option']))
EOF
n_cmds=$(grep -c '^help' "$T/checks")
if [ "$n_cmds" -ge 20 ]; then ok; else bad "only $n_cmds commands in ops --json"; fi

tab=$(printf '\t')
while IFS="$tab" read -r what cmd opt val; do
    # "measure area" is two words: split cmd on spaces, nothing else
    set -f
    IFS=' '
    # shellcheck disable=SC2086
    set -- $cmd
    IFS="$tab"
    set +f
    case "$what" in
    help)
        if "$A" "$@" --help >"$T/out" 2>"$T/err"; then
            for o in $(echo "$opt" | tr ' ' "$tab"); do
                if grep -qE -- "^ *(-., )?$o( |$)" "$T/out"; then ok
                else bad "$cmd --help lacks $o"; fi
            done
        else
            bad "$cmd --help exits non-zero: $(head -c 200 "$T/err")"
        fi
        ;;
    *)
        "$A" "$@" "$opt" "$val" >"$T/out" 2>"$T/err"
        rc=$?
        if [ "$rc" -eq 2 ] && grep -q -- "$opt" "$T/err"; then
            ok
        else
            bad "$cmd $opt $val -> exit $rc, want 2 naming $opt: $(head -c 200 "$T/err")"
        fi
        ;;
    esac
done <"$T/checks"
unset IFS

# ---- completion ----
if "$A" completion bash >"$T/comp.bash"; then ok; else bad "completion bash exits $?"; fi
if bash -n "$T/comp.bash" 2>"$T/err"; then ok; else bad "bash -n: $(head -c 300 "$T/err")"; fi
if "$A" completion zsh >"$T/comp.zsh" && head -n 1 "$T/comp.zsh" | grep -q '^#compdef anamica'
then ok; else bad "completion zsh"; fi
if command -v zsh >/dev/null 2>&1; then
    if zsh -n "$T/comp.zsh" 2>"$T/err"; then ok; else bad "zsh -n: $(head -c 300 "$T/err")"; fi
fi
expect_status() { # WANT CMD...: the exit status only
    want=$1; shift
    "$@" >"$T/out" 2>"$T/err"
    got=$?
    if [ "$got" -eq "$want" ]; then ok; else bad "$* -> exit $got, want $want"; fi
}
expect_status 2 "$A" completion fish

# complete WANT WORD...: completing the last WORD (after `anamica`) offers WANT
"$PY" - "$T/ops.json" >"$T/comp.sh" <<'EOF'
import json, shlex, sys
ops = json.load(open(sys.argv[1]))['ops']
print('. "$1"')
print('c() { want=$1; shift; COMP_WORDS=(anamica "$@"); COMP_CWORD=$#; COMPREPLY=(); _anamica;')
print('  for w in "${COMPREPLY[@]}"; do [ "$w" = "$want" ] && { echo ok; return; }; done;')
print('  echo "FAIL cli_ops: completing \'$*\' lacks $want (got ${COMPREPLY[*]:0:8})"; }')
# the brief's three by name, so a generic loop that ran nothing still fails
print("c filter fil; c --sigma filter --sig; c gaussian filter --op gau")
print("c area measure ar; c --bspline measure area --bsp")
for op in ops:
    cmd = op['command']
    if not cmd:
        continue
    words = cmd.split()
    print('c %s %s' % (shlex.quote(words[0]), shlex.quote(words[0][:2])))
    for f in op['fields']:
        print('c %s %s --' % (shlex.quote(f['option']), ' '.join(words)))
        for ch in f['choices'] or []:
            print('c %s %s %s ""' % (shlex.quote(ch), ' '.join(words), f['option']))
EOF
bash "$T/comp.sh" "$T/comp.bash" >"$T/comp.out" 2>&1
while read -r line; do
    if [ "$line" = ok ]; then ok; else bad "${line#FAIL cli_ops: }"; fi
done <"$T/comp.out"
n_comp=$(grep -c '^ok' "$T/comp.out")
if [ "$n_comp" -ge 100 ]; then ok; else bad "only $n_comp completion checks ran"; fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
