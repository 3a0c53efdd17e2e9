#!/bin/sh
# Recounts the phone recogniser's confusions data/recognition/en_confusion.tsv from the GRID corpus
# (../shared/data/grid, or $VOCALIP_GRID_DIR): the training split's audio recognised without its text and
# force-aligned with it (tools/train_phone_confusion.cpp). Deterministic: the same corpus gives the same bytes.
#
#   scripts/train_phone_confusion.sh           write data/recognition/en_confusion.tsv (rebuild vocalip to embed it)
#   scripts/train_phone_confusion.sh --check   recount into a temporary file and cmp it with the committed table
#
# Builds the tool in $VOCALIP_BUILD_DIR (default: build/). Takes about four minutes, mostly recognition.
set -eu
repo=$(cd "$(dirname "$0")/.." && pwd)
grid=${VOCALIP_GRID_DIR:-$repo/../shared/data/grid}
build=${VOCALIP_BUILD_DIR:-$repo/build}
table=$repo/data/recognition/en_confusion.tsv

case ${1:-} in
  "" | --check) ;;
  *) echo "usage: $0 [--check]" >&2; exit 2 ;;
esac
[ -f "$grid/manifest.tsv" ] || { echo "$0: no GRID corpus at $grid (set VOCALIP_GRID_DIR)" >&2; exit 1; }

cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target train_phone_confusion -j2

if [ "${1:-}" = --check ]; then
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  "$build/tools/train_phone_confusion" "$grid" "$tmp/en_confusion.tsv"
  cmp "$tmp/en_confusion.tsv" "$table"
  echo "recounted table is byte-identical to $table"
else
  mkdir -p "$(dirname "$table")"
  "$build/tools/train_phone_confusion" "$grid" "$table"
fi
