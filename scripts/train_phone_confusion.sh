#!/bin/sh
# Recounts the phone recognisers' confusions (synth/phone_confusion.h; tools/train_phone_confusion.cpp): English,
# data/recognition/en_confusion.tsv, from the GRID corpus (../shared/data/grid, or $VOCALIP_GRID_DIR): the training
# split's audio recognised without its text and force-aligned with it; Japanese, data/recognition/ja_confusion.tsv,
# from the real Japanese speech of ../shared/data/ja-speech (or $VOCALIP_JA_SPEECH_DIR), recognised with the
# embedded Japanese phone classes (recount after scripts/train_ja_phone_classes.sh). Deterministic: the same
# corpora give the same bytes.
#
#   scripts/train_phone_confusion.sh           write both tables (rebuild vocalip to embed them)
#   scripts/train_phone_confusion.sh --check   recount into a temporary folder and cmp with the committed tables
#
# Builds the tool in $VOCALIP_BUILD_DIR (default: build/). Takes about a minute, mostly alignment.
set -eu
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${VOCALIP_BUILD_DIR:-$repo/build}
ja=${VOCALIP_JA_SPEECH_DIR:-$repo/../shared/data/ja-speech}
mode=${1:-}
case $mode in
  "" | --check) ;;
  *) echo "usage: $0 [--check]" >&2; exit 2 ;;
esac
[ -d "$ja" ] || { echo "$0: no Japanese speech at $ja (set VOCALIP_JA_SPEECH_DIR)" >&2; exit 1; }

"$repo/scripts/grid_derived.sh" train_phone_confusion data/recognition/en_confusion.tsv $mode
file=$repo/data/recognition/ja_confusion.tsv
if [ "$mode" = --check ]; then
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  "$build/tools/train_phone_confusion" --japanese "$ja" "$tmp/ja_confusion.tsv"
  cmp "$tmp/ja_confusion.tsv" "$file"
  echo "made again, byte-identical to $file"
else
  "$build/tools/train_phone_confusion" --japanese "$ja" "$file"
fi
