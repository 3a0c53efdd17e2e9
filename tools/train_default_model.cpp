// Trains the default model from the GRID corpus and writes it (scripts/train_default_model.sh runs this):
//
//   train_default_model GRID_DIR OUTPUT
//
// Prints to stdout how the aligned phones agree with GRID's word alignment, which utterances were dropped for
// a low-confidence alignment, and the model summary (vocalip model info); progress goes to stderr.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "core/error.h"
#include "training/grid_training.h"
#include "model/model_file.h"
#include "model/model_info.h"

namespace {

// The mean of aligned - GRID, and the mean, median, 95th percentile and max of |aligned - GRID| in ms, and the share within two and three frames.
std::string agreement(std::vector<double> differences) {
  if (differences.empty()) return "none compared";
  double signed_mean = 0;
  for (double d : differences) signed_mean += d * 1000 / static_cast<double>(differences.size());
  for (double& d : differences) d = std::abs(d) * 1000;
  std::sort(differences.begin(), differences.end());
  double mean = 0;
  for (double d : differences) mean += d / static_cast<double>(differences.size());
  auto share_within = [&](double ms) {
    auto inside = std::upper_bound(differences.begin(), differences.end(), ms + 1e-6) - differences.begin();
    return 100.0 * static_cast<double>(inside) / static_cast<double>(differences.size());
  };
  char line[320];
  std::snprintf(line, sizeof line, "%zu boundaries, signed mean %+.1f ms; |difference| mean %.1f ms, median %.1f ms, 95th percentile %.1f ms, max %.1f ms; within 20 ms %.1f %%, 30 ms %.1f %%",
                differences.size(), signed_mean, mean, differences[differences.size() / 2], differences[differences.size() * 95 / 100],
                differences.back(), share_within(20), share_within(30));
  return line;
}

// The utterance's edges are reported apart, because that is where the two alignments disagree most: the
// aligner lets the closure of an utterance-initial stop ("place", "bin") absorb part of the leading silence,
// GRID's alignment starts "lay" and "set" up to 0.45 s before the audio's energy rises, and the two place the
// end of the last word's fading sound differently.
void print_boundary_agreement(const std::vector<std::vector<double>>& per_utterance) {
  std::vector<double> all, edges, between_words;
  for (const std::vector<double>& differences : per_utterance)
    for (size_t k = 0; k < differences.size(); ++k) {
      all.push_back(differences[k]);
      (k == 0 || k + 1 == differences.size() ? edges : between_words).push_back(differences[k]);
    }
  std::printf("word boundaries, aligned - GRID's word alignment:\n  all: %s\n  utterance edges (first start, last end): %s\n"
              "  the others: %s\n",
              agreement(all).c_str(), agreement(edges).c_str(), agreement(between_words).c_str());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: train_default_model GRID_DIR OUTPUT\n";
    return 2;
  }
  try {
    int last_percent = -1;
    auto progress = [&](double share) {
      int percent = static_cast<int>(share * 100);
      if (percent / 10 != last_percent / 10) std::cerr << "aligning the GRID training split: " << percent << " %\n";
      last_percent = percent;
    };
    vocalip::AlignedGridCorpus corpus = vocalip::align_grid_corpus(argv[1], vocalip::GridSplit::Training, progress);
    std::printf("training utterances aligned: %zu; low-confidence alignments dropped: %zu\n", corpus.utterances.size(),
                corpus.low_confidence.size());
    for (const std::string& id : corpus.low_confidence) std::printf("  low confidence: %s\n", id.c_str());
    print_boundary_agreement(corpus.word_boundary_differences);
    const vocalip::UnitModel model = vocalip::train_model(corpus.utterances);
    vocalip::save_model(model, argv[2]);
    std::printf("model file: %s, %zu bytes\n%s", argv[2], vocalip::serialize_model(model).size(), vocalip::model_info(model).c_str());
  } catch (const vocalip::Error& e) {
    std::cerr << "train_default_model: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
