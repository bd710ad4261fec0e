#!/bin/sh
# `--` ends the options (issue 14): after it every argument is a positional
# one, so a file whose name starts with '-' can be named.  For every command
# of the table (but the interactive view and demo), `CMD -- -lead.nii` must do
# exactly what `CMD ./-lead.nii` does (same exit status, same messages), and
# never say "unknown option".  Last line: "N passed, N failed".
B=${1:-build}
A="$(cd "$(dirname "$B/anamica")" && pwd)/anamica"
T=$(mktemp -d "${TMPDIR:-/tmp}/anamica-args.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL cli_args: $*"; }

"$A" phantom sphere --size 16 -o "$T/-lead.nii" >/dev/null 2>&1 || bad "phantom"
cd "$T" || exit 1

# one "command+words:input" per operation of the table
cmds=$("$A" ops --json | sed -n 's/^ *{"name": "[a-z_]*", "command": "\([a-z_ ]*\)", '\
'"summary": ".*", "input": "\([a-z]*\)".*/\1:\2/p' | tr ' ' '+')
n=0
read_ok=0
for c in $cmds; do
    cmd=$(echo "${c%%:*}" | tr '+' ' ')
    # calc's first argument is its expression (checked below)
    case "$cmd" in view|demo|calc) continue ;; esac
    # --json (before `--`) makes the commands with an input read it and run
    opt=--json
    [ "${c#*:}" = none ] && opt=
    n=$((n + 1))
    # shellcheck disable=SC2086 # "measure area" is two words; $opt may be empty
    "$A" $cmd $opt -- -lead.nii >out1 2>err1
    rc1=$?
    # shellcheck disable=SC2086
    "$A" $cmd $opt ./-lead.nii >out2 2>err2
    rc2=$?
    sed 's|\./-lead|-lead|g' err2 >err2n
    if [ "$rc1" -eq "$rc2" ] && cmp -s err1 err2n; then ok; else
        bad "$cmd -- -lead.nii: exit $rc1, './-lead.nii' exit $rc2: $(head -c 200 err1)"
    fi
    if grep -q "unknown option '-lead" err1; then bad "$cmd --: $(head -c 200 err1)"; else ok; fi
    [ "$rc1" -eq 0 ] && read_ok=$((read_ok + 1))
done
if [ "$n" -ge 20 ]; then ok; else bad "only $n commands found in ops --json"; fi
# those that need no more than the file (info, slice, iso, hist, ...) ran on it
if [ "$read_ok" -ge 6 ]; then ok; else bad "only $read_ok commands ran on -- -lead.nii"; fi

if [ "$n" -ge 20 ]; then ok; else bad "only $n commands found in ops --json"; fi

# The reproducer of the issue, and what it is to read.
if "$A" info -- -lead.nii >out 2>err && grep -q "^dims: *16 x 16 x 16" out; then ok; else
    bad "info -- -lead.nii: $(head -c 200 err)"
fi
if "$A" convert -- -lead.nii -out.mha 2>err && "$A" info -- -out.mha | grep -q "16 x 16 x 16"
then ok; else bad "convert -- -lead.nii -out.mha: $(head -c 200 err)"; fi
# calc: an expression that starts with '-' after `--`, an input NAME=-FILE
"$A" calc --json --expr '-a' a=-lead.nii >out1 2>err1
if "$A" calc --json -- '-a' a=-lead.nii >out2 2>err &&
    grep -q '"min": ' out2 && [ "$(sed 's/"seconds": [0-9.]*//' out1)" = \
    "$(sed 's/"seconds": [0-9.]*//' out2)" ]
then ok; else bad "calc -- '-a' a=-lead.nii: $(head -c 200 err)"; fi
# options still work before `--`
if "$A" info --json -- -lead.nii >out 2>err && grep -q '"dims"' out; then ok; else
    bad "info --json -- -lead.nii: $(head -c 200 err)"
fi
# without `--` the name is an option, refused with exit 2
"$A" info -lead.nii >/dev/null 2>err
rc=$?
if [ "$rc" -eq 2 ] && grep -q "unknown option '-lead.nii'" err; then ok; else
    bad "info -lead.nii -> exit $rc: $(head -c 200 err)"
fi
# after `--`, --help is a file name, not the help
"$A" info -- --help >out 2>err
rc=$?
if [ "$rc" -eq 1 ] && grep -q -- "--help" err && ! grep -q "^usage" out; then ok; else
    bad "info -- --help -> exit $rc: $(head -c 200 err)"
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
