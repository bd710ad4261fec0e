#!/bin/sh
# Command-line tests of `anamica iso`.  Last line: "N passed, N failed".
B=${1:-build}
A="$B/anamica"
S=samples
T=$(mktemp -d "${TMPDIR:-/tmp}/anamica-cli-iso.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL cli_iso: $*"; }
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

expect 0 "$A" iso --help
has "$T/out" "usage: anamica iso IN"
for f in --level --box --step --mesh --render --az --el --size --json --repeat --threads; do
    has "$T/out" "$f "
done
# a sphere phantom: closed, genus 0, one component, area and volume near 4 pi R^2, 4/3 pi R^3
expect 0 "$A" phantom sphere --size 48 -o "$T/sph.nii"
expect 0 "$A" iso "$T/sph.nii" --level 0 --json --mesh "$T/sph.ply"
has "$T/out" '"closed": true'
has "$T/out" '"manifold": true'
has "$T/out" '"genus": 0'
has "$T/out" '"components": 1,'
has "$T/out" '"degenerate": 0, "duplicate": 0'
# R = 16.8 mm: area 3546.7, volume 19861
awk -F'"area_mm2": ' '{ split($2, a, ","); exit !(a[1] > 3530 && a[1] < 3560) }' "$T/out" \
    && ok || bad "sphere area: $(cat "$T/out")"
awk -F'"volume_mm3": ' '{ split($2, a, ","); exit !(a[1] > 19750 && a[1] < 19900) }' "$T/out" \
    && ok || bad "sphere volume: $(cat "$T/out")"
head -c 3 "$T/sph.ply" | grep -q ply && ok || bad "PLY magic"
# a torus: genus 1
expect 0 "$A" phantom torus --size 40 -o "$T/tor.nii"
expect 0 "$A" iso "$T/tor.nii" --level 0 --json --mesh "$T/tor.stl" --threads 2 --repeat 3
has "$T/out" '"genus": 1'
has "$T/out" '"repeat": 3'
tri=$(sed -n 's/.*"triangles": \([0-9]*\).*/\1/p' "$T/out")
size=$(wc -c < "$T/tor.stl")
[ "$size" -eq $((84 + 50 * tri)) ] && ok || bad "STL size $size for $tri triangles"
# box and step: open at the cut, fewer triangles
expect 0 "$A" iso "$T/sph.nii" --level 0 --json --box 24:47,0:47,0:47
has "$T/out" '"closed": false'
has "$T/out" '"manifold": true'
expect 0 "$A" iso "$T/sph.nii" --level 0 --step 2
has "$T/out" "closed, manifold, consistently oriented"
# level outside the range: an empty mesh, not an error
expect 0 "$A" iso "$T/sph.nii" --level 1000 --json
has "$T/out" '"triangles": 0'
# no level: the default rule (src/alg iso_level_auto), the one the viewer uses
expect 0 "$A" iso "$T/sph.nii" --json
has "$T/out" '"level": -5.0027856'
has "$T/out" '"closed": true'
# usage and input errors; values beyond a field's range name the option
expect 2 "$A" iso "$T/sph.nii" --step 17
has "$T/err" "step"
expect 2 "$A" iso "$T/sph.nii" --el 91 --render "$T/x.png"
has "$T/err" "el"
expect 2 "$A" iso "$T/sph.nii" --level 0 --size 0x10 --render "$T/x.png"
has "$T/err" "size"
expect 2 "$A" iso "$T/sph.nii" --level abc
expect 2 "$A" iso "$T/sph.nii" --level 0 --box 1:2,3
expect 2 "$A" iso "$T/sph.nii" --level 0 --step 0
expect 2 "$A" iso "$T/sph.nii" --level 0 --az 30
expect 1 "$A" iso "$T/sph.nii" --level 0 --box 0:99,0:10,0:10
has "$T/err" "box"
expect 2 "$A" iso "$T/sph.nii" --level 0 --mesh "$T/x.obj"
has "$T/err" "ply or .stl"
expect 1 "$A" iso "$T/missing.nii" --level 0
expect 1 "$A" iso "$T/sph.nii" --level 0 --mesh /nonexistent-dir/x.ply
# rendering at the size asked for
if [ -f "$S/ch2.nii.gz" ]; then
    expect 0 "$A" iso "$S/ch2.nii.gz" --level 40.5 --json --render "$T/head.png" \
        --az 30 --el 10 --size 320x240
    has "$T/out" '"manifold": true'
    has "$T/out" '"degenerate": 0, "duplicate": 0'
    wh=$(od -An -tu1 -j16 -N8 "$T/head.png" \
        | awk '{ printf "%d %d", $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8 }')
    [ "$wh" = "320 240" ] && ok || bad "render size $wh"
fi
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
