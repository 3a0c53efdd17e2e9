#!/bin/sh
# Relearns the lip regression on phone posteriors data/recognition/en_lip_regression.tsv from the GRID corpus
# (../shared/data/grid, or $VOCALIP_GRID_DIR): the training split's audio scored into phone posteriors, its measured
# lips as targets (tools/train_lip_regression.cpp). Deterministic: the same corpus gives the same bytes.
#
#   scripts/train_lip_regression.sh           write data/recognition/en_lip_regression.tsv (rebuild vocalip to embed it)
#   scripts/train_lip_regression.sh --check   relearn into a temporary file and cmp it with the committed table
#
# Builds the tool in $VOCALIP_BUILD_DIR (default: build/). Takes a few minutes, mostly forced alignment.
exec "$(dirname "$0")/grid_derived.sh" train_lip_regression data/recognition/en_lip_regression.tsv "$@"
