#!/bin/sh
# Side-by-side phone alignments of two vocalip builds (say the previous release and this one) on the real GRID
# utterances of ../shared/data/grid-eval, transcripts from their GRID word alignments: how many utterances
# align identically, and how far the phone boundaries that moved have moved. For a change meant to keep the
# alignments (faster acoustic scoring, say).
#
#   bench/compare_alignments.sh OLD_VOCALIP NEW_VOCALIP [SPEAKER_DIR ...]
#
# Default speakers: s1 s4 s30 s32 s33 s34 of the evaluation set (130 utterances).
set -eu
[ $# -ge 2 ] || { echo "usage: $0 OLD_VOCALIP NEW_VOCALIP [SPEAKER_DIR ...]" >&2; exit 2; }
old=$1
new=$2
shift 2
here=$(cd "$(dirname "$0")/.." && pwd)
data=${VOCALIP_SHARED_DATA:-$here/../shared/data}/grid-eval
[ $# -gt 0 ] || set -- "$data/s1" "$data/s4" "$data/s30" "$data/s32" "$data/s33" "$data/s34"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for dir in "$@"; do
  for audio in "$dir"/audio/*.flac; do
    id=$(basename "$audio" .flac)
    name=$(basename "$dir")-$id
    text=$(awk '$3 != "sil" && $3 != "sp" { printf "%s ", $3 }' "$dir/align/$id.align")
    "$old" align "$audio" --text "$text" -q -o "$tmp/$name.old.lab" || echo "$name: old build failed" >&2
    "$new" align "$audio" --text "$text" -q -o "$tmp/$name.new.lab" || echo "$name: new build failed" >&2
  done
done
# .lab lines: start end phone. Boundaries are compared where both builds give the same phone sequence.
for old_lab in "$tmp"/*.old.lab; do
  new_lab=${old_lab%.old.lab}.new.lab
  [ -f "$new_lab" ] || continue
  paste "$old_lab" "$new_lab" | awk -v name="$(basename "$old_lab" .old.lab)" '{ print name, $1, $3, $4, $6 }'
done | awk '
  { utt[$1] = 1; if ($3 != $5) seq_differs[$1] = 1; d = $2 - $4; if (d < 0) d = -d
    if ($3 == $5) { n++; if (d < 1e-6) same++; else moved[$1] = 1; if (d <= 0.0100001) within10++; if (d > worst) worst = d } }
  END { u = 0; for (k in utt) u++; m = 0; for (k in moved) m++; s = 0; for (k in seq_differs) s++
        printf "%d utterances: %d with other phones, %d with moved boundaries\n", u, s, m
        printf "%d boundaries: %d identical, %d within 10 ms, largest move %.1f ms\n", n, same, within10, worst * 1000 }'
