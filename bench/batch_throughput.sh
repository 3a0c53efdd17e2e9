#!/bin/bash
# Throughput and memory of `vocalip batch` on real read speech: a CSV manifest of --lines lines (default 100;
# issue 6 asks for 1000) that cycles through the LibriVox utterances of Debian's pocketsphinx-testdata and
# --grid GRID s1 utterances (default 50; shared data, grid/manifest.tsv), each line with its own output name.
# Runs it with --jobs 1 and --jobs 2 into fresh folders (nothing skipped), then --jobs 2 on a tenth of the
# lines, so that peak memory can be compared across batch sizes (it should be flat in the number of lines).
# Prints wall time, lines/s, audio seconds per wall second and peak RSS (/usr/bin/time -v, else VmHWM from
# /proc), and checks that the outputs of 1 and 2 jobs are byte-identical.
#
#   bench/batch_throughput.sh [--lines 100] [--format json] [--grid N]
#
# BUILD_DIR (default build-bench) is the CMake build folder; vocalip is built there (Release) first.
# VOCALIP_SHARED_DATA: the shared data folder (default ../shared/data beside the repository).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$here/build-bench}
shared=${VOCALIP_SHARED_DATA:-$here/../shared/data}
librivox=/usr/share/pocketsphinx/test/data/librivox
lines=100
format=json
grid_count=50
while [ $# -gt 0 ]; do
  case $1 in
    --lines) lines=$2; shift 2 ;;
    --format) format=$2; shift 2 ;;
    --grid) grid_count=$2; shift 2 ;;
    *) echo "usage: $0 [--lines N] [--format json|csv|vmd|...] [--grid N]" >&2; exit 2 ;;
  esac
done
for tool in soxi awk; do
  command -v "$tool" >/dev/null || { echo "$0: needs $tool (Debian: sox)" >&2; exit 1; }
done
[ -f "$shared/grid/manifest.tsv" ] || { echo "$0: no GRID data at $shared/grid (set VOCALIP_SHARED_DATA)" >&2; exit 1; }
[ -f "$librivox/transcription" ] || { echo "$0: no LibriVox test data at $librivox (Debian pocketsphinx-testdata)" >&2; exit 1; }

cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target vocalip -j2 >/dev/null
vocalip=$build/vocalip

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# The utterances: "audio<TAB>text<TAB>seconds", LibriVox (longer, varied) first, then GRID.
: >"$tmp/utterances.tsv"
awk -F'\t' -v dir="$shared/grid" -v n="$grid_count" 'NR > 1 && $1 == "s1" && count < n {
    path = dir "/" $1 "/audio/" $2 ".flac"
    if ((getline line < path) >= 0) { close(path); print path "\t" $3; count++ } }' "$shared/grid/manifest.tsv" >"$tmp/grid.tsv"
sed -n 's/^<s> \(.*\) <\/s> (\(.*\))$/\2\t\1/p' "$librivox/transcription" | while IFS=$'\t' read -r id text; do
  [ -f "$librivox/$id.wav" ] && printf '%s\t%s\n' "$librivox/$id.wav" "$text"
done >"$tmp/librivox.tsv"
cat "$tmp/librivox.tsv" "$tmp/grid.tsv" | while IFS=$'\t' read -r audio text; do
  printf '%s\t%s\t%s\n' "$audio" "$text" "$(soxi -D "$audio")"
done >"$tmp/utterances.tsv"
count=$(wc -l <"$tmp/utterances.tsv")
[ "$count" -gt 0 ] || { echo "$0: no utterances found" >&2; exit 1; }

# manifest N FILE OUTDIR: the first N lines, cycling through the utterances.
manifest() {
  awk -F'\t' -v n="$1" -v out="$3" -v ext="$format" '{ audio[NR] = $1; text[NR] = $2 } END {
    print "audio,text,output,format"
    for (i = 0; i < n; i++) { k = i % NR + 1; printf "%s,\"%s\",%s/line%05d.out,%s\n", audio[k], text[k], out, i, ext } }' \
    "$tmp/utterances.tsv" >"$2"
}
audio_seconds() {
  awk -F'\t' -v n="$1" '{ s[NR] = $3 } END { t = 0; for (i = 0; i < n; i++) t += s[i % NR + 1]; print t }' "$tmp/utterances.tsv"
}

# run JOBS LINES NAME: prints one table row.
run() {
  local jobs=$1 n=$2 name=$3
  mkdir -p "$tmp/$name"
  manifest "$n" "$tmp/$name.csv" "$tmp/$name"
  local start end wall rss status=0
  start=$(date +%s.%N)
  if [ -x /usr/bin/time ]; then
    /usr/bin/time -v -o "$tmp/$name.time" "$vocalip" batch "$tmp/$name.csv" --jobs "$jobs" 2>"$tmp/$name.err" || status=$?
    rss=$(awk -F': ' '/Maximum resident set size/ { print $2 }' "$tmp/$name.time")
  else
    "$vocalip" batch "$tmp/$name.csv" --jobs "$jobs" 2>"$tmp/$name.err" & local pid=$!
    rss=0
    while kill -0 "$pid" 2>/dev/null; do
      local now; now=$(awk '/VmHWM/ { print $2 }' "/proc/$pid/status" 2>/dev/null || echo 0)
      [ "${now:-0}" -gt "$rss" ] && rss=$now
      sleep 0.05
    done
    wait "$pid" || status=$?
  fi
  end=$(date +%s.%N)
  [ "$status" -eq 0 ] || { echo "$0: batch with --jobs $jobs failed:" >&2; tail -5 "$tmp/$name.err" >&2; exit 1; }
  wall=$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')
  awk -v j="$jobs" -v n="$n" -v w="$wall" -v s="$(audio_seconds "$n")" -v r="$rss" \
    'BEGIN { printf "| %4d | %6d | %8.1f | %9.2f | %8.1f | %9.1f |\n", j, n, w, n / w, s / w, r / 1024 }'
}

echo "vocalip batch: $lines lines of real speech ($count distinct utterances: $(wc -l <"$tmp/grid.tsv") GRID s1, $(wc -l <"$tmp/librivox.tsv") LibriVox), format $format, $(nproc) cores"
echo "| jobs |  lines | wall (s) |   lines/s | audio s/s | peak RSS (MB) |"
echo "|------|--------|----------|-----------|-----------|---------------|"
run 1 "$lines" one
run 2 "$lines" two
tenth=$(( lines / 10 > 0 ? lines / 10 : 1 ))
run 2 "$tenth" tenth
for f in "$tmp"/one/*.out; do
  cmp -s "$f" "$tmp/two/$(basename "$f")" || { echo "$0: outputs of --jobs 1 and 2 differ: $(basename "$f")" >&2; exit 1; }
done
echo "outputs of --jobs 1 and --jobs 2: byte-identical"
