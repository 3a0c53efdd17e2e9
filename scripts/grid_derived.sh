#!/bin/sh
# Makes one of the repository's files derived from the GRID corpus (../shared/data/grid, or $VOCALIP_GRID_DIR)
# with one of tools/, or with --check makes it into a temporary file and compares the bytes with the committed one.
# Run through scripts/train_default_model.sh, scripts/train_phone_confusion.sh and scripts/train_lip_regression.sh.
#
#   scripts/grid_derived.sh TOOL FILE [--check]      FILE relative to the repository
#
# Builds TOOL in $VOCALIP_BUILD_DIR (default: build/); $VOCALIP_TOOL_ARGS go to it before the corpus.
set -eu
repo=$(cd "$(dirname "$0")/.." && pwd)
grid=${VOCALIP_GRID_DIR:-$repo/../shared/data/grid}
build=${VOCALIP_BUILD_DIR:-$repo/build}
tool=$1
file=$repo/$2
mode=${3:-}

case $mode in
  "" | --check) ;;
  *) echo "usage: $0 TOOL FILE [--check]" >&2; exit 2 ;;
esac
[ -f "$grid/manifest.tsv" ] || { echo "$0: no GRID corpus at $grid (set VOCALIP_GRID_DIR)" >&2; exit 1; }

cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target "$tool" -j2

if [ "$mode" = --check ]; then
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  "$build/tools/$tool" ${VOCALIP_TOOL_ARGS:-} "$grid" "$tmp/$(basename "$file")"
  cmp "$tmp/$(basename "$file")" "$file"
  echo "made again, byte-identical to $file"
else
  mkdir -p "$(dirname "$file")"
  "$build/tools/$tool" ${VOCALIP_TOOL_ARGS:-} "$grid" "$file"
fi
