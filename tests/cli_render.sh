#!/bin/sh
# Command-line tests of `anamica render`.  Last line: "N passed, N failed".
B=${1:-build}
A="$B/anamica"
T=$(mktemp -d "${TMPDIR:-/tmp}/anamica-cli-render.XXXXXX")
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL cli_render: $*"; }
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
# Two PNGs with the same pixels (their decompressed IDAT data; other chunks,
# such as the command line in tEXt, may differ).
same_pixels() {
    /usr/bin/python3 -c "
import sys, zlib, struct
def px(p):
    b = open(p, 'rb').read(); p, d = 8, b''
    while p < len(b):
        n, t = struct.unpack('>I4s', b[p:p + 8])
        d += b[p + 8:p + 8 + n] if t == b'IDAT' else b''
        p += 12 + n
    return zlib.decompress(d)
sys.exit(px(sys.argv[1]) != px(sys.argv[2]))" "$1" "$2"
}
expect 0 "$A" render --help
has "$T/out" "usage: anamica render IN"
# --help names every field of both operations (from the table)
for f in mode preset level width window view azimuth elevation roll zoom perspective size step \
    max-error preview cut no-shade depth rehearse entry target cut-size steps show-step delay play \
    output json repeat threads; do
    has "$T/out" "--$f"
done
expect 0 "$A" rehearse --help
for f in entry target cut-size width height steps show-step delay play mode preset level window \
    size cut azimuth \
    output json threads; do
    has "$T/out" "--$f"
done
expect 0 "$A" phantom sphere --size 32 -o "$T/sph.nii"
expect 0 "$A" render "$T/sph.nii" --mode surface --level 0 --size 40x30 --json --repeat 3 \
    -o "$T/s.png"
has "$T/out" '"width": 40, "height": 30'
has "$T/out" '"repeat": 3'
expect 0 "$A" render "$T/sph.nii" --mode mip --size 33x33 --depth "$T/d.png" -o "$T/m.png"
[ -s "$T/m.png" ] && [ -s "$T/d.png" ] && ok || bad "mip outputs missing"
expect 0 "$A" render "$T/sph.nii" --mode surface --level 0 --cut 0:15,0:31,0:31 --az 30 \
    --perspective -o "$T/c.png"
expect 0 "$A" render "$T/sph.nii" --rehearse --level 0 --mode surface --entry 0,-15,0 \
    --target 0,0,0 --cut-size 6x6 --steps 3 --size 24x24 -o "$T/r"
has "$T/out" 'step 3 depth 15.00 mm'
has "$T/out" 'path length 15.00 mm'
[ -s "$T/r_001.png" ] && [ -s "$T/r_003.png" ] && ok || bad "rehearsal frames missing"
# errors
expect 2 "$A" render "$T/sph.nii" -o "$T/x.png"
expect 2 "$A" render "$T/sph.nii" --mode fog -o "$T/x.png"
expect 2 "$A" render "$T/sph.nii" --mode mip --cut 3:1,0:1,0:1 -o "$T/x.png"
expect 2 "$A" render "$T/sph.nii" --preset liver -o "$T/x.png"
expect 1 "$A" render "$T/sph.nii" --rehearse --entry 0,0,0 --target 0,0,0 --cut-size 2x2 -o "$T/r"
expect 1 "$A" render "$T/sph.nii" --rehearse --entry 0,0,0 --target 0,0,900 --cut-size 2x2 -o "$T/r"
# `anamica rehearse` is render --rehearse under its own name
expect 0 "$A" rehearse samples/ch2.nii.gz --entry 0,80,30 --target 0,0,20 --rect 30,30 --steps 2 \
    -o "$T/reh"
[ -s "$T/reh_001.png" ] && [ -s "$T/reh_002.png" ] && ok || bad "rehearse frames missing"
has "$T/out" "step 2 depth"
# one animated PNG when -o ends in .apng: the same frames as the numbered PNGs
R="samples/ch2.nii.gz --entry 0,80,30 --target 0,0,20 --rect 30,30 --steps 3 --size 64x48"
expect 0 "$A" rehearse $R -o "$T/fr"
expect 0 "$A" rehearse $R --delay 250 -o "$T/an.apng"
has "$T/out" "step 3 depth .* $T/an.apng frame 3"
[ -s "$T/an.apng" ] && [ ! -e "$T/an_001.png" ] && [ ! -e "$T/an.apng_001.png" ] && ok \
    || bad "apng: file missing, or numbered frames written"
# stdlib only (PIL may be absent): chunks, CRCs, sequence numbers, inflated pixels
cat >"$T/apng.py" <<'PYEOF'
import struct, sys, zlib
def chunks(path):
    b = open(path, "rb").read()
    assert b[:8] == b"\x89PNG\r\n\x1a\n", "signature"
    p = 8
    while p < len(b):
        n, t = struct.unpack(">I4s", b[p:p + 8])
        d = b[p + 8:p + 8 + n]
        assert zlib.crc32(t + d) == struct.unpack(">I", b[p + 8 + n:p + 12 + n])[0], "crc"
        yield t.decode(), d
        p += 12 + n
def unfilter(raw, w, h, bpp):
    s, out, prev = w * bpp, [], bytearray(w * bpp)
    for y in range(h):
        f, r = raw[y * (s + 1)], bytearray(raw[y * (s + 1) + 1:(y + 1) * (s + 1)])
        for i in range(s):
            a = r[i - bpp] if i >= bpp else 0
            c = prev[i - bpp] if i >= bpp else 0
            u = prev[i]
            if f == 4:
                q = a + u - c
                pa, pb, pc = abs(q - a), abs(q - u), abs(q - c)
                pr = a if pa <= pb and pa <= pc else (u if pb <= pc else c)
            else:
                pr = [0, a, u, (a + u) // 2][f]
            r[i] = (r[i] + pr) & 255
        out.append(bytes(r))
        prev = r
    return b"".join(out)
def frames(path):
    fr, seq, order, info = [], [], [], {}
    for t, d in chunks(path):
        order.append(t)
        if t == "IHDR":
            w, h, _, ct = struct.unpack(">IIBB", d[:10])
            info.update(w=w, h=h, bpp=3 if ct == 2 else 1)
        elif t == "acTL":
            info["n"], info["plays"] = struct.unpack(">II", d)
        elif t == "fcTL":
            seq.append(struct.unpack(">I", d[:4])[0])
            info["delay"] = struct.unpack(">HH", d[20:24])
            fr.append(b"")
        elif t in ("IDAT", "fdAT"):
            if t == "fdAT":
                seq.append(struct.unpack(">I", d[:4])[0])
                d = d[4:]
            if not fr:
                fr.append(b"")
            fr[-1] += d
    pix = [unfilter(zlib.decompress(z), info["w"], info["h"], info["bpp"]) for z in fr]
    return pix, seq, order, info
pix, seq, order, info = frames(sys.argv[1])
assert seq == list(range(len(seq))), "sequence numbers %s" % seq
assert order[0] == "IHDR" and order[1] == "acTL" and order[-1] == "IEND", order
assert order.index("fcTL") < order.index("IDAT"), order
assert info["n"] == len(pix) and info["plays"] == 0, info
assert info["delay"] == (250, 1000), info["delay"]
for k, path in enumerate(sys.argv[2:]):
    one, _, _, i1 = frames(path)
    assert (i1["w"], i1["h"]) == (info["w"], info["h"]) == (64, 48)
    assert one[0] == pix[k], "frame %d differs from %s" % (k + 1, path)
try:
    from PIL import Image
    im = Image.open(sys.argv[1])
    assert getattr(im, "n_frames", 1) == len(pix), "PIL frames"
except ImportError:
    pass
print("frames", len(pix))
PYEOF
if /usr/bin/python3 "$T/apng.py" "$T/an.apng" "$T/fr_001.png" "$T/fr_002.png" "$T/fr_003.png" \
    >"$T/py" 2>&1; then ok; else bad "apng check: $(tail -c 300 "$T/py")"; fi
has "$T/py" "frames 3"
expect 0 "$A" render $R --rehearse --json -o "$T/j.apng"
has "$T/out" '"index": 3'
has "$T/out" '"delay_ms": 500'
# a failed rehearsal leaves no animation behind
expect 1 "$A" rehearse samples/ch2.nii.gz --entry 0,0,0 --target 0,0,0 --rect 2,2 -o "$T/z.apng"
[ ! -e "$T/z.apng" ] && ok || bad "failed rehearsal left z.apng"
expect 2 "$A" rehearse $R --delay 70000 -o "$T/d.apng"
expect 2 "$A" render "$T/sph.nii" --mode mip --delay 100 -o "$T/x.png"
expect 2 "$A" rehearse $R --play -o "$T/p.apng"
has "$T/err" "needs standard output to be a terminal"
expect 2 "$A" rehearse $R --play --json -o "$T/p.apng"
# --play on a terminal (a pty from script(1)): frames redrawn in place
if command -v script >/dev/null 2>&1; then
    TERM=xterm-256color script -qec "$A rehearse $R --play --delay 1 -o $T/p" /dev/null \
        </dev/null >"$T/play" 2>&1
    has "$T/play" "step 3 depth [0-9.]* mm  (3/3)"
    [ -s "$T/p_003.png" ] && ok || bad "--play: frames missing"
    n=$(/usr/bin/python3 -c "import sys; print(open(sys.argv[1], 'rb').read().count(b'\x1b8'))" \
        "$T/play")
    [ "$n" = 4 ] && ok || bad "--play: $n cursor restores, want 4 (3 frames + the end)"
fi
# --max-error: the step from an error target, measured for the scene
expect 0 "$A" render "$T/sph.nii" --mode surface --level 0 --size 64x64 --max-error 2 --json \
    -o "$T/e2.png"
has "$T/out" '"error_met": true'
s2=$(sed -n 's/.*"step_mm": \([0-9.e+-]*\).*/\1/p' "$T/out")
e2=$(sed -n 's/.*"error_estimate": \([0-9.e+-]*\).*/\1/p' "$T/out")
expect 0 "$A" render "$T/sph.nii" --mode surface --level 0 --size 64x64 --max-error 0.3 --json \
    -o "$T/e3.png"
s3=$(sed -n 's/.*"step_mm": \([0-9.e+-]*\).*/\1/p' "$T/out")
awk -v a="$s2" -v b="$s3" -v e="$e2" 'BEGIN { exit !(b + 0 < a + 0 && e + 0 <= 2) }' && ok ||
    bad "--max-error 0.3 gave step $s3, not below the step $s2 of 2 (estimate $e2)"
expect 0 "$A" render "$T/sph.nii" --mode mip --size 48x48 --max-error 1 --json -o "$T/e4.png"
has "$T/out" '"error_estimate": '
has "$T/out" '"error_curve": \[\['
expect 2 "$A" render "$T/sph.nii" --mode mip --max-error 0 -o "$T/x.png"
expect 2 "$A" render "$T/sph.nii" --mode mip --max-error 1 --step 0.5 -o "$T/x.png"
# values beyond a field's range: exit 2, naming the option
for bad in "--steps 0" "--steps 1001" "--delay -1" "--el 91" "--zoom 0" "--preview 65" \
    "--width 0" "--step 0" "--max-error 256" "--threads 65"; do
    expect 2 "$A" render "$T/sph.nii" --rehearse --entry 0,-15,0 --target 0,0,0 $bad -o "$T/x"
    has "$T/err" "${bad%% *}"
done
for bad in "--steps 0" "--show-step 0" "--delay 65536" "--az 361" "--width 0" "--height 1001"; do
    expect 2 "$A" rehearse "$T/sph.nii" --entry 0,-15,0 --target 0,0,0 $bad -o "$T/x"
    has "$T/err" "${bad%% *}"
done
expect 2 "$A" render "$T/sph.nii" --mode surface --size 0x10 -o "$T/x.png"
has "$T/err" "--size"
expect 2 "$A" rehearse "$T/sph.nii" --entry 0,-15,0 --target 0,0,0 --cut-size 6 -o "$T/x"
has "$T/err" "--cut-size"
expect 2 "$A" rehearse "$T/sph.nii" --entry 0,-15,0 --target 0,0,0 --steps 3 --show-step 4 \
    -o "$T/x.png"
# one step alone (what the viewer shows): the same picture as that numbered frame
expect 0 "$A" rehearse "$T/sph.nii" --level 0 --entry 0,-15,0 --target 0,0,0 --cut-size 6x6 \
    --steps 3 --show-step 3 --size 24x24 -o "$T/r3.png"
cmp -s "$T/r3.png" "$T/r_003.png" 2>/dev/null || same_pixels "$T/r3.png" "$T/r_003.png" && ok \
    || bad "--show-step 3 differs from frame 3"
# several cut blocks joined by ';'
expect 0 "$A" render "$T/sph.nii" --mode surface --level 0 --cut "0:15,0:31,0:31;16:31,0:8,0:8" \
    --json -o "$T/c2.png"
has "$T/out" '"cuts": 2'
# --cut again adds a block (OPF_MULTI): the same picture as the blocks joined by ';'
expect 0 "$A" render "$T/sph.nii" --mode surface --level 0 --cut 0:15,0:31,0:31 \
    --cut 16:31,0:8,0:8 --json -o "$T/c3.png"
has "$T/out" '"cuts": 2'
same_pixels "$T/c2.png" "$T/c3.png" && ok \
    || bad "--cut A --cut B differs from --cut 'A;B'"
# any other option given twice is refused, not silently the last
expect 2 "$A" render "$T/sph.nii" --mode surface --level 0 --az 10 --azimuth 20 -o "$T/x.png"
has "$T/err" "--azimuth given twice"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
