#!/bin/bash
# End-to-end real-time factor of `vocalip animate` (forced alignment + synthesis + export, model loading
# included) on real read speech: the LibriVox utterances of Debian's pocketsphinx-testdata, each on its own,
# and one long input made of them (concatenated with sox, repeated to at least --minutes, the transcript
# repeated to match). One core (taskset -c 0); CPU time is user + sys of the process (/usr/bin/time), wall is
# its elapsed time. Each run is repeated --runs times and the fastest kept (the machine may be shared).
# The fixed cost of a run (process start, model parse, acoustic-model load) is estimated from a 1 s input
# (the first second of the first utterance, with its first words), from the intercept of a line fitted
# through (audio duration, CPU time) of all inputs, and split by a run from that input's labels (no audio:
# no acoustic model, no alignment).
#
#   bench/animate_rtf.sh [--minutes 10] [--runs 3] [--librivox DIR] [--format json]
#
# BUILD_DIR (default build-bench) is the CMake build folder; vocalip is built there (Release) first.
# Goal (issue 4): RTF <= 0.03 for the whole animate run.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$here/build-bench}
librivox=/usr/share/pocketsphinx/test/data/librivox
minutes=10
runs=3
format=json
while [ $# -gt 0 ]; do
  case $1 in
    --minutes) minutes=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --librivox) librivox=$2; shift 2 ;;
    --format) format=$2; shift 2 ;;
    *) echo "usage: $0 [--minutes N] [--runs N] [--librivox DIR] [--format json|csv|vmd|...]" >&2; exit 2 ;;
  esac
done
for tool in sox soxi taskset /usr/bin/time awk; do
  command -v "$tool" >/dev/null || { echo "$0: needs $tool (Debian: sox, util-linux, time)" >&2; exit 1; }
done
[ -f "$librivox/transcription" ] || { echo "$0: no LibriVox test data at $librivox (Debian pocketsphinx-testdata)" >&2; exit 1; }

cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target vocalip -j2 >/dev/null
vocalip=$build/vocalip
[ -x "$vocalip" ] || vocalip=$(find "$build" -maxdepth 2 -name vocalip -type f -perm -u+x | head -1)
[ -x "$vocalip" ] || { echo "$0: no vocalip binary in $build" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Inputs: one wav + one transcript per utterance, from the transcription file ("<s> words </s> (id)").
ids=()
while read -r line; do
  id=$(printf '%s\n' "$line" | sed -n 's/.*(\(.*\)) *$/\1/p')
  [ -n "$id" ] && [ -f "$librivox/$id.wav" ] || continue
  printf '%s\n' "$line" | sed -e 's/([^)]*) *$//' -e 's/<\/\?s>//g' -e 's/  */ /g' -e 's/^ //' -e 's/ $//' >"$tmp/$id.txt"
  ids+=("$id")
done <"$librivox/transcription"
[ ${#ids[@]} -gt 0 ] || { echo "$0: no utterance of $librivox/transcription has its wav" >&2; exit 1; }

set_seconds=0
for id in "${ids[@]}"; do set_seconds=$(awk -v a="$set_seconds" -v b="$(soxi -D "$librivox/$id.wav")" 'BEGIN { print a + b }'); done
repeats=$(awk -v m="$minutes" -v s="$set_seconds" 'BEGIN { r = int(m * 60 / s); if (r * s < m * 60) r++; print (r < 1 ? 1 : r) }')
long_inputs=()
: >"$tmp/long.txt"
for ((r = 0; r < repeats; r++)); do
  for id in "${ids[@]}"; do long_inputs+=("$librivox/$id.wav"); cat "$tmp/$id.txt" >>"$tmp/long.txt"; done
done
sox "${long_inputs[@]}" "$tmp/long.wav"
# The 1 s input: the first second of the first utterance, with the words spoken in it.
sox "$librivox/${ids[0]}.wav" "$tmp/one_second.wav" trim 0 1
one_second_words=${ONE_SECOND_WORDS:-}
if [ -z "$one_second_words" ]; then
  # Words of the first utterance at its average speaking rate, at least one.
  one_second_words=$(awk -v s="$(soxi -D "$librivox/${ids[0]}.wav")" '{ n = int(NF / s); if (n < 1) n = 1; for (i = 1; i <= n; i++) printf "%s%s", $i, (i < n ? " " : "\n") }' "$tmp/${ids[0]}.txt")
fi
printf '%s\n' "$one_second_words" >"$tmp/one_second.txt"

ext=$format
case $format in live2d) ext=motion3.json ;; rhubarb-json) ext=json ;; rhubarb-tsv) ext=tsv ;; esac

# Runs animate `runs` times on one core; prints "cpu wall" (seconds) of the fastest run by CPU time.
# measure WAV TEXT, or measure --labels LABELS (no audio: no acoustic model, no alignment).
measure() {
  local input best_cpu="" best_wall=""
  if [ "$1" = --labels ]; then input=(--labels "$2"); else input=("$1" --text-file "$2"); fi
  for ((k = 0; k < runs; k++)); do
    taskset -c 0 /usr/bin/time -f '%U %S %e' -o "$tmp/time" "$vocalip" animate "${input[@]}" \
      --format "$format" -o "$tmp/out.$ext" >/dev/null 2>"$tmp/stderr" || { cat "$tmp/stderr" >&2; exit 1; }
    read -r user sys wall <"$tmp/time"
    cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.3f", u + s }')
    if [ -z "$best_cpu" ] || awk -v a="$cpu" -v b="$best_cpu" 'BEGIN { exit !(a < b) }'; then best_cpu=$cpu best_wall=$wall; fi
  done
  echo "$best_cpu $best_wall"
}

echo "vocalip animate, end to end (alignment + synthesis + $format export, model loading included), one core (taskset -c 0), fastest of $runs runs"
echo "binary: $vocalip; CPU = user + sys"
echo
printf '| input | audio s | CPU s | wall s | RTF (CPU) | RTF (wall) |\n|---|---|---|---|---|---|\n'
points=()
row() {  # name wav text
  local duration result cpu wall
  duration=$(soxi -D "$2")
  result=$(measure "$2" "$3")
  read -r cpu wall <<<"$result"
  points+=("$duration $cpu")
  awk -v n="$1" -v d="$duration" -v c="$cpu" -v w="$wall" 'BEGIN { printf "| %s | %.2f | %.3f | %.2f | %.4f | %.4f |\n", n, d, c, w, c / d, w / d }'
  echo "$duration $cpu $wall" >>"$tmp/rows"
}
: >"$tmp/rows"
row "1 s (first second of ${ids[0]}: \"$one_second_words\")" "$tmp/one_second.wav" "$tmp/one_second.txt"
fixed_cpu=$(awk 'NR == 1 { print $2 }' "$tmp/rows")
for id in "${ids[@]}"; do row "$id" "$librivox/$id.wav" "$tmp/$id.txt"; done
awk 'NR > 1 && NR <= 1 + n { d += $1; c += $2; w += $3 } END { printf "| all %d utterances, one process each | %.2f | %.3f | %.2f | %.4f | %.4f |\n", n, d, c, w, c / d, w / d }' \
  n=${#ids[@]} "$tmp/rows"
row "long: the $((${#ids[@]})) utterances x $repeats, concatenated" "$tmp/long.wav" "$tmp/long.txt"
echo
# Of the fixed cost, what is not the acoustic model and the alignment: animate from the 1 s input's aligned
# labels (process start, default-model parse, synthesis of 1 s, export).
"$vocalip" align "$tmp/one_second.wav" --text-file "$tmp/one_second.txt" -q -o "$tmp/one_second.lab"
labels_result=$(measure --labels "$tmp/one_second.lab")
read -r labels_cpu labels_wall <<<"$labels_result"
echo "animate from the 1 s input's labels (no audio): $labels_cpu s CPU, $labels_wall s wall (process start, model parse, synthesis, export)"
awk -v f="$fixed_cpu" '
  { d[NR] = $1; c[NR] = $2; sd += $1; sc += $2; n++ }
  END {
    md = sd / n; mc = sc / n
    for (i = 1; i <= n; i++) { sxy += (d[i] - md) * (c[i] - mc); sxx += (d[i] - md) ^ 2 }
    slope = sxy / sxx; intercept = mc - slope * md
    printf "fixed cost per run (process start, model parse, acoustic model load): %.3f s CPU from the 1 s input (an upper bound: it includes aligning 1 s); %.3f s from the intercept of CPU = a + b * duration over all %d inputs\n", f, intercept, n
    printf "marginal cost (slope b): RTF %.4f; long input without the fixed cost: RTF %.4f\n", slope, (c[n] - intercept) / d[n]
  }' "$tmp/rows"
