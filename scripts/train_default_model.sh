#!/bin/sh
# Retrains the default model data/model/default.vocalip from the GRID corpus (../shared/data/grid, or
# $VOCALIP_GRID_DIR): forced alignment of the training split's audio (every speaker of the manifest; of s1 all
# but every 10th id, its validation sentences), then training. Deterministic: the same corpus gives the same bytes.
#
#   scripts/train_default_model.sh           write data/model/default.vocalip (rebuild vocalip to embed it)
#   scripts/train_default_model.sh --check   retrain into a temporary file and cmp it with the committed model
#
# Builds the trainer in $VOCALIP_BUILD_DIR (default: build/). Takes one to two minutes, mostly alignment.
set -eu
repo=$(cd "$(dirname "$0")/.." && pwd)
grid=${VOCALIP_GRID_DIR:-$repo/../shared/data/grid}
build=${VOCALIP_BUILD_DIR:-$repo/build}
model=$repo/data/model/default.vocalip

case ${1:-} in
  "" | --check) ;;
  *) echo "usage: $0 [--check]" >&2; exit 2 ;;
esac
[ -f "$grid/manifest.tsv" ] || { echo "$0: no GRID corpus at $grid (set VOCALIP_GRID_DIR)" >&2; exit 1; }

cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target train_default_model -j2

if [ "${1:-}" = --check ]; then
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  "$build/tools/train_default_model" "$grid" "$tmp/default.vocalip"
  cmp "$tmp/default.vocalip" "$model"
  echo "retrained model is byte-identical to $model"
else
  mkdir -p "$(dirname "$model")"
  "$build/tools/train_default_model" "$grid" "$model"
fi
