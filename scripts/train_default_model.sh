#!/bin/sh
# Retrains the default model data/model/default.vocalip from the GRID corpus (../shared/data/grid, or
# $VOCALIP_GRID_DIR): forced alignment of the training split's audio (every speaker of the manifest; of s1 all
# but every 10th id, its validation sentences), then training. Deterministic: the same corpus gives the same bytes.
#
#   scripts/train_default_model.sh           write data/model/default.vocalip (rebuild vocalip to embed it)
#   scripts/train_default_model.sh --check   retrain into a temporary file and cmp it with the committed model
#
# Builds the trainer in $VOCALIP_BUILD_DIR (default: build/). Takes one to two minutes, mostly alignment.
exec "$(dirname "$0")/grid_derived.sh" train_default_model data/model/default.vocalip "$@"
