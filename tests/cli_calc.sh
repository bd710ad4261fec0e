#!/bin/sh
# Command-line tests of calc, window and roi: run build/anamica on the samples
# and on bad input, check exit status, messages and outputs.
# Last line: "N passed, N failed".
B=${1:-build}
A="$B/anamica"
S=samples
T=$(mktemp -d "${TMPDIR:-/tmp}/anamica-cli-calc.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL cli_calc: $*"; }

# expect STATUS CMD...: runs CMD, checks its exit status; output in $T/out, $T/err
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
# has FILE TEXT: FILE contains TEXT (fixed string)
has() {
    if grep -q -F -- "$2" "$1"; then ok; else bad "$1 lacks '$2': $(head -c 300 "$1")"; fi
}
png_size() {
    od -An -tu1 -j16 -N8 "$1" \
        | awk '{ printf "%d %d\n", $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8 }'
}
is_png() {
    if [ "$(head -c 4 "$1" | od -An -c | tr -d ' ')" = "211PNG" ]; then
        ok
    else
        bad "$1: not a PNG"
    fi
}

CT=$S/CT_small.dcm
# --- calc ---
expect 0 "$A" calc --help
has "$T/out" "sobel(a)"
expect 0 "$A" calc 'b = a + sobel(a)' a=$CT -o "$T/b.png" --json
is_png "$T/b.png"
[ "$(png_size "$T/b.png")" = "128 128" ] && ok || bad "calc png size $(png_size "$T/b.png")"
has "$T/out" '"output": "b"'
has "$T/out" '"width": 128, "height": 128'
has "$T/out" '"repeat": 1, "seconds": '
expect 0 "$A" calc 'b = a + sobel(a)' a=$CT -o "$T/b.mha" --repeat 5 --json
has "$T/out" '"repeat": 5'
# the float output reads back with the same size
expect 0 "$A" info "$T/b.mha" --json
has "$T/out" '"dims": [128, 128, 1]'
# a - a is exactly 0 everywhere
expect 0 "$A" calc 'a - a' a=$CT -o "$T/z.mha" --json
has "$T/out" '"range": [0, 0]'
# two inputs; slices of a volume with --axis/--index
expect 0 "$A" calc 'd = (x - y) / 2' x=$S/stent.nii.gz y=$S/stent.nii.gz --axis axial --index 100 \
    -o "$T/d.png" --json
has "$T/out" '"range": [0, 0]'
expect 0 "$A" calc 'r = clamp(gauss(a, 1.5), 0, 200) + laplace(a, 8)' a=$CT -o "$T/r.png"
expect 0 "$A" calc 'b = a + sobel(a)' a=$CT --window -200:600 -o "$T/w.png" --json
has "$T/out" '"window": [-200, 600]'
# errors
expect 2 "$A" calc 'b = gauss(a, 2' a=$CT -o "$T/x.png"
has "$T/err" "calc: column 15: expected ')' after the arguments of gauss"
expect 2 "$A" calc 'b = a + c' a=$CT -o "$T/x.png"
has "$T/err" "calc: column 9: unknown image 'c' (known: a)"
expect 1 "$A" calc 'b = a + c' a=$CT c=$S/MR_small.dcm -o "$T/x.png"
has "$T/err" "'+' needs images of the same size, got a 128x128 image and a 64x64 image"
expect 2 "$A" calc 'b = a' a=$CT a=$CT -o "$T/x.png"
has "$T/err" "given twice"
expect 2 "$A" calc 'b = a' sobel=$CT -o "$T/x.png"
has "$T/err" "'sobel' cannot name an image"
expect 2 "$A" calc 'b = a' $CT -o "$T/x.png"
has "$T/err" "is not NAME=IN"
expect 2 "$A" calc 'b = a' a=$CT
has "$T/err" "no output given"
expect 2 "$A" calc 'b = a' a=$CT -o "$T/x.png" --repeat 0
expect 1 "$A" calc 'b = a' a=$T/missing.nii -o "$T/x.png"
expect 2 "$A" calc 'b = 1 + 2' a=$CT -o "$T/x.png"
has "$T/err" "the result is a number"
# --expr (the viewer's field) instead of the first argument; one starting with '-'
expect 0 "$A" calc --expr 'a - a' a=$CT -o "$T/z.mha" --json
has "$T/out" '"range": [0, 0]'
expect 0 "$A" calc --expr '-a' a=$CT -o "$T/n.mha" --json
has "$T/out" '"range": [-1167, 896]'
has "$T/out" '"expression": "-a"'
expect 2 "$A" calc --expr 'b = a' 'b = a' a=$CT -o "$T/x.png"
has "$T/err" "is not NAME=IN"
if [ ! -e "$T/x.png" ]; then ok; else bad "a failed calc wrote its output"; fi

# --- window ---
expect 0 "$A" window --help
expect 0 "$A" window $CT --range 0:200 -o "$T/win.mha" --json
has "$T/out" '"kept": '
expect 0 "$A" info "$T/win.mha" --json
has "$T/out" '"range": [0, 255]'
expect 0 "$A" window $CT --range 0:200 --outside -o "$T/wout.png"
is_png "$T/wout.png"
expect 2 "$A" window $CT --range 200:0 -o "$T/x.png"
has "$T/err" "LO < HI"
expect 1 "$A" window $CT --range 90000:100000 -o "$T/x.png"
has "$T/err" "no pixel lies inside the window 90000:100000"
expect 2 "$A" window $CT -o "$T/x.png"

# --- roi ---
expect 0 "$A" roi --help
expect 0 "$A" roi $CT --rect 10,20,19,24 --crop -o "$T/rc.png" --json
has "$T/out" '"width": 10, "height": 5'
has "$T/out" '"pixels": 50, "box": [10, 20, 19, 24]'
[ "$(png_size "$T/rc.png")" = "10 5" ] && ok || bad "roi crop png size $(png_size "$T/rc.png")"
expect 0 "$A" roi $CT --circle 64,64,2 -o "$T/c.png" --json
has "$T/out" '"pixels": 13'
expect 0 "$A" roi $CT --circle 64,64,30 --outside -o "$T/co.png" --json
has "$T/out" '"outside": true'
expect 0 "$A" roi $CT --poly '0,0;4,0;4,4;0,4' --crop -o "$T/p.mha" --json
has "$T/out" '"pixels": 16, "box": [0, 0, 3, 3]'
has "$T/out" '"self_intersecting": false'
expect 0 "$A" roi $CT --poly '20,20;110,20;20,110;110,110' -o "$T/bow.png" --json
has "$T/out" '"self_intersecting": true'
expect 0 "$A" roi $CT --bspline '30,30;100,40;90,100;40,90' --crop -o "$T/bs.png" --json
has "$T/out" '"kind": "b-spline"'
expect 0 "$A" roi $S/stent.nii.gz --axis coronal --index 64 --circle 64,128,40 -o "$T/st.png"
expect 1 "$A" roi $CT --circle 300,300,5 -o "$T/x.png"
has "$T/err" "no pixel centre of the 128x128 image lies inside the circle"
expect 1 "$A" roi $CT --poly '0,0;5,5' -o "$T/x.png"
has "$T/err" "a polygon needs at least 3 points, got 2"
expect 1 "$A" roi $CT --poly '0,0;5,5;10,10' -o "$T/x.png"
has "$T/err" "lie on one line"
expect 1 "$A" roi $CT --bspline '10,10;50,50;50,10;10,50' -o "$T/x.png"
has "$T/err" "crosses itself"
expect 2 "$A" roi $CT --rect 1,2,3 -o "$T/x.png"
has "$T/err" "--rect takes X0,Y0,X1,Y1"
expect 2 "$A" roi $CT --rect 1,2,3,4 --circle 1,1,1 -o "$T/x.png"
has "$T/err" "give one ROI"
expect 2 "$A" roi $CT -o "$T/x.png"
has "$T/err" "no ROI given"
# --region SHAPE:NUMBERS, the spelling the viewer's journal writes, gives the same
expect 0 "$A" roi $CT --rect 10,20,19,24 --crop -o "$T/rc1.mha"
expect 0 "$A" roi $CT --region rect:10,20,19,24 --crop -o "$T/rc2.mha" --json
has "$T/out" '"pixels": 50, "box": [10, 20, 19, 24]'
cmp -s "$T/rc1.mha" "$T/rc2.mha" && ok || bad "roi --region rect differs from --rect"
expect 0 "$A" roi $CT --region circle:64,64,2 --shape circle -o "$T/c.png" --json
has "$T/out" '"pixels": 13'
expect 0 "$A" roi $CT --region poly:0,0,4,0,4,4,0,4 --crop -o "$T/p.mha" --json
has "$T/out" '"pixels": 16, "box": [0, 0, 3, 3]'
expect 2 "$A" roi $CT --region circle:64,64,2 --shape rect -o "$T/x.png"
has "$T/err" "--shape rect but --region is a circle"
expect 2 "$A" roi $CT --region rect:1,2,3 -o "$T/x.png"
has "$T/err" "--region rect takes X0,Y0,X1,Y1"
expect 2 "$A" roi $CT --region star:1,2,3 -o "$T/x.png"
has "$T/err" "--region 'star:1,2,3' is not SHAPE:NUMBERS"
expect 2 "$A" roi $CT --region rect:1,2,3,4 --rect 1,2,3,4 -o "$T/x.png"
has "$T/err" "give one ROI"
expect 2 "$A" roi $CT --rect 1,2,3,4 --outside no -o "$T/x.png"   # a flag takes no value

# each op's --help names its fields; a value beyond a field's range exits 2 naming it
help_names() {
    c=$1; shift
    expect 0 "$A" $c --help
    for f in "$@"; do has "$T/out" "--$f"; done
}
help_names calc expr axis index window repeat output
help_names window range outside output repeat
help_names roi region shape rect poly circle bspline outside crop window
expect 2 "$A" window $CT --range 0:1e31 -o "$T/x.png"
has "$T/err" "--range '0:1e31' is out of range"
expect 2 "$A" roi $S/stent.nii.gz --index 70000 --rect 1,2,3,4 -o "$T/x.png"
has "$T/err" "--index '70000' is out of range"
expect 2 "$A" calc 'b = a' a=$S/stent.nii.gz --index 70000 -o "$T/x.png"
has "$T/err" "--index '70000' is out of range"
expect 2 "$A" calc 'b = a' a=$CT --repeat 100001 -o "$T/x.png"
has "$T/err" "--repeat '100001' is out of range"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
