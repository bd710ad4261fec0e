#!/bin/sh
# Drives the TUI in tmux (send-keys, capture-pane) with --graphics none and
# checks the screen text and the files it writes.  Last line: N passed, N failed.
B=${1:-build}
A="$(pwd)/$B/anamica"
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL tui: $*"; }
# Never a silent pass: without tmux the suite cannot run, which is a failure.
if ! command -v tmux >/dev/null 2>&1; then
    echo "FAIL tui: tmux not installed (sh .ci/deps test installs it; make check does)"
    echo "0 passed, 1 failed"
    exit 1
fi
# A tmux server of its own, kept up between sessions (exit-empty off): on a
# shared server, or one that exits with its last session, a kill-session
# followed by new-session can meet a server going down ("server exited
# unexpectedly", then every check of that session fails).
T=$(mktemp -d "${TMPDIR:-/tmp}/anamica-tui.XXXXXX")
tmux() { command tmux -S "$T/tmux.socket" "$@"; }
tmux start-server \; set-option -s exit-empty off
S="anamica-test-$$"
trap 'tmux kill-server 2>/dev/null; rm -rf "$T"' EXIT
screen() { tmux capture-pane -p -t "$S"; }
# waitfor TEXT: polls the screen up to 10 s
waitfor() {
    i=0
    while [ $i -lt 100 ]; do
        if screen | grep -q -- "$1"; then return 0; fi
        sleep 0.1
        i=$((i + 1))
    done
    return 1
}
check() { if waitfor "$1"; then ok; else bad "screen lacks '$1'"; screen | head -40; fi; }
# waitlog FILE PATTERN: polls a file up to 10 s for a line matching PATTERN
waitlog() {
    i=0
    while [ $i -lt 100 ]; do
        if grep -q -- "$2" "$1" 2>/dev/null; then return 0; fi
        sleep 0.1
        i=$((i + 1))
    done
    return 1
}
# lineof FILE PATTERN: number of the first line matching PATTERN (empty when none)
lineof() { grep -n -- "$2" "$1" | head -1 | cut -d: -f1; }
keys() { tmux send-keys -t "$S" "$@"; sleep 0.3; }
# the viewer on the sample, text only; each session adds its options
VIEW="$A view samples/ch2.nii.gz --graphics none"

cd "$T" || exit 1
cp -r "$OLDPWD/samples" .
tmux new-session -d -s "$S" -c "$T" -x 160 -y 48 "$VIEW --journal $T/journal.txt; sleep 30"
check "axial 90/180"
check "coronal 108/216"
check "sagittal 90/180"
check "voxel 90,108,90"
keys Right Right Up   # axial: screen right = patient L (i down), up = A (j up)
check "voxel 88,109,90"
keys PageDown         # the default keymap: pgdn = slice_step by=-1
check "axial 89/180"
keys Tab
keys PageUp
check "coronal 110/216"
# the menu bar: Window > Stow in tray (F10, then the menu's letter)
keys F10
check "File"
keys w
check "Stow in tray"
keys s
check "\[1 coronal\]"
keys 1
if screen | grep -q "\[1 coronal\]"; then bad "coronal still stowed"; else ok; fi
# a dialog form: save the focused view (s in an image window), default name
keys s
check "Save as PNG"
keys Enter
check "saved view.png"
[ -s view.png ] && ok || bad "view.png not written"
# a job: Gaussian of the focused slice through its form, result window, job list
keys g
check "Smoothing"
keys Right Right Right Enter  # sigma: its rule's default, then three steps of 0.5
check "gaussian of coronal"
keys F9
check "done"
check "\[#*\]"
# picking two points and a profile from the menu
keys Tab Tab Tab
keys F10 m
check "Profile along a line"
keys l
check "From"
keys Escape
# an isosurface from the Surface menu, turned with the arrows
keys F10 s
check "Isosurface"
keys i
check "Voxel step"
keys Enter
check "─ [0-9]* isosurface at [0-9.]*"
sleep 0.5
keys Left
check "view azimuth -15"
# two jobs, one cancelled halfway: a big resample, then a wide Gaussian of it
keys Tab
keys F10 i z
check "Size WxH"
keys BSpace BSpace BSpace BSpace BSpace BSpace BSpace 6000x6000 Enter
check "─ [0-9]* zoom"
sleep 0.5
keys g
check "Smoothing"
keys BSpace BSpace BSpace 40 Enter
check "started: [0-9]* filter gaussian"
keys F9
keys x
# (the threaded filter stops within a poll: "cancelling" may be gone already)
check "cancelled: [0-9]* filter gaussian"
check "cancelled \[ *\] .* [0-9]* filter gauss"
# help and quit
keys F1
check "help: joblist keys"
check "x          job_cancel: cancel the selected job"
keys q
sleep 0.5
if tmux capture-pane -p -t "$S" 2>/dev/null | grep -q "axial"; then
    bad "still running after q"
else
    ok
fi
F="anamica filter samples/ch2.nii.gz --axis coronal --index 110 --op gaussian --sigma 1.5"
grep -q "$F -o result1.mha" \
    "$T/journal.txt" && ok || bad "journal lacks the filter command: $(cat "$T/journal.txt")"
grep -q "anamica slice samples/ch2.nii.gz --axis coronal --index 110 -o view.png --window .* --no" \
    "$T/journal.txt" && ok || bad "journal lacks the save command"
# a second session: points, a distance, an oblique section, a curved section
tmux kill-session -t "$S" 2>/dev/null
tmux new-session -d -s "$S" -c "$T" -x 160 -y 48 "ANAMICA_UI_LOG=$T/ui2.log $VIEW; sleep 30"
check "axial 90/180"
keys Enter
check "point 1 placed"
keys S-Right            # shift: ten pixels
keys Enter
check "point 2 placed"
keys F10 m d
check "distance 10.00 mm"
# a mouse click (xterm X10 report: ESC [ M button col+33 row+33) moves the crosshair
tmux send-keys -t "$S" -l "$(printf '\033[M >4')"
sleep 0.4
check "voxel 79,135,90"
keys F10 m r
check "measure_area of axial failed: .*at least 3 points, got 2"
keys S-Down Enter S-Left Enter
keys F10 m r
check "area [0-9.]* mm2"
keys F10 m c
check "compare: metric [0-9.]*: \(similar\|different\)"
keys F10 c o
check "Oblique section"
keys 0,0,1 Enter
check "─ [0-9]* section"
keys Tab
keys F10 c c
check "Curved section"
keys Enter
check "─ [0-9]* section_curve"
# a volume rendering with a cut-away block
keys F10 s r
check "Volume rendering"
keys Enter
check "done: rendering [0-9]* volume rendering surface skin az 0 el 0 ("
# progressive refinement: the preview (1/16 of the rays) is shown first, then
# the full frame of the same view (generation 1)
pv=$(lineof "$T/ui2.log" "vren wid [0-9]* gen 1 preview 4 shown")
fu=$(lineof "$T/ui2.log" "vren wid [0-9]* gen 1 full shown az 0 el 0 ")
st=$(lineof "$T/ui2.log" "vren wid [0-9]* gen 1 start full")
if [ -n "$pv" ] && [ -n "$st" ] && [ -n "$fu" ] && [ "$pv" -lt "$st" ] && [ "$st" -lt "$fu" ]; then
    ok
else
    bad "no preview, then full render in the log: $(grep vren "$T/ui2.log")"
fi
keys c
check "Cut-away block"
keys Enter
check "─ [0-9]* volume rendering surface skin"
# the job list: the first view's preview and full jobs, both done; opening it
# shrinks the rendering's window, which is rendered again at its new size
keys F9
check "─ jobs"
if waitlog "$T/ui2.log" "vren wid [0-9]* resized"; then ok; else bad "no re-render on resize"; fi
nsz=$(sed -n 's/.*resized [0-9]*x[0-9]* -> \([0-9]*x[0-9]*\).*/\1/p' "$T/ui2.log" | tail -1)
if waitlog "$T/ui2.log" "full shown .* $nsz ("; then ok; else bad "no full render at $nsz"; fi
keys F6
check "done .* rendering [0-9]* volume rendering surface skin az 0 el 0 (preview)"
check "done .* rendering [0-9]* volume rendering surface skin az 0 el 0  *│"
keys F6
sleep 1
# orbiting quickly (four keys at once, while the first jobs still make the
# bricks): every outdated view's job is cancelled, only the last view is
# rendered in full, shown and journalled
tmux kill-session -t "$S" 2>/dev/null
tmux new-session -d -s "$S" -c "$T" -x 160 -y 48 \
    "ANAMICA_UI_LOG=$T/ui3.log $VIEW --journal $T/j3.txt; sleep 30"
check "axial 90/180"
keys F10 s r
check "Volume rendering"
tmux send-keys -t "$S" Enter Left Left Left Left
check "done: rendering [0-9]* volume rendering surface skin az -60 el 0 ("
n=$(grep -c "vren wid [0-9]* gen [1-4] cancel job" "$T/ui3.log")
[ "$n" = 4 ] && ok || bad "$n of 4 outdated render jobs cancelled: $(grep vren "$T/ui3.log")"
n=$(grep -c "full shown" "$T/ui3.log")
grep -q "gen 5 full shown az -60 el 0 " "$T/ui3.log" && [ "$n" = 1 ] && ok \
    || bad "not the last view alone shown in full: $(grep vren "$T/ui3.log")"
grep -q "gen [1-4] preview .* shown" "$T/ui3.log" && bad "an outdated preview was shown" || ok
n=$(grep -c "anamica render" "$T/j3.txt")
grep -q "anamica render samples/ch2.nii.gz --mode surface --preset skin --azimuth -60 --size " \
    "$T/j3.txt" && [ "$n" = 1 ] \
    && ok || bad "journal: not the final render alone: $(cat "$T/j3.txt")"
screen | grep -q "volume rendering surface skin (preview)" && bad "still marked preview" || ok
keys F9
keys F6
check "done .* rendering [0-9]* volume rendering surface skin az -60 el 0 (preview)"
check "done .* rendering [0-9]* volume rendering surface skin az -60 el 0  *│"
R="rendering [0-9]* volume rendering surface skin"
n=$(screen | grep -c "cancelled .* $R az \(0\|-15\|-30\|-45\) el 0 (preview)")
[ "$n" = 4 ] && ok || bad "job list: $n of 4 outdated previews cancelled"; [ "$n" = 4 ] || screen
screen | grep -q "done .* az \(0\|-15\|-30\|-45\) el 0" \
    && bad "an outdated view's job finished" || ok
# surgery rehearsal: entry placed in front, target behind it, then deeper
tmux kill-session -t "$S" 2>/dev/null
tmux new-session -d -s "$S" -c "$T" -x 160 -y 48 "$VIEW; sleep 30"
check "axial 90/180"
keys S-Up S-Up S-Up S-Up S-Up S-Up S-Up S-Up S-Up
keys Enter
keys S-Down S-Down S-Down S-Down S-Down S-Down
keys F10 s h
check "Surgery rehearsal"
keys Enter
check "─ [0-9]* rehearsal 60 mm"
check "tissues along the path"
keys PageDown
check "rehearsal step 2 of 5"
# the focused window's pop-up menu (F5), zoom (F6) and move (F7)
tmux kill-session -t "$S" 2>/dev/null
tmux new-session -d -s "$S" -c "$T" -x 160 -y 48 "$VIEW; sleep 30"
check "axial 90/180"
keys F5
check "image window"
check "slice_step by=1"
keys Escape
keys F6
sleep 0.3
if screen | grep -q "coronal 108/216"; then bad "F6 did not zoom the axial window"; else ok; fi
keys F6
check "coronal 108/216"
keys F7
sleep 0.3
screen | sed -n 2p | grep -q "coronal 108/216.*axial 90/180" \
    && ok || bad "F7 did not move axial after coronal: $(screen | sed -n 2p)"
keys q
# the journal survives a crash: kill -9 the viewer, the lines are there
tmux kill-session -t "$S" 2>/dev/null
tmux new-session -d -s "$S" -c "$T" -x 160 -y 48 "$VIEW --journal $T/crash.txt; sleep 30"
check "axial 90/180"
keys g Enter
check "done: [0-9]* filter gaussian of axial"
# the viewer is the child of the pane's shell: killed by its pid alone
pp=$(tmux display-message -p -t "$S" '#{pane_pid}')
vp=$(ps -o pid= --ppid "$pp" | tr -d ' ')
[ -n "$vp" ] && kill -KILL $vp
sleep 0.3
[ -n "$vp" ] && ! kill -0 $vp 2>/dev/null && ok || bad "the viewer ($vp) was not killed"
grep -q "anamica filter samples/ch2.nii.gz --axis axial --index 90 --op gaussian" "$T/crash.txt" \
    && ok || bad "journal lost its line after a crash: $(cat "$T/crash.txt")"
# The scripted session (issue 13): every operation with a menu entry, run from
# its menu or key (and one typed at ':') with --journal and --results; then the
# journal is replayed in a fresh folder through the command line and what the
# viewer showed is checked against what the replay writes and prints.
# (No menu entry for the stacked volume, measure_volume, which reads a file of
# contours: it is typed at ':'.)
tmux kill-session -t "$S" 2>/dev/null
J="$T/scripted.txt"
mkdir "$T/kept"
tmux new-session -d -s "$S" -c "$T" -x 160 -y 48 \
    "$VIEW --journal $J --results $T/kept; sleep 30"
check "axial 90/180"
# done NAME: the journal has a line for it (an op line is written when its job
# is done, so this waits for the result); the screen's last message is no
# proof, a render's re-layout can overwrite it
done_() { if waitlog "$J" "$1"; then ok; else bad "journal lacks '$1': $(tail -3 "$J")"; fi; }
# shut: closes the focused window, the result just opened (the viewer holds
# at most UI_MAX_WINS windows)
shut() { keys C-w; }
# a form refuses an out-of-range value with the error in the form, and runs nothing
keys g
check "Smoothing"
keys 1e9 Enter
check "Smoothing"
check "│ --sigma '1e9' is out of range: 0 \.\. [0-9e+]* pixels"
screen | tail -1 | grep -q "started:" && bad "an out-of-range sigma ran" || ok
# (nor later: the next gaussian is the first result, result1.mha)
keys BSpace BSpace BSpace 2 Enter
done_ "filter .* --op gaussian --sigma 2 -o result1.mha"
# the focused result (1 gaussian) as the input of a typed command
keys :
keys "filter --op laplacian --neighbours 8" Enter
done_ "filter result1.mha .*--op laplacian --neighbours 8 -o result2.mha"
shut
keys F2 Tab Tab Tab C-w  # the gaussian: after axial, coronal, sagittal
check "─ axial .*─ coronal .*─ sagittal [0-9/]* ─*┐$"
keys F2 F10 i f s l Enter
done_ "--op lowpass"
shut
keys F2 F10 i f e i
check "Unsharp mask"
keys Down Right Enter
done_ "--op invgauss"
shut
keys F2 F10 i f e h Enter
done_ "--op highpass"
shut
keys F2 F10 i f e s
check "Sobel edges"
keys Right Enter
done_ "--op sobel --component x"
shut
keys F2 F10 i f e l Enter
done_ "--op laplacian --neighbours 4 -o"
shut
keys F2 C-e
check "Image algebra"
keys "b = a - gauss(a, 2)" Enter
done_ "anamica calc a=samples/ch2.nii.gz .*'b = a - gauss(a, 2)'"
shut
keys F2 F10 i w
check "Intensity window"
keys 20:80 Down Right Enter
done_ "anamica window .*--range 20:80 --outside"
shut
keys F2 F10 i e
done_ "anamica equalize samples"
shut
keys F2 F10 i z
check "Resample"
keys 100x80 Enter
done_ "anamica zoom .*--size 100x80"
shut
keys F2 r
done_ "anamica rotate .*--quarter-turns 1"
shut
keys F2 p
check "Probe"
keys Enter
done_ "anamica probe .*--at 90,108 --json"
# points: P1 at the crosshair, P2 ten pixels right and down
keys F2 Enter S-Right S-Down Enter
check "point 2 placed at 100,118"
keys F10 i r
check "rect:90,108,100,118"
keys Enter
done_ "anamica roi .*rect:90,108,100,118"
shut
keys F2 F10 m l
check "To  *100,118"
keys Enter
done_ "anamica profile .*--from 90,108 --to 100,118 --json"
keys F2 F10 m h Enter
done_ "anamica hist .*--region rect:90,108,100,118 --json"
keys F2 F10 m d
done_ "anamica measure distance .*--json"
check "measure distance: distance 14.14 mm"
keys F2 S-Left Enter
keys F10 m a
done_ "anamica measure angle .*--json"
check "measure angle: angle 45.00 degrees"
keys F2 F10 m r
done_ "anamica measure area .*'90,108;100,118;90,118' --json"
keys F2 S-Left S-Left S-Up S-Up Enter
keys F10 m c
done_ "anamica compare .*--roi1 rect:90,108,100,118 --roi2 rect:70,98,90,118 --json"
keys F2 F10 m v
check "Volume of the voxels"
keys 40:1000 Enter
done_ "anamica measure voxels samples/ch2.nii.gz --threshold 40:1000 --json"
# stacked volume, typed at ':' (no menu entry): a ball of contours on the
# axial slices, read from a file as the command line reads it
awk 'BEGIN { pi = atan2(0, -1); printf "{\"axis\": \"z\", \"contours\": [";
    for (k = 80; k <= 100; k++) { r = sqrt(144 - (k - 90) ^ 2); if (r < 2) continue;
    printf "%s{\"slice\": %d, \"points\": [", n++ ? ", " : "", k;
    for (i = 0; i < 12; i++) printf "%s[%.4f, %.4f]", i ? ", " : "", 90 + r * cos(2 * pi * i / 12),
    108 + r * sin(2 * pi * i / 12); printf "]}" } print "]}" }' > "$T/stack.json"
keys F2 :
keys "measure volume --contours stack.json" Enter
done_ "anamica measure volume samples/ch2.nii.gz --contours stack.json --json"
keys F2 F10 s i
check "Voxel step"
keys Down Right Enter
done_ "anamica iso samples/ch2.nii.gz --step 2 --json"
keys F2 F10 c o
check "Oblique section"
keys 0,0,1 Enter
done_ "anamica section .*--normal 0,0,1 -o"
shut
keys F2 F10 c o Down 10,20,5,0 Enter
done_ "anamica section .*--angles 10,20,5,0 -o"
shut
keys F2 F10 c c
check "Curved section"
keys 40 Enter
done_ "anamica section_curve .*--points '90,108;100,118;90,118;70,98' --depth 40 -o"
keys F2 F10 s c
check "Cut-out view"
keys Enter
done_ "anamica cutout .*-o result[0-9]*.png"
shut
keys F2 s
check "Save as PNG"
keys BSpace BSpace BSpace BSpace BSpace BSpace BSpace BSpace "my view.png" Enter
done_ "anamica slice .*-o 'my view.png'"
# a render, a cut-away block, then a rehearsal from the skin in front
keys F2 F10 s r Enter
done_ "anamica render .*-o render1.png"
keys c Enter
done_ "anamica render .*--cut .*-o render"
keys F2 S-Right S-Right S-Up S-Up S-Up S-Up S-Up S-Up S-Up S-Up Enter
keys S-Down S-Down S-Down S-Down S-Down S-Down
keys F10 s h Enter
done_ "anamica rehearse .*--show-step 1 "
keys PageDown
done_ "anamica rehearse .*--show-step 2 "
# help from the bindings in force: image windows' keys from anamica.menu,
# not the built-in s (stow) that the script binds to save_png
keys F2 ?
check "help: image keys"
keys F6
check "  s          save_png: save"
check "  w W l L    narrower"
screen | grep -q "stow the focused window" && bad "help lists the rebound built-in s" || ok
keys F6 C-w F2 q
sleep 0.5
# the replay, in a fresh folder, through the command line
mkdir "$T/replay"
cp -r samples "$T/stack.json" "$T/replay/"
cat > "$T/replay.py" <<'PY'
import json, os, subprocess, sys, zlib

# replay.py JOURNAL RESULTS REPLAYDIR ANAMICA [PNG...]: replays the journal
# there, then checks what the viewer kept against it (and each PNG against the
# replay's file of that name).  One line per check: "ok WHAT" or "bad WHAT".
journal, results, where, anamica = sys.argv[1:5]


def png_pixels(path):
    """(IHDR, PLTE, unfiltered rows) of a PNG: its pixels, not its bytes (tEXt
    holds the command line)."""
    d = open(path, 'rb').read()
    if d[:8] != b'\x89PNG\r\n\x1a\n':
        raise ValueError('not a PNG')
    p, ihdr, plte, idat = 8, None, b'', b''
    while p < len(d):
        n = int.from_bytes(d[p:p + 4], 'big')
        t, body = d[p + 4:p + 8], d[p + 8:p + 8 + n]
        p += 12 + n
        if t == b'IHDR':
            ihdr = body
        elif t == b'PLTE':
            plte = body
        elif t == b'IDAT':
            idat += body
    w, h = int.from_bytes(ihdr[0:4], 'big'), int.from_bytes(ihdr[4:8], 'big')
    depth, ctype, interlace = ihdr[8], ihdr[9], ihdr[12]
    if interlace:
        raise ValueError('interlaced PNG')
    ch = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}[ctype]
    bpp = max(1, ch * depth // 8)
    stride = (w * ch * depth + 7) // 8
    raw = zlib.decompress(idat)
    out, prev = bytearray(), bytearray(stride)
    for y in range(h):
        f, row = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = row[x - bpp] if x >= bpp else 0
            b, c = prev[x], prev[x - bpp] if x >= bpp else 0
            if f == 1:
                row[x] = (row[x] + a) & 255
            elif f == 2:
                row[x] = (row[x] + b) & 255
            elif f == 3:
                row[x] = (row[x] + (a + b) // 2) & 255
            elif f == 4:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                row[x] = (row[x] + pr) & 255
        out += row
        prev = row
    return ihdr[:13], plte, bytes(out)


def say(good, what):
    print(('ok ' if good else 'bad ') + what)


# 1. every line replays (exit 0); its output kept for the numbers
outs = {}
for n, line in enumerate(open(journal).read().splitlines(), 1):
    if not line.startswith('anamica '):
        say(False, 'journal line %d is not a command: %s' % (n, line))
        continue
    r = subprocess.run(['sh', '-c', anamica + line[len('anamica'):]], cwd=where,
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    outs[line] = r.stdout.decode('utf-8', 'replace')
    say(r.returncode == 0, 'line %d exits %d: %s %s' % (n, r.returncode, line,
                                                       r.stderr.decode()[-300:]))

# 2. every image the viewer kept equals the replay's: .mha byte for byte,
# .png pixel for pixel
for name in sorted(os.listdir(results)):
    if name == 'measures.txt':
        continue
    mine, theirs = os.path.join(results, name), os.path.join(where, name)
    if not os.path.exists(theirs):
        say(False, '%s: the replay wrote no such file' % name)
    elif name.endswith('.png'):
        a, b = png_pixels(mine), png_pixels(theirs)
        say(a == b, '%s: pixels %s the replay\'s (IHDR %s / %s)'
            % (name, 'equal' if a == b else 'differ from', a[0].hex(), b[0].hex()))
    else:
        same = open(mine, 'rb').read() == open(theirs, 'rb').read()
        say(same, '%s: bytes %s the replay\'s' % (name, 'equal' if same else 'differ from'))

for mine in sys.argv[5:]:
    theirs = os.path.join(where, os.path.basename(mine))
    same = os.path.exists(theirs) and png_pixels(mine) == png_pixels(theirs)
    say(same, '%s: pixels %s the replay\'s' % (mine, 'equal' if same else 'differ from'))

# 3. every number the viewer showed equals the replay's JSON, exactly: both
# print %.17g, which gives a double back bit for bit.
mpath = os.path.join(results, 'measures.txt')
for n, ml in enumerate(open(mpath).read().splitlines() if os.path.exists(mpath) else [], 1):
    parts = ml.split('\t')
    line, pairs = parts[0], [p.split('=', 1) for p in parts[1:]]
    try:
        j = json.loads(outs.get(line, ''))
    except ValueError:
        say(False, 'measures line %d: the replay printed no JSON: %s' % (n, line))
        continue
    wrong = []
    for k, v in pairs:
        x, y = float(v), j.get(k, 'absent')
        if y is None or y == 'absent' or isinstance(y, bool):
            good = y is None and x != x
        else:
            good = float(y) == x
        if not good:
            wrong.append('%s=%s (replay %s)' % (k, v, y))
    say(not wrong and pairs != [], 'measures line %d: %s %s' % (n, line, ' '.join(wrong)))
PY
# and the view saved as PNG (no --results name: File > Save writes it itself)
/usr/bin/python3 "$T/replay.py" "$J" "$T/kept" "$T/replay" "$A" "$T/my view.png" \
    > "$T/replay.out" 2>&1
while read -r verdict what; do
    case $verdict in
    ok) ok ;;
    *) bad "replay: $what" ;;
    esac
done < "$T/replay.out"
n=$(grep -c "^ok line" "$T/replay.out")
[ "$n" -ge 30 ] && ok || bad "only $n journal lines replayed: $(cat "$J")"
n=$(grep -c "^ok .*\.\(mha\|png\): " "$T/replay.out")
[ "$n" -ge 20 ] && ok || bad "only $n kept images compared: $(ls "$T/kept")"
# probe, profile, hist, distance, angle, area, compare, voxels, volume, iso
n=$(grep -c "^ok measures line" "$T/replay.out")
[ "$n" = 10 ] && ok || bad "$n of 10 measures lines compared"
# a reader's warning is the first thing the viewer says: a NIfTI whose
# pixdim are negative (read by their absolute value)
tmux kill-session -t "$S" 2>/dev/null
cp "$OLDPWD/tests/data/hostile/nii_negative.nii" "$T/neg.nii"
tmux new-session -d -s "$S" -c "$T" -x 160 -y 48 "$A view neg.nii --graphics none; sleep 30"
check "WARNING neg.nii: .*pixdim"
tmux kill-session -t "$S" 2>/dev/null
echo "$pass passed, $fail failed"
