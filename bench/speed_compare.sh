#!/bin/bash
# Speed of this tree against an earlier commit, side by side in one run, on the same files and the same core:
# `vocalip --version`; the whole `vocalip animate` (alignment, synthesis, JSON export, loading included) on a 3 s
# line, on the 65 s GRID file (../shared/data/grid-eval/grid-s4-66s.flac with its words; for speed only) and on a
# long input (the LibriVox utterances of Debian's pocketsphinx-testdata concatenated with sox to --minutes, as
# bench/animate_rtf.sh); and `vocalip batch --jobs 1` of --lines real lines (LibriVox and GRID s1, as
# bench/batch_throughput.sh). Old and new run alternately, each measure --runs times; the fastest is kept (the
# machine is shared). Everything runs on one core (taskset -c 1). CPU = user + sys and peak RSS come from
# /usr/bin/time, wall from the shell's clock around it; RTF = CPU / audio seconds.
#
#   bench/speed_compare.sh [--against COMMIT] [--runs N] [--minutes 10] [--lines 1000]
#
# The old commit (default: main) is checked out in a git worktree and built there (Release, only the vocalip
# target) under ${BENCH_OLD_DIR:-/tmp/vocalip-bench-old}/<commit>; that build is kept for the next run.
# BUILD_DIR (default build-bench) is this tree's build folder. VOCALIP_SHARED_DATA: the shared data folder
# (default ../shared/data beside the repository).
set -euo pipefail
export LC_ALL=C
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$here/build-bench}
shared=${VOCALIP_SHARED_DATA:-$here/../shared/data}
librivox=/usr/share/pocketsphinx/test/data/librivox
against=main
runs=3
minutes=10
lines=1000
usage="usage: $0 [--against COMMIT] [--runs N] [--minutes N] [--lines N]"
while [ $# -gt 0 ]; do
  case $1 in
    --against) against=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --minutes) minutes=$2; shift 2 ;;
    --lines) lines=$2; shift 2 ;;
    *) echo "$usage" >&2; exit 2 ;;
  esac
done
for tool in sox soxi taskset /usr/bin/time awk git; do
  command -v "$tool" >/dev/null || { echo "$0: needs $tool (Debian: sox, util-linux, time, git)" >&2; exit 1; }
done
[ -f "$librivox/transcription" ] || { echo "$0: no LibriVox test data at $librivox (Debian pocketsphinx-testdata)" >&2; exit 1; }
grid_file=$shared/grid-eval/grid-s4-66s.flac
[ -f "$grid_file" ] && [ -f "${grid_file%.flac}.txt" ] || { echo "$0: no $grid_file with its .txt (set VOCALIP_SHARED_DATA)" >&2; exit 1; }
[ -f "$shared/grid/manifest.tsv" ] || { echo "$0: no GRID data at $shared/grid (set VOCALIP_SHARED_DATA)" >&2; exit 1; }
old_commit=$(git -C "$here" rev-parse --verify "$against^{commit}") || { echo "$0: '$against' is not a commit of $here" >&2; exit 1; }

# The two binaries: this tree's, and the old commit's from its own worktree.
echo "building this tree in $build and $against (${old_commit:0:7}) in a worktree ..." >&2
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target vocalip -j2 >/dev/null
new=$build/vocalip
old_tree=${BENCH_OLD_DIR:-/tmp/vocalip-bench-old}/$old_commit
if [ ! -d "$old_tree/src" ]; then
  mkdir -p "$(dirname "$old_tree")"
  git -C "$here" worktree add --detach "$old_tree" "$old_commit" >/dev/null 2>&1 ||
    { echo "$0: cannot make a worktree of ${old_commit:0:7} at $old_tree" >&2; exit 1; }
fi
cmake -S "$old_tree" -B "$old_tree/build-bench-old" -DCMAKE_BUILD_TYPE=Release >/dev/null 2>&1
cmake --build "$old_tree/build-bench-old" --target vocalip -j2 >/dev/null
old=$old_tree/build-bench-old/vocalip

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# One core for every run: the pinned shell's children inherit it, so no taskset runs inside a measurement.
taskset -cp 1 $$ >/dev/null

# Inputs. The 3 s line: the shortest LibriVox utterance (2.99 s); the long one: all of them repeated.
sed -n 's/^<s> \(.*\) <\/s> (\(.*\))$/\2\t\1/p' "$librivox/transcription" | while IFS=$'\t' read -r id text; do
  [ -f "$librivox/$id.wav" ] && printf '%s\t%s\t%s\n' "$librivox/$id.wav" "$text" "$(soxi -D "$librivox/$id.wav")"
done >"$tmp/librivox.tsv"
[ -s "$tmp/librivox.tsv" ] || { echo "$0: no utterance of $librivox/transcription has its wav" >&2; exit 1; }
sort -t$'\t' -k3,3g "$tmp/librivox.tsv" | head -1 | cut -f1 | xargs -I{} cp {} "$tmp/line.wav"
sort -t$'\t' -k3,3g "$tmp/librivox.tsv" | head -1 | cut -f2 >"$tmp/line.txt"
set_seconds=$(awk -F'\t' '{ s += $3 } END { print s }' "$tmp/librivox.tsv")
repeats=$(awk -v m="$minutes" -v s="$set_seconds" 'BEGIN { r = int(m * 60 / s); if (r * s < m * 60) r++; print (r < 1 ? 1 : r) }')
long_inputs=()
: >"$tmp/long.txt"
for ((r = 0; r < repeats; r++)); do
  while IFS=$'\t' read -r audio text _; do long_inputs+=("$audio"); printf '%s\n' "$text" >>"$tmp/long.txt"; done <"$tmp/librivox.tsv"
done
sox "${long_inputs[@]}" "$tmp/long.wav"
# The batch manifest: --lines lines cycling through the LibriVox utterances and 50 GRID s1 ones.
awk -F'\t' -v dir="$shared/grid" 'NR > 1 && $1 == "s1" && count < 50 {
    path = dir "/" $1 "/audio/" $2 ".flac"
    if ((getline line < path) >= 0) { close(path); print path "\t" $3; count++ } }' "$shared/grid/manifest.tsv" >"$tmp/grid.tsv"
cut -f1,2 "$tmp/librivox.tsv" | cat - "$tmp/grid.tsv" >"$tmp/utterances.tsv"
batch_manifest() {  # OUTDIR
  awk -F'\t' -v n="$lines" -v out="$1" '{ audio[NR] = $1; text[NR] = $2 } END {
    print "audio,text,output,format"
    for (i = 0; i < n; i++) { k = i % NR + 1; printf "%s,\"%s\",%s/line%05d.json,json\n", audio[k], text[k], out, i } }' \
    "$tmp/utterances.tsv"
}

# measure SIDE NAME ARGS...: one run of the SIDE's vocalip with ARGS; appends "wall cpu rss_kb" to $tmp/SIDE.NAME.
measure() {
  local side=$1 name=$2 binary
  shift 2
  binary=${!side}
  local start=$EPOCHREALTIME
  /usr/bin/time -f '%U %S %M' -o "$tmp/time" "$binary" "$@" >"$tmp/stdout" 2>"$tmp/stderr" ||
    { echo "$0: $side vocalip $* failed:" >&2; tail -3 "$tmp/stderr" >&2; exit 1; }
  local end=$EPOCHREALTIME
  read -r user sys rss <"$tmp/time"
  awk -v a="$start" -v b="$end" -v u="$user" -v s="$sys" -v r="$rss" 'BEGIN { printf "%.4f %.3f %d\n", b - a, u + s, r }' \
    >>"$tmp/$side.$name"
}

# --version's wall is a few milliseconds: timed on its own (without /usr/bin/time), the fastest of 20 a run.
measure_version() {
  local side=$1 binary=${!1} best=""
  for ((k = 0; k < 20; k++)); do
    local start=$EPOCHREALTIME
    "$binary" --version >/dev/null
    local end=$EPOCHREALTIME
    best=$(awk -v a="$start" -v b="$end" -v best="$best" 'BEGIN { w = b - a; print (best == "" || w < best) ? w : best }')
  done
  echo "$best" >>"$tmp/$side.version_wall"
  measure "$side" version --version
}

echo "running old and new alternately, $runs runs each ..." >&2
for ((r = 0; r < runs; r++)); do
  for side in old new; do
    measure_version "$side"
    measure "$side" line animate "$tmp/line.wav" --text-file "$tmp/line.txt" -q -o "$tmp/$side.line.json"
    measure "$side" grid animate "$grid_file" --text-file "${grid_file%.flac}.txt" -q -o "$tmp/$side.grid.json"
    measure "$side" long animate "$tmp/long.wav" --text-file "$tmp/long.txt" -q -o "$tmp/$side.long.json"
    rm -rf "$tmp/batch" && mkdir "$tmp/batch"
    batch_manifest "$tmp/batch" >"$tmp/batch.csv"
    measure "$side" batch batch "$tmp/batch.csv" --jobs 1
  done
done

# best SIDE NAME COLUMN: the smallest value of a column (1 wall, 2 CPU, 3 peak RSS in kB) over the runs.
best() { awk -v c="$3" 'NR == 1 || $c < m { m = $c } END { print m }' "$tmp/$1.$2"; }
line_seconds=$(soxi -D "$tmp/line.wav")
grid_seconds=$(soxi -D "$grid_file")
long_seconds=$(soxi -D "$tmp/long.wav")

echo "vocalip speed: old = $against (${old_commit:0:7}), new = this tree ($(git -C "$here" rev-parse --short HEAD)$(git -C "$here" diff --quiet HEAD -- src CMakeLists.txt cmake || echo ", with changes")); one core (taskset -c 1), fastest of $runs runs"
printf '| measure | old | new | new/old |\n|---|---|---|---|\n'
row() {  # LABEL OLD NEW FORMAT
  awk -v l="$1" -v o="$2" -v n="$3" -v f="$4" 'BEGIN { printf "| %s | " f " | " f " | %.2f |\n", l, o, n, (o > 0 ? n / o : 0) }'
}
mb() { awk -v k="$1" 'BEGIN { print k / 1024 }'; }
row "--version wall (ms)" "$(awk '{ print $1 * 1000 }' <<<"$(best old version_wall 1)")" "$(awk '{ print $1 * 1000 }' <<<"$(best new version_wall 1)")" "%.1f"
row "--version peak RSS (MB)" "$(mb "$(best old version 3)")" "$(mb "$(best new version 3)")" "%.1f"
for case in line grid long; do
  seconds_var=${case}_seconds
  label="animate $(awk -v s="${!seconds_var}" 'BEGIN { printf (s < 100 ? "%.1f s" : "%.0f min"), (s < 100 ? s : s / 60) }')"
  row "$label: wall (s)" "$(best old $case 1)" "$(best new $case 1)" "%.3f"
  row "$label: CPU (s)" "$(best old $case 2)" "$(best new $case 2)" "%.3f"
  row "$label: RTF (CPU)" "$(awk -v c="$(best old $case 2)" -v s="${!seconds_var}" 'BEGIN { print c / s }')" \
    "$(awk -v c="$(best new $case 2)" -v s="${!seconds_var}" 'BEGIN { print c / s }')" "%.4f"
  row "$label: peak RSS (MB)" "$(mb "$(best old $case 3)")" "$(mb "$(best new $case 3)")" "%.1f"
done
row "batch $lines lines, --jobs 1: wall (s)" "$(best old batch 1)" "$(best new batch 1)" "%.2f"
row "batch $lines lines, --jobs 1: CPU (s)" "$(best old batch 2)" "$(best new batch 2)" "%.2f"
row "batch $lines lines, --jobs 1: lines/s (wall)" "$(awk -v w="$(best old batch 1)" -v n="$lines" 'BEGIN { print n / w }')" \
  "$(awk -v w="$(best new batch 1)" -v n="$lines" 'BEGIN { print n / w }')" "%.1f"
row "batch $lines lines, --jobs 1: peak RSS (MB)" "$(mb "$(best old batch 3)")" "$(mb "$(best new batch 3)")" "%.1f"
for case in line grid long; do
  cmp -s "$tmp/old.$case.json" "$tmp/new.$case.json" && same=identical || same=different
  echo "animate output of old and new on the $case input: $same"
done
