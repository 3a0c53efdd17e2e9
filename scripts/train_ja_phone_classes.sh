#!/bin/sh
# Relearns the Japanese phone classes data/recognition/ja_phone_classes.tsv (align/japanese_phone_classes.h): JSUT's
# sentences (../shared/data/jsut-label-monophone, or $VOCALIP_JSUT_ALIGN; labels only) written back as katakana
# (scripts/jsut_katakana.py), spoken by Open JTalk at varied speed, pitch and all-pass in a temporary folder, scored
# into English phone posteriors and learnt from with Open JTalk's own phone timing (tools/train_ja_phone_classes.cpp);
# the covariance within the classes also from the real English speakers of the GRID corpus (../shared/data/grid, or
# $VOCALIP_GRID_DIR), forced-aligned, each English phone read as the Japanese phone it is heard as; and the real
# Japanese utterances of ../shared/data/ja-speech (or $VOCALIP_JA_SPEECH_DIR), forced-aligned to their transcripts.
# Needs open-jtalk, its dictionary and hts-voice-nitech-jp-atr503-m001 (scripts/setup.sh installs them).
# Deterministic: the same sentences give the same bytes.
#
#   scripts/train_ja_phone_classes.sh             write data/recognition/ja_phone_classes.tsv (rebuild vocalip to embed it)
#   scripts/train_ja_phone_classes.sh --check     relearn into a temporary file and cmp it with the committed table
#
# The Japanese recogniser's confusions (data/recognition/ja_confusion.tsv) are counted with this table: recount them
# after writing a new one (scripts/train_phone_confusion.sh).
#
# Builds the tool in $VOCALIP_BUILD_DIR (default: build/). Every EVERY-th sentence is spoken (default 2: 2,500).
set -eu
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${VOCALIP_BUILD_DIR:-$repo/build}
file=$repo/data/recognition/ja_phone_classes.tsv
grid=${VOCALIP_GRID_DIR:-$repo/../shared/data/grid}
real=${VOCALIP_JA_SPEECH_DIR:-$repo/../shared/data/ja-speech}
every=2
mode=${1:-}
case $mode in
  "" | --check) ;;
  *) echo "usage: $0 [--check]" >&2; exit 2 ;;
esac
command -v open_jtalk >/dev/null || { echo "$0: open_jtalk not found (scripts/setup.sh installs open-jtalk)" >&2; exit 1; }
[ -f "$grid/manifest.tsv" ] || { echo "$0: no GRID corpus at $grid (set VOCALIP_GRID_DIR)" >&2; exit 1; }
[ -d "$real" ] || { echo "$0: no Japanese speech at $real (set VOCALIP_JA_SPEECH_DIR)" >&2; exit 1; }

cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target train_ja_phone_classes -j2

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 "$repo/scripts/jsut_katakana.py" "$tmp/katakana.tsv"
if [ "$mode" = --check ]; then
  "$build/tools/train_ja_phone_classes" "$tmp/katakana.tsv" "$tmp/ja_phone_classes.tsv" --every "$every" --grid "$grid" --real "$real"
  cmp "$tmp/ja_phone_classes.tsv" "$file"
  echo "made again, byte-identical to $file"
else
  "$build/tools/train_ja_phone_classes" "$tmp/katakana.tsv" "$file" --every "$every" --grid "$grid" --real "$real"
fi
