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
check "gaussian of axial"
pkill -KILL -f "view samples/ch2.nii.gz --graphics none --journal $T/crash.txt"
sleep 0.3
grep -q "anamica filter samples/ch2.nii.gz --axis axial --index 90 --op gaussian" "$T/crash.txt" \
    && ok || bad "journal lost its line after a crash: $(cat "$T/crash.txt")"
echo "$pass passed, $fail failed"
