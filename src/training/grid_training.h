#pragma once
// Training the default model: the GRID training split (training/grid_corpus.h) with phone timelines from the
// forced aligner, then train_model. Deterministic: one aligner for the split (its results do not depend on
// what it aligned before), no threads, ordered containers only, so the same corpus always gives the same model bytes
// (scripts/train_default_model.sh --check compares them).
#include <filesystem>
#include <string>
#include <vector>

#include "align/aligner.h"
#include "training/grid_corpus.h"
#include "training/train.h"
#include "model/unit_model.h"

namespace vocalip {

struct AlignedGridCorpus {
  // Every utterance of the split, in grid_utterances order; the low-confidence ones are kept so that
  // train_model drops them itself and records their units as dropped ("low_confidence_alignment").
  std::vector<TrainingUtterance> utterances;
  std::vector<std::string> low_confidence;  // "speaker/id" of the utterances whose alignment the aligner flagged
  // How the aligned phones agree with GRID's own word alignment, per utterance (parallel to `utterances`): the
  // aligned minus GRID time, seconds, of each word start and end in order (word_boundary_differences); empty
  // for the flagged utterances.
  std::vector<std::vector<double>> word_boundary_differences;
};

// Loads and aligns every utterance of a split. progress: share of the split's utterances done, after each one.
// Throws Error naming the utterance if one cannot be read or aligned at all.
AlignedGridCorpus align_grid_corpus(const std::filesystem::path& grid_dir, GridSplit split, const Progress& progress = {});

}  // namespace vocalip
