#!/bin/sh
# Relearns the lip regressions on phone posteriors from the GRID corpus (../shared/data/grid, or $VOCALIP_GRID_DIR): the
# training split's audio scored into phone posteriors, its measured lips as targets (tools/train_lip_regression.cpp).
# data/recognition/en_lip_regression.tsv is the offline one (`animate AUDIO`), data/recognition/en_lip_regression_live.tsv
# the live one (`stream` without text: live posteriors, taps reaching ahead only as far as a stream's posteriors do).
# Deterministic: the same corpus gives the same bytes.
#
#   scripts/train_lip_regression.sh           write both tables (rebuild vocalip to embed them)
#   scripts/train_lip_regression.sh --check   relearn into temporary files and cmp them with the committed tables
#
# Builds the tool in $VOCALIP_BUILD_DIR (default: build/). Takes a few minutes each, mostly forced alignment.
set -e
"$(dirname "$0")/grid_derived.sh" train_lip_regression data/recognition/en_lip_regression.tsv "$@"
VOCALIP_TOOL_ARGS=--live exec "$(dirname "$0")/grid_derived.sh" train_lip_regression data/recognition/en_lip_regression_live.tsv "$@"
