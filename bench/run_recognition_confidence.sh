#!/bin/sh
# The voice-only recognition confidence on development inputs (bench/recognition_confidence.cpp): makes them in a
# temporary folder (bench/make_confidence_inputs.sh: real speech of ../shared/data's development folders and
# pocketsphinx-testdata, Open JTalk and espeak-ng speech, sox music and noise, GRID at 8 kHz) and prints one table,
# with the language measures looked for (their Japanese phone bigram from ../shared/data/jsut-label-monophone).
# Never reads grid-eval or ja-eval.
#
#   bench/run_recognition_confidence.sh [GRID_PER_SPEAKER]     (default: every utterance of each GRID training speaker;
#                                                             about 10 minutes of CPU, PocketSphinx's phones the most)
set -eu
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${VOCALIP_BUILD_DIR:-$repo/build}
cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target recognition_confidence -j2 >/dev/null
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$repo/bench/make_confidence_inputs.sh" "$tmp" "${1:-100000}"
shared=${VOCALIP_SHARED_DATA:-$repo/../shared/data}
"$build/bench/recognition_confidence" "$tmp/inputs.tsv" "$shared/jsut-label-monophone/jsut_basic5000_monophone_align.tsv"
