#include "training/grid_training.h"

namespace vocalip {

AlignedGridCorpus align_grid_corpus(const std::filesystem::path& grid_dir, GridSplit split, const Progress& progress) {
  const std::vector<GridUtteranceId> ids = grid_utterances(grid_dir, split);
  AlignedGridCorpus corpus;
  // One aligner for the split: an Aligner's result for an utterance depends on that utterance alone, not on
  // which others it aligned before or their order (tests/aligner_test.cpp checks it).
  Aligner aligner;
  for (size_t i = 0; i < ids.size(); ++i) {
    TrainingUtterance& utterance = corpus.utterances.emplace_back(load_grid_utterance(grid_dir, ids[i], &aligner));
    if (utterance.timeline.low_confidence) {
      corpus.low_confidence.push_back(ids[i].speaker + "/" + ids[i].id);
      corpus.word_boundary_differences.emplace_back();
    } else {
      corpus.word_boundary_differences.push_back(word_boundary_differences(utterance.timeline, read_grid_alignment(grid_dir, ids[i])));
    }
    if (progress) progress(static_cast<double>(i + 1) / static_cast<double>(ids.size()));
  }
  return corpus;
}

}  // namespace vocalip
