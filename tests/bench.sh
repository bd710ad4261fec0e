#!/bin/sh
# `make bench`: anamica against its peers on the same inputs, in one run.
# Prints: method input threads anamica_ms peer=peer_ms ratio (anamica/peer).
# The foundation's measurements are here; each tests/bench/run_NAME.sh adds
# its method's lines in the same columns (ratio < 1: anamica is faster).
B=${1:-build}
set -e
"$B/anamica" convert samples/ch2.nii.gz "$B/ch2.nii" 2>/dev/null
ARGS="load-nii.gz samples/ch2.nii.gz load-nii $B/ch2.nii"
ARGS="$ARGS load-nii.gz samples/stent.nii.gz slice samples/ch2.nii.gz"
"$B/bench_io" $ARGS > "$B/bench-anamica.txt"
PY=/usr/bin/python3
if [ -x "$PY" ]; then
    "$PY" tests/bench/peer_io.py $ARGS > "$B/bench-peer.txt" 2>/dev/null || true
else
    echo "peers skipped: /usr/bin/python3 not found" > "$B/bench-peer.txt"
fi
printf '%-16s %-28s %7s %12s %22s %7s\n' method input threads anamica_ms peer_ms ratio
while read -r name input ms; do
    peer=$(awk -v n="$name" -v i="$input" '$1 == n && $3 == i { print $2 " " $4 }' \
        "$B/bench-peer.txt" | head -n 1)
    if [ -n "$peer" ]; then
        pn=${peer% *}; pm=${peer#* }
        ratio=$(awk -v a="$ms" -v b="$pm" 'BEGIN { printf "%.2f", a / b }')
        printf '%-16s %-28s %7s %12s %22s %7s\n' "$name" "$input" 1 "$ms" "$pn=$pm" "$ratio"
    else
        why=$(awk -v n="$name" '$1 == n && /skipped/ { $1 = ""; print; exit }' "$B/bench-peer.txt")
        printf '%-16s %-28s %7s %12s %22s %7s\n' "$name" "$input" 1 "$ms" "peer-skipped" "-"
        [ -n "$why" ] && echo "  ($why)"
    fi
done < "$B/bench-anamica.txt"
# memory: a 512x512x400 int16 CT loaded and sliced must stay under 1 GiB
if [ -x /usr/bin/time ]; then
    head -c 209715200 /dev/urandom > "$B/big.raw"
    for cmd in info slice; do
        extra=""
        [ $cmd = slice ] && extra="-o $B/big.png"
        kb=$( { /usr/bin/time -f "%M" "$B/anamica" $cmd "$B/big.raw" --raw 512,512,400 \
                    --type int16 $extra >/dev/null; } 2>&1 | tail -n 1)
        printf '%-16s %-28s %7s %12s %22s %7s\n' "peak-MiB-$cmd" "raw 512x512x400 int16" 1 \
            "$((kb / 1024))" "budget=1024" \
            "$(awk -v a="$kb" 'BEGIN { printf "%.2f", a / 1024 / 1024 }')"
    done
    rm -f "$B/big.raw" "$B/big.png"
else
    echo "peak-MiB: skipped, /usr/bin/time not installed (Debian package time)"
fi

for f in tests/bench/run_*.sh; do
    [ -f "$f" ] && sh "$f" "$B"
done
exit 0
