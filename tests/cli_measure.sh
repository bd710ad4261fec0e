#!/bin/sh
# Command-line tests of `anamica measure` and `anamica compare`.  Last line: "N passed, N failed".
B=${1:-build}
A="$B/anamica"
S=samples
T=$(mktemp -d "${TMPDIR:-/tmp}/anamica-cli-measure.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL cli_measure: $*"; }
expect() {
    want=$1; shift
    "$@" >"$T/out" 2>"$T/err"
    got=$?
    if [ "$got" -eq "$want" ]; then
        ok
    else
        bad "$* -> exit $got, want $want: $(head -c 300 "$T/err")"
    fi
}
has() {
    if grep -q -- "$2" "$1"; then ok; else bad "$1 lacks '$2': $(head -c 300 "$1")"; fi
}
# num FILE KEY LO HI: the JSON number after "KEY": lies in [LO, HI]
num() {
    awk -v k="\"$2\": " -v lo="$3" -v hi="$4" '{ i = index($0, k); if (!i) exit 1;
        v = substr($0, i + length(k)) + 0; exit !(v >= lo && v <= hi) }' "$1" \
        && ok || bad "$2 not in $3..$4: $(head -c 300 "$1")"
}

expect 0 "$A" measure --help
has "$T/out" "usage: anamica measure area IN"
expect 2 "$A" measure
expect 2 "$A" measure frobnicate x
expect 0 "$A" compare --help
has "$T/out" "turning-function"

expect 0 "$A" phantom sphere --size 48 -o "$T/sph.nii"
# area: the spline through a square's corners is 1.525 times the square
expect 0 "$A" measure area "$T/sph.nii" --bspline '10,10;30,10;30,30;10,30' --json
num "$T/out" area_px2 609.999999 610.000001
num "$T/out" area_mm2 609.999999 610.000001
has "$T/out" '"mask_pixels": '
expect 1 "$A" measure area "$T/sph.nii" --bspline '0,0;10,10;20,0;10,-10;0,0;-10,10;-20,0;-10,-10'
has "$T/err" "crosses itself"
expect 1 "$A" measure area "$T/sph.nii" --bspline '0,0;5,5'
expect 2 "$A" measure area "$T/sph.nii"

# stacked circles of the sphere (R = 16.8 mm, centre index 23.5): 4/3 pi R^3 = 19861.7
awk 'BEGIN { R = 16.8; c = 23.5; pi = atan2(0, -1); printf "{\"axis\": \"z\", \"contours\": [";
    n = 0; for (k = 0; k < 48; k++) { z = k - c; if (R * R - z * z <= 1) continue;
    r = sqrt(R * R - z * z); printf "%s{\"slice\": %d, \"points\": [", n++ ? ", " : "", k;
    for (i = 0; i < 16; i++) printf "%s[%.4f, %.4f]", i ? ", " : "", c + r * cos(2 * pi * i / 16),
    c + r * sin(2 * pi * i / 16); printf "]}" } print "]}" }' >"$T/sph.json"
expect 0 "$A" measure volume "$T/sph.nii" --contours "$T/sph.json" --json --mesh "$T/sph.ply" \
    --threshold 0:100
num "$T/out" volume_mm3 19800 19930
has "$T/out" '"slices": 34, "first_slice": 7, "last_slice": 40'
has "$T/out" '"closed": true, "oriented": true, "genus": 0'
num "$T/out" voxels_in_range 19600 20000
head -c 3 "$T/sph.ply" | grep -q ply && ok || bad "PLY magic"
# a gap of 0.5 mm thins the end slabs
expect 0 "$A" measure volume "$T/sph.nii" --contours "$T/sph.json" --gap 0.5 --json
has "$T/out" '"thickness_mm": 0.5, "gap_mm": 0.5'
expect 2 "$A" measure volume "$T/sph.nii" --contours "$T/sph.json" --gap 1
# broken contour files: named, with the line
P='"points": [[1, 2], [3, 4], [5, 0]]'
printf '{"contours": [\n{"slice": 3, %s},\n{"slice": 5, %s}]}\n' "$P" "$P" >"$T/gap.json"
expect 1 "$A" measure volume "$T/sph.nii" --contours "$T/gap.json"
has "$T/err" "slice 4 has no contour"
printf '{"contours": [\n{"slice": 3, "points": [[1, 2], [3 4]]}]}\n' >"$T/bad.json"
expect 1 "$A" measure volume "$T/sph.nii" --contours "$T/bad.json"
has "$T/err" "bad.json: line 2: a point is \[x, y\]"
printf '{"contours": []}' >"$T/empty.json"
expect 1 "$A" measure volume "$T/sph.nii" --contours "$T/empty.json"
has "$T/err" "no contours"
printf '{"axis": "w", "contours": []}' >"$T/axis.json"
expect 1 "$A" measure volume "$T/sph.nii" --contours "$T/axis.json"
printf '{"contours": [{"slice": 99, "points": [[1, 2], [3, 4], [5, 0]]}]}' >"$T/out.json"
expect 1 "$A" measure volume "$T/sph.nii" --contours "$T/out.json"
has "$T/err" "slice 99 is outside"
expect 1 "$A" measure volume "$T/sph.nii" --contours "$T/missing.json"

# voxels of the sphere phantom
expect 0 "$A" measure voxels "$T/sph.nii" --threshold 0:100 --json
has "$T/out" '"voxels": 19760'
# distance and angle (the phantom has 1 mm voxels)
expect 0 "$A" measure distance "$T/sph.nii" --from 0,0,0 --to 3,4,12 --json
num "$T/out" distance_mm 12.9999999 13.0000001
expect 0 "$A" measure angle "$T/sph.nii" --at 1,1,1 --a 5,1,1 --b 1,1,-7 --json
num "$T/out" angle_deg 89.9999999 90.0000001
expect 1 "$A" measure angle "$T/sph.nii" --at 1,1,1 --a 1,1,1 --b 1,2,1
expect 2 "$A" measure distance "$T/sph.nii" --from 1,2 --to 3,4,5
# points in patient mm say so (the viewer's journal lines): --from-ras, --at-ras ...
expect 0 "$A" phantom sphere --size 16 --spacing 2 -o "$T/sph2.nii"
expect 0 "$A" measure distance "$T/sph2.nii" --from 0,0,0 --to 3,4,12 --json
num "$T/out" distance_mm 25.9999999 26.0000001
expect 0 "$A" measure distance "$T/sph2.nii" --from 0,0,0 --to 3,4,12 --ras --json
num "$T/out" distance_mm 12.9999999 13.0000001
expect 0 "$A" measure distance "$T/sph2.nii" --from-ras 0,0,0 --to-ras 3,4,12 --json
num "$T/out" distance_mm 12.9999999 13.0000001
has "$T/out" '"to_ras": \[3, 4, 12\]'
expect 0 "$A" measure angle "$T/sph2.nii" --at-ras 1,1,1 --a-ras 5,1,1 --b-ras 1,2,2 --json
num "$T/out" angle_deg 89.9999999 90.0000001
expect 2 "$A" measure distance "$T/sph2.nii" --from 0,0,0 --from-ras 0,0,0 --to 1,1,1
has "$T/err" "not both"
expect 2 "$A" measure angle "$T/sph2.nii" --at 1,1,1 --a 5,1,1
has "$T/err" "\-\-b-ras"

# every measure: --help names each field; a value beyond a field's range exits 2 naming it
for m in "area bspline" "volume contours gap threshold mesh render az el size" \
    "voxels threshold" "distance from to ras from-ras to-ras" \
    "angle at a b ras at-ras a-ras b-ras"; do
    set -- $m
    sub=$1
    shift
    expect 0 "$A" measure "$sub" --help
    has "$T/out" "usage: anamica measure $sub"
    for f in "$@"; do has "$T/out" " --$f "; done
done
expect 2 "$A" measure area "$T/sph.nii" --bspline '1,1;2e6,1;3,3'
has "$T/err" "\-\-bspline"
expect 2 "$A" measure volume "$T/sph.nii" --contours "$T/sph.json" --gap 5000
has "$T/err" "\-\-gap"
expect 2 "$A" measure volume "$T/sph.nii" --contours "$T/sph.json" --render "$T/r.png" --el 91
has "$T/err" "\-\-el"
expect 2 "$A" measure voxels "$T/sph.nii" --threshold 0:1e31
has "$T/err" "\-\-threshold"
expect 2 "$A" measure voxels "$T/sph.nii"
expect 2 "$A" measure distance "$T/sph.nii" --from 0,0,0 --to 0,0,2e6
has "$T/err" "\-\-to"
expect 2 "$A" measure angle "$T/sph.nii" --at 0,0,0 --a 1,0,0 --b-ras 0,0,2e7
has "$T/err" "\-\-b-ras"
# the lofted surface drawn, with the mesh written (-o is --mesh)
expect 0 "$A" measure volume "$T/sph.nii" --contours "$T/sph.json" --render "$T/r.png" \
    -o "$T/sph.stl" --az 30 --el 20
has "$T/out" "volume 19"
has "$T/out" "16128 triangles"
head -c 8 "$T/r.png" | grep -q PNG && ok || bad "render PNG"
[ -s "$T/sph.stl" ] && ok || bad "STL written"

# compare: a region against itself is 0, different tissue is not similar
if [ -f "$S/ch2.nii.gz" ]; then
    expect 0 "$A" compare "$S/ch2.nii.gz" --roi1 rect:60,80,75,95 --roi2 rect:60,80,75,95 \
        --index 100 --json
    num "$T/out" metric 0 0.000001
    has "$T/out" '"similar": true'
    # two white-matter patches: similar; white matter against the background: not
    expect 0 "$A" compare "$S/ch2.nii.gz" --roi1 rect:60,80,75,95 --rect2 100,80,115,95 \
        --index 100 --json
    num "$T/out" metric 0.05 0.3
    expect 0 "$A" compare "$S/ch2.nii.gz" "$S/ch2.nii.gz" --roi1 rect:60,80,75,95 \
        --roi2 rect:20,20,40,40 --index 100 --json -o "$T/cmp.png"
    num "$T/out" metric 0.5 1
    has "$T/out" '"similar": false'
    head -c 4 "$T/cmp.png" | grep -q PNG && ok || bad "compare plot PNG"
    # the traced left lateral ventricle (tests/data/meas)
    expect 0 "$A" measure volume "$S/ch2.nii.gz" --contours tests/data/meas/ch2_ventricle.json \
        --threshold 0:44.5 --json
    num "$T/out" volume_mm3 3400 3700
    num "$T/out" voxels_in_range 3200 3600
fi
expect 2 "$A" compare "$T/sph.nii" --roi1 rect:1,1,5,5
expect 2 "$A" compare "$T/sph.nii" --roi1 box:1,1,5,5 --roi2 rect:1,1,5,5
expect 1 "$A" compare "$T/sph.nii" --roi1 rect:1,1,5,5 --roi2 circle:500,500,3
# every field in --help; out-of-range values and a ROI given twice exit 2 naming the option
expect 0 "$A" compare --help
for f in --roi1 --roi2 --rect1 --rect2 --circle1 --circle2 --poly1 --poly2 --bspline1 \
    --bspline2 --bins --index2 --plot-size; do
    has "$T/out" "$f "
done
expect 2 "$A" compare "$T/sph.nii" --roi1 rect:1,1,5,5 --roi2 rect:1,1,5,5 --bins 5000
has "$T/err" "--bins"
expect 2 "$A" compare "$T/sph.nii" --roi1 rect:1,1,5,5 --roi2 rect:1,1,5,5 --index2 70000
has "$T/err" "--index2"
expect 2 "$A" compare "$T/sph.nii" --roi1 rect:1,1,5,5 --rect1 1,1,5,5 --roi2 rect:1,1,5,5
has "$T/err" "--rect1"
# a slice against itself (--index2), a polygon in the old X,Y;X,Y spelling; text output
expect 0 "$A" compare "$T/sph.nii" --poly1 '8,8;40,8;40,40;8,40' --roi2 rect:8,8,39,39 \
    --index 20 --index2 20 --json
num "$T/out" metric 0 0.000001
has "$T/out" '"roi1": {"kind": "polygon"'
expect 0 "$A" compare "$T/sph.nii" --roi1 rect:8,8,40,40 --roi2 rect:0,0,10,10 --bins 8
has "$T/out" "^# metric [0-9.]*: [a-z]* (below 0.5 is similar)"
has "$T/out" "^# bin_lo bin_hi y y2"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
