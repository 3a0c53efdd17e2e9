#!/bin/sh
# Builds and runs the alignment benchmark: boundary accuracy against emuR-ae-andosl (hand labels) and CMU
# ARCTIC a0009, and on Japanese speech synthesised by Open JTalk against its own labels (plus the phones
# aligned on the real sample julius-segkit-sample-ja); confidence on matched and mismatched transcripts,
# and the real-time factor on the LibriVox speech of pocketsphinx-testdata (with --long-minutes 10: also a
# 10-minute input, time and peak memory). --japanese-only: the Japanese rows alone (about 15 s).
#
#   bench/run_alignment_accuracy.sh [--long-minutes N] [--verbose] [--japanese-only] [--shared-data DIR] [--librivox DIR]
#
# BUILD_DIR (default build-bench) is the CMake build folder used. The speed table is CPU time of one thread;
# on a busy machine the wall-clock column is higher.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$here/build-bench}
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target alignment_accuracy -j"$(nproc)" >/dev/null
exec "$build/bench/alignment_accuracy" "$@"
