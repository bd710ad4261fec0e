#!/bin/sh
# Command-line tests of the 2-D image commands (filter, equalize, zoom,
# rotate, probe, profile, hist) on the samples and on bad input.
# Last line: "N passed, N failed".
B=${1:-build}
A="$B/anamica"
S=samples
T=$(mktemp -d "${TMPDIR:-/tmp}/anamica-cli-img.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL cli_img: $*"; }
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

# every filter on a CT slice and an MRI volume slice, PNG and float outputs
for op in gaussian lowpass invgauss highpass sobel laplacian; do
    expect 0 "$A" filter $S/CT_small.dcm --op $op -o "$T/f.png"
    is_png "$T/f.png"
    expect 0 "$A" filter $S/ch2.nii.gz --axis coronal --index 100 --op $op -o "$T/f.mha" --json
    has "$T/out" "\"op\": \"$op\", \"width\": 181, \"height\": 181"
done
[ "$(png_size "$T/f.png")" = "128 128" ] && ok || bad "filter png size $(png_size "$T/f.png")"
expect 0 "$A" filter $S/CT_small.dcm --op sobel --component x --json --repeat 5 --threads 2
has "$T/out" '"threads": 2'
has "$T/out" '"repeat": 5, "seconds": '
has "$T/out" '"spacing": \[0.661468, 0.661468\]'
expect 0 "$A" filter $S/CT_small.dcm --op laplacian --neighbours 8 --json
expect 0 "$A" filter $S/CT_small.dcm --op gaussian --sigma 0 --json
has "$T/out" '"min": -896, "max": 1167'
expect 0 "$A" filter $S/FatMRISlice.png --op gaussian --sigma 100000 --json
expect 2 "$A" filter $S/CT_small.dcm --op gaussian --sigma 200000 --json
expect 2 "$A" filter $S/CT_small.dcm --op lowpass --size 4 -o "$T/f.png"
has "$T/err" "odd"
expect 2 "$A" filter $S/CT_small.dcm --op blur -o "$T/f.png"
expect 2 "$A" filter $S/CT_small.dcm --op sobel --component z -o "$T/f.png"
expect 2 "$A" filter $S/CT_small.dcm --op laplacian --neighbours 6 -o "$T/f.png"
expect 2 "$A" filter $S/CT_small.dcm --op sobel
expect 1 "$A" filter $S/no-such-file.nii --op sobel -o "$T/f.png"
expect 0 "$A" filter --help
has "$T/out" "replicate"
# the float output keeps the values: a sobel x of it read back
expect 0 "$A" filter $S/CT_small.dcm --op sobel --component x -o "$T/sx.mha"
expect 0 "$A" info "$T/sx.mha" --json
has "$T/out" '"datatype": "float32"'

# equalize
expect 0 "$A" equalize $S/ch2.nii.gz -o "$T/e.png" --json
has "$T/out" '"range": \[0, 171\]'
[ "$(png_size "$T/e.png")" = "181 217" ] && ok || bad "equalize png size"
expect 0 "$A" equalize $S/CT_small.dcm --range -200:300 -o "$T/e.mha"
expect 0 "$A" equalize $S/CT_small.dcm --range 5000:6000 --json   # empty range: a copy
expect 0 "$A" equalize $S/CT_small.dcm --range 40:40 --json       # lo == hi: a copy
expect 2 "$A" equalize $S/CT_small.dcm --range 300:-200 -o "$T/e.png"
has "$T/err" "LO > HI"
expect 2 "$A" equalize $S/CT_small.dcm --range abc -o "$T/e.png"

# zoom and rotate
expect 0 "$A" zoom $S/CT_small.dcm --size 300x200 -o "$T/z.png" --json
[ "$(png_size "$T/z.png")" = "300 200" ] && ok || bad "zoom png size"
has "$T/out" '"width": 300, "height": 200'
expect 2 "$A" zoom $S/CT_small.dcm --size 0x10 -o "$T/z.png"
expect 2 "$A" zoom $S/CT_small.dcm --size 10 -o "$T/z.png"
expect 0 "$A" rotate $S/ch2.nii.gz --quarter-turns 1 -o "$T/r.png" --json
[ "$(png_size "$T/r.png")" = "217 181" ] && ok || bad "rotate png size"
has "$T/out" '"top": "L"'
expect 0 "$A" rotate $S/ch2.nii.gz --quarter-turns -1 -o "$T/r.png" --json
has "$T/out" '"top": "R"'
expect 0 "$A" rotate $S/ch2.nii.gz --quarter-turns 6 -o "$T/r.png" --json
has "$T/out" '"quarter_turns": 2'
expect 2 "$A" rotate $S/ch2.nii.gz --quarter-turns 1.5 -o "$T/r.png"
expect 0 "$A" rotate $S/ch2.nii.gz -o "$T/r.png" --json     # the default: one quarter turn
has "$T/out" '"quarter_turns": 1'

# each op's --help names its fields; a value beyond a field's range exits 2 naming it
help_names() {
    c=$1; shift
    expect 0 "$A" $c --help
    for f in "$@"; do has "$T/out" "--$f"; done
}
help_names equalize range window repeat
help_names zoom size window repeat
help_names rotate quarter-turns window repeat no-labels
expect 2 "$A" equalize $S/CT_small.dcm --range 0:1e31 --json
has "$T/err" "--range '0:1e31' is out of range"
expect 2 "$A" zoom $S/CT_small.dcm --size 70000x10 --json
has "$T/err" "--size '70000x10' is not WxH with sides 1 .. 65535"
expect 2 "$A" rotate $S/ch2.nii.gz --quarter-turns 1001 --json
has "$T/err" "--quarter-turns '1001' is out of range"
expect 2 "$A" zoom $S/CT_small.dcm --size 10x10 --repeat 0 --json
has "$T/err" "--repeat"

# probe
expect 0 "$A" probe $S/CT_small.dcm --at 64,64 --json
has "$T/out" '"value": 904'
has "$T/out" '"per": "mm"'
expect 0 "$A" probe $S/FatMRISlice.png --at 0,0
has "$T/out" "value"
expect 1 "$A" probe $S/CT_small.dcm --at 128,3 --json
has "$T/err" "outside the 128x128 image"
expect 2 "$A" probe $S/CT_small.dcm --at 3 --json

# profile
expect 0 "$A" profile $S/CT_small.dcm --from 10,64 --to 118,64 --json
has "$T/out" '"length": 71.43854'
has "$T/out" '"samples": 109'
has "$T/out" '"unit": "mm"'
expect 0 "$A" profile $S/CT_small.dcm --from -5,64 --to 10,64 --samples 4 --json
has "$T/out" '"y": \[null'
expect 0 "$A" profile $S/CT_small.dcm --from 10,64 --to 118,64 -o "$T/p.png"
[ "$(png_size "$T/p.png")" = "480 320" ] && ok || bad "profile plot size"
expect 0 "$A" profile $S/CT_small.dcm --from 10,64 --to 118,64 --plot-size 240x160 -o "$T/p.png"
[ "$(png_size "$T/p.png")" = "240 160" ] && ok || bad "profile small plot size"
expect 0 "$A" profile $S/CT_small.dcm --from 10,64 --to 20,64
has "$T/out" "# x y (x: distance (mm); y: intensity)"
expect 2 "$A" profile $S/CT_small.dcm --from 10 --to 20,64
expect 1 "$A" profile $S/CT_small.dcm --from 10,64 --to 20,64 --plot-size 50x20 -o "$T/p.png"

# hist
expect 0 "$A" hist $S/CT_small.dcm --bins 8 --json
has "$T/out" '"bins": 8, "pixels": 16384'
has "$T/out" '"range": \[-896, 1167\]'
expect 0 "$A" hist $S/CT_small.dcm --bins 4 --range -1000:1000 --rect 0,0,9,9 --json
has "$T/out" '"pixels": 100'
expect 0 "$A" hist $S/ch2.nii.gz --bins 256 --log -o "$T/h.png"
is_png "$T/h.png"
expect 0 "$A" hist $S/CT_small.dcm
has "$T/out" "# bin_lo bin_hi y (x: intensity; y: pixels)"
expect 1 "$A" hist $S/CT_small.dcm --rect 200,200,300,300 --json
has "$T/err" "outside the 128x128 image"
expect 2 "$A" hist $S/CT_small.dcm --bins 0 --json
expect 2 "$A" hist $S/CT_small.dcm --range 5:1 --json
expect 2 "$A" hist $S/CT_small.dcm -o "$T/h.txt"

# each field in --help; a value beyond a field's range exits 2 naming the option
helps() {
    c=$1; shift
    expect 0 "$A" $c --help
    for f in "$@"; do has "$T/out" "$f "; done
}
helps probe --at
helps profile --from --to --samples --plot-size
helps hist --bins --range --region --rect --log --plot-size
expect 2 "$A" probe $S/CT_small.dcm --at 70000,1
has "$T/err" "--at"
expect 2 "$A" probe $S/CT_small.dcm --at 1.5,2
has "$T/err" "--at"
expect 2 "$A" profile $S/CT_small.dcm --from 10,64 --to 2e6,64
has "$T/err" "--to"
expect 2 "$A" profile $S/CT_small.dcm --from 10,64 --to 20,64 --samples 1
has "$T/err" "--samples"
expect 2 "$A" hist $S/CT_small.dcm --bins 2000000
has "$T/err" "--bins"
expect 2 "$A" hist $S/CT_small.dcm --range 0:1e31
has "$T/err" "--range"
expect 2 "$A" hist $S/CT_small.dcm --rect 1,2,3
has "$T/err" "--rect"
expect 2 "$A" profile $S/CT_small.dcm --from 10,64 --to 20,64 --plot-size 20 -o "$T/p.png"
has "$T/err" "--plot-size"
# --region (the viewer's spelling) is the same rectangle as --rect; any shape
expect 0 "$A" hist $S/CT_small.dcm --bins 4 --range -1000:1000 --region rect:0,0,9,9 --json
has "$T/out" '"pixels": 100'
expect 0 "$A" hist $S/CT_small.dcm --region circle:64,64,2 --json
has "$T/out" '"pixels": 13'
expect 2 "$A" hist $S/CT_small.dcm --region rect:0,0,9,9 --rect 0,0,9,9
has "$T/err" "--rect"
# the text columns hold the values of --json
expect 0 "$A" hist $S/CT_small.dcm --bins 2 --range 0:2000
has "$T/out" "^0 1000 "

for c in filter equalize zoom rotate probe profile hist; do
    expect 0 "$A" $c --help
    has "$T/out" "usage: anamica $c"
done

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
