#!/bin/sh
# `make run`: the interactive viewer on the bundled sample when there is a
# terminal, else the batch demo (writes and shows the three slices).
B=${1:-build}
if [ -t 0 ] && [ -t 1 ]; then
    exec "$B/anamica" view samples/ch2.nii.gz
fi
exec "$B/anamica" demo samples/ch2.nii.gz --out "$B/demo"
