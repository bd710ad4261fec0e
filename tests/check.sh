#!/bin/sh
# Runs the unit tests, then every command-line script (tests/cli*.sh) and the
# TUI script (tests/tui.sh); prints each one's count and, as the last line,
# the combined "N passed, N failed".  Exits non-zero on any failure.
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
    fi
    tp=$((tp + p))
    tf=$((tf + f))
    summary="$summary $name: $p/$((p + f));"
}
run unit "$B/tests/run"
for s in tests/cli*.sh tests/tui.sh; do
    [ -f "$s" ] && run "$(basename "$s" .sh)" sh "$s" "$B"
done
rm -f "$out"
echo "passed per suite:$summary"
echo "$tp passed, $tf failed"
[ "$tf" -eq 0 ]
