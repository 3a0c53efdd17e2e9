#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ in build-fuzz (clang, ASan + UBSan) and runs each for SECONDS.
#   scripts/fuzz.sh [SECONDS]        default 600 per fuzzer
#   FUZZERS="labels model" scripts/fuzz.sh 60   only some of them
# Each fuzzer starts from the committed seeds in fuzz/corpus/<fuzzer>/ and adds what it finds to a working
# corpus in build-fuzz/corpus/<fuzzer>/ (not committed). A crash input is written to build-fuzz/findings/;
# the script prints libFuzzer's final statistics (executions, coverage) and exits non-zero if any fuzzer failed.
set -uo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-600}"
fuzzers="${FUZZERS:-labels model lip_track manifest english japanese audio gltf video face_tracking}"

CC=clang CXX=clang++ cmake -S . -B build-fuzz -DVOCALIP_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined,fuzzer-no-link" >/dev/null || exit 1
targets=()
for f in $fuzzers; do targets+=("${f}_fuzzer"); done
cmake --build build-fuzz --target "${targets[@]}" -j"$(nproc)" || exit 1

# Capture searches whole pictures for a face, about a second each when instrumented: those harnesses get longer.
timeout_of() {
  case "$1" in
    video|face_tracking) echo 60 ;;
    *) echo 10 ;;
  esac
}

# Inputs bigger than any real file of the kind are not worth the time: text and labels are small, model files,
# capture tracks and audio headers with a little audio larger.
max_len_of() {
  case "$1" in
    model|lip_track|audio|gltf|video) echo 65536 ;;
    face_tracking) echo 8 ;;  # a byte a frame of the frames it tracks
    english|japanese) echo 4096 ;;
    *) echo 16384 ;;
  esac
}

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
# Leaks inside third-party libraries that vocalip cannot free (each with its reason there).
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/scripts/sanitizer/lsan.supp:print_suppressions=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
mkdir -p build-fuzz/findings
status=0
for f in $fuzzers; do
  work="build-fuzz/corpus/${f}_fuzzer"
  mkdir -p "$work"
  log="build-fuzz/${f}_fuzzer.log"
  echo "== ${f}_fuzzer: ${seconds} s"
  "build-fuzz/fuzz/${f}_fuzzer" "$work" "fuzz/corpus/${f}_fuzzer" -max_total_time="$seconds" \
    -max_len="$(max_len_of "$f")" -rss_limit_mb=2048 -timeout="$(timeout_of "$f")" -print_final_stats=1 \
    -artifact_prefix="build-fuzz/findings/${f}_" >"$log" 2>&1
  rc=$?
  [ $rc = 0 ] || { status=1; echo "   FAILED (exit $rc), see $log"; grep -E '^==[0-9]+==ERROR|^SUMMARY|artifact' "$log" | head -5; }
  grep -E '^#[0-9]+' "$log" | tail -1   # the last status line: "#runs DONE cov: ... ft: ... corp: ..."
  grep -E '^stat::(number_of_executed_units|average_exec_per_sec|new_units_added|peak_rss_mb)' "$log"
done
exit $status
