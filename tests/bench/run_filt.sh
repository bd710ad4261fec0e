#!/bin/sh
# Filters, equalisation and zoom against OpenCV and scipy.ndimage on the same
# float32 images (a 512x512 pattern and the 512x512 CT ankle slice).
# Prints: method input threads anamica_ms peer=peer_ms ratio (anamica/peer),
# and anamica's Mpixel/s (input pixels, output pixels for the zoom).
B=${1:-build}
IMG=samples/CT-MONO2-16-ankle.dcm
"$B/bench_filt" "$B" $IMG > "$B/bench-filt.txt" || { echo "bench_filt failed"; exit 0; }
PY=/usr/bin/python3
if [ -x "$PY" ]; then
    "$PY" tests/bench/peer_filt.py "$B" syn512 CT-MONO2-16-ankle \
        > "$B/bench-filt-peer.txt" 2>/dev/null \
        || echo "filt peers skipped: peer_filt.py failed" > "$B/bench-filt-peer.txt"
else
    echo "filt peers skipped: /usr/bin/python3 not found" > "$B/bench-filt-peer.txt"
fi
grep skipped "$B/bench-filt-peer.txt"
while read -r name input th ms; do
    px=262144
    [ "$name" = zoom1024 ] && px=1048576
    mps=$(awk -v p="$px" -v m="$ms" 'BEGIN { printf "%.0f", p / m / 1000 }')
    found=0
    for peer in opencv scipy skimage; do
        pt=$th
        [ "$peer" != opencv ] && pt=1
        pm=$(awk -v n="$name" -v p="$peer" -v i="$input" -v t="$pt" \
            '$1 == n && $2 == p && $3 == i && $4 == t { print $5; exit }' "$B/bench-filt-peer.txt")
        [ -n "$pm" ] || continue
        found=1
        ratio=$(awk -v a="$ms" -v b="$pm" 'BEGIN { printf "%.2f", a / b }')
        printf '%-16s %-28s %7s %12s %22s %7s %8s\n' "$name" "$input" "$th" "$ms" \
            "$peer-$pt=$pm" "$ratio" "${mps}Mp/s"
    done
    [ $found = 1 ] || printf '%-16s %-28s %7s %12s %22s %7s %8s\n' "$name" "$input" "$th" "$ms" \
        "peer-skipped" "-" "${mps}Mp/s"
done < "$B/bench-filt.txt"
exit 0
