#!/bin/sh
# Recounts the phone recogniser's confusions data/recognition/en_confusion.tsv from the GRID corpus
# (../shared/data/grid, or $VOCALIP_GRID_DIR): the training split's audio recognised without its text and
# force-aligned with it (tools/train_phone_confusion.cpp). Deterministic: the same corpus gives the same bytes.
#
#   scripts/train_phone_confusion.sh           write data/recognition/en_confusion.tsv (rebuild vocalip to embed it)
#   scripts/train_phone_confusion.sh --check   recount into a temporary file and cmp it with the committed table
#
# Builds the tool in $VOCALIP_BUILD_DIR (default: build/). Takes about a minute, mostly alignment.
exec "$(dirname "$0")/grid_derived.sh" train_phone_confusion data/recognition/en_confusion.tsv "$@"
