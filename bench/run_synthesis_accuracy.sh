#!/bin/sh
# Builds and runs the synthesis benchmarks: the accuracy table on the GRID validation split, then the speed of
# synthesis alone for 10 s, 60 s and 600 s. The accuracy run forced-aligns every utterance from its audio
# (training split and validation split, a fresh aligner each, as users' timelines are made) and trains the
# model on the aligned training split (the default model's recipe): about 1.5 minutes of CPU on one core.
#
#   bench/run_synthesis_accuracy.sh [--grid DIR] [--development] [--no-word-timings] [--timeline-cache DIR]
#                                   [--grid-eval DIR]
#
# --development evaluates on a part of the training split instead (for choosing parameters) and skips the
# speed run. --no-word-timings drops the comparison rows on GRID's own word timings. --timeline-cache DIR
# keeps the aligned timelines for repeated runs (delete it when the aligner changes). --grid-eval DIR
# (../shared/data/grid-eval) adds the final measurement on the evaluation set, whose lips vocalip captures from
# its videos; it is refused with --development (that set never chooses parameters).
# BUILD_DIR (default build-bench) is the CMake build folder used. Speed is CPU time of one thread.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$here/build-bench}
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target synthesis_accuracy synthesis_bench -j"$(nproc)" >/dev/null
"$build/bench/synthesis_accuracy" "$@"
case " $* " in *" --development "*) exit 0 ;; esac
echo
"$build/bench/synthesis_bench" --benchmark_filter=BM_Synthesize
