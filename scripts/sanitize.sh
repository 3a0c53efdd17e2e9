#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer (gcc), in its own build folder.
#   scripts/sanitize.sh            configure and build build-asan (VOCALIP_SANITIZE=ON), run every test there
#   scripts/sanitize.sh -R Labels  only tests matching a ctest pattern
# Any sanitizer report fails its test: UBSan stops at the first finding, ASan at any memory error, and
# LeakSanitizer reports leaks when a test program exits. Reports that come from inside third-party libraries
# (not vocalip's code) are suppressed narrowly in scripts/sanitizer/*.supp, each with the reason.
# -O1 -g1: the usual sanitizer build, much quicker to compile than -O2 -g and still with file:line traces.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -DVOCALIP_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" >/dev/null
cmake --build build-asan -j"$(nproc)"

supp="$PWD/scripts/sanitizer"
export ASAN_OPTIONS="detect_leaks=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$supp/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:suppressions=$supp/ubsan.supp"
start=$(date +%s)
status=0
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" "$@" || status=$?
echo "sanitizer test run: $(( $(date +%s) - start )) s"
exit $status
