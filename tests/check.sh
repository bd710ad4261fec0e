#!/bin/sh
# Runs the unit tests and the command-line tests; prints the combined
# "N passed, N failed" as the last line and exits non-zero on any failure.
B=${1:-build}
out=$(mktemp)
"$B/tests/run" | tee "$out"
u=$(tail -n 1 "$out")
sh tests/cli.sh "$B" | tee "$out"
c=$(tail -n 1 "$out")
rm -f "$out"
up=$(echo "$u" | sed -n 's/^\([0-9]*\) passed, \([0-9]*\) failed$/\1/p')
uf=$(echo "$u" | sed -n 's/^\([0-9]*\) passed, \([0-9]*\) failed$/\2/p')
cp=$(echo "$c" | sed -n 's/^\([0-9]*\) passed, \([0-9]*\) failed$/\1/p')
cf=$(echo "$c" | sed -n 's/^\([0-9]*\) passed, \([0-9]*\) failed$/\2/p')
[ -n "$up" ] || { up=0; uf=1; echo "unit tests did not finish"; }
[ -n "$cp" ] || { cp=0; cf=1; echo "command-line tests did not finish"; }
echo "unit: $up passed, $uf failed; command line: $cp passed, $cf failed"
echo "$((up + cp)) passed, $((uf + cf)) failed"
[ $((uf + cf)) -eq 0 ]
