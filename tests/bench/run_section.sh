#!/bin/sh
# One 512x512 oblique plane through the 256^3 Shepp-Logan phantom and ch2,
# anamica (1, 2 threads, all cores) against scipy map_coordinates (order 1)
# and vtkImageReslice (linear) on exactly the same sample points.
# Prints the tests/bench.sh columns, then the accuracy table of doc/sections.md.
B=${1:-build}
PY=/usr/bin/python3
REPS=${SECTION_REPS:-21}
"$B/anamica" phantom shepp-logan --size 256 -o "$B/section-shepp.nii" 2>/dev/null || exit 0
"$B/anamica" convert samples/ch2.nii.gz "$B/section-ch2.nii" 2>/dev/null || exit 0
for spec in "shepp-logan-256^3 $B/section-shepp.nii" "ch2 $B/section-ch2.nii"; do
    set -- $spec
    name=$1; file=$2
    geo=""
    for t in 1 2 0; do
        line=$("$B/bench_section" "$file" "$t" "$REPS" 2>"$B/section-geo.txt") || continue
        geo=$(sed -n 's/^plane //p' "$B/section-geo.txt")
        set -- $line
        eval "ms_$t=$4"
        tn=$t; [ "$t" = 0 ] && tn=all
        printf "%-16s %-28s %7s %12.3f %22s %7s  (%s Mpixel/s)\n" "section" "$name" "$tn" "$4" \
            "-" "-" "$5"
    done
    if [ -x "$PY" ] && [ -n "$geo" ]; then
        "$PY" tests/bench/peer_section.py "$file" "$REPS" $geo 2>/dev/null |
        while read -r tag peer t pms rest; do
            if [ "$t" = "-" ]; then
                echo "  (peer $peer skipped)"
                continue
            fi
            eval "ours=\$ms_$t"
            [ -z "$ours" ] && ours=$ms_1
            printf "%-16s %-28s %7s %12.3f %22s %7.2f\n" "section" "$name" "$t" "$ours" \
                "$peer=$pms" "$(echo "$ours $pms" | awk '{ printf "%.2f", $1 / $2 }')"
        done
    fi
done
"$B/bench_section" accuracy
exit 0
