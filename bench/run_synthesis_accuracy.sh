#!/bin/sh
# Builds and runs the synthesis benchmarks: the accuracy table (validation that leaves each GRID speaker out in
# turn, see bench/synthesis_accuracy.cpp), then the speed of synthesis alone for 10 s, 60 s and 600 s. The
# accuracy run forced-aligns every utterance from its audio (a fresh aligner each, as users' timelines are made)
# and trains the models on the aligned training split (the default model's recipe): a few minutes of CPU on one
# core, under a minute with --timeline-cache.
#
#   bench/run_synthesis_accuracy.sh [--grid DIR] [--timeline-cache DIR] [--set NAME=VALUE ...]
#                                   [--compare-model FILE] [--grid-adapt DIR] [--grid-eval DIR]
#
# --set tries a synthesis, training or adaptation parameter (the validation split is where they are chosen) and
# skips the speed run. --compare-model FILE adds a row for any model (an earlier default: git show
# REV:data/model/default.vocalip > old.vocalip). --grid-adapt DIR (../shared/data/grid-adapt) adds adaptation to
# one person; --grid-eval DIR (../shared/data/grid-eval) the final measurement on the evaluation set, refused with
# --set (that set never chooses parameters). --timeline-cache DIR keeps the aligned timelines for repeated runs
# (delete it when the aligner changes).
# BUILD_DIR (default build-bench) is the CMake build folder used. Speed is CPU time of one thread.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$here/build-bench}
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target synthesis_accuracy synthesis_bench -j"$(nproc)" >/dev/null
"$build/bench/synthesis_accuracy" "$@"
case " $* " in *" --set "*) exit 0 ;; esac
echo
"$build/bench/synthesis_bench" --benchmark_filter=BM_Synthesize
