#!/bin/sh
# Runs the unit tests, then every command-line script (tests/cli*.sh) and the
# TUI script (tests/tui.sh); prints each one's count and, as the last line,
# the combined "N passed, N failed".  Exits non-zero on any failure.
# A test that cannot run fails loudly: a missing tool the tests use is a
# failure of the "tools" suite, and a suite that ran no checks counts as failed.
B=${1:-build}
out=$(mktemp)
tp=0
tf=0
summary=""
run() { # NAME CMD...
    name=$1; shift
    "$@" | tee "$out"
    last=$(tail -n 1 "$out")
    p=$(echo "$last" | sed -n 's/^\([0-9]*\) passed, \([0-9]*\) failed$/\1/p')
    f=$(echo "$last" | sed -n 's/^\([0-9]*\) passed, \([0-9]*\) failed$/\2/p')
    if [ -z "$p" ]; then
        p=0; f=1
        echo "$name did not finish"
    elif [ $((p + f)) -eq 0 ]; then
        f=1
        echo "FAIL $name: ran no checks"
    fi
    tp=$((tp + p))
    tf=$((tf + f))
    summary="$summary $name: $p/$((p + f));"
}
# tools TOOL:PACKAGE...: one check per tool the scripts need (`make check`
# installs the packages through .ci/deps test)
tools() {
    tp_=0; tf_=0
    for want in "$@"; do
        if command -v "${want%%:*}" >/dev/null 2>&1; then
            tp_=$((tp_ + 1))
        else
            tf_=$((tf_ + 1))
            echo "FAIL tools: ${want%%:*} not installed (Debian package ${want#*:};" \
                "sh .ci/deps test installs it)"
        fi
    done
    echo "$tp_ passed, $tf_ failed"
}
run tools tools sixel2png:libsixel-bin tmux:tmux pkill:procps python3:python3 \
    script:bsdutils timeout:coreutils
run unit "$B/tests/run"
for s in tests/cli*.sh tests/tui.sh; do
    [ -f "$s" ] && run "$(basename "$s" .sh)" sh "$s" "$B"
done
rm -f "$out"
echo "passed per suite:$summary"
echo "$tp passed, $tf failed"
[ "$tf" -eq 0 ]
