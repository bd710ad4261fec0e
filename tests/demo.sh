#!/bin/sh
# `make run`: the batch demo on the bundled sample (the TUI will replace it).
B=${1:-build}
exec "$B/anamica" demo samples/ch2.nii.gz --out "$B/demo"
