#pragma once
// Private to align/: the senone scores of a PocketSphinx PTM model, computed only for the senones the search
// asks for. The arithmetic is PocketSphinx's ptm_mgau.c (5prealpha): for each codebook a wanted senone uses,
// each stream's Gaussian log densities in float, in the same order of operations (so the values are the same
// bits), truncated to integers; its top-N densities (-topn); densities in score units relative to the best
// of the active codebooks, clamped; a senone's stream score the table log-add of its top-N mixture weight plus
// density; the sum over streams, relative to the best scored senone. The densities are computed for all the
// Gaussians of a codebook at once, vectorised across Gaussians (AVX-512, AVX2 or SSE2, chosen at run time).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "align/ptm_model_file.h"

namespace vocalip::align {

class SenoneScorer {
 public:
  // senone_codebook: each senone's codebook (its base phone). log_base: PocketSphinx's -logbase.
  SenoneScorer(PtmModel model, std::vector<int> senone_codebook, int top_n, double log_base);

  int senone_count() const { return model_.senones; }
  int stream_count() const { return int(model_.stream_dims.size()); }
  const std::vector<int>& stream_dims() const { return model_.stream_dims; }

  // Writes costs[senone] for each of senones (lower is better, 0 for the best of them; other entries are
  // left as they were). feature: one vector per stream. Duplicates in senones are allowed.
  void score(const float* const* feature, std::span<const int> senones, std::int16_t* costs);

  // Forgets the earlier frames: which Gaussians were each codebook's best decides between Gaussians of equal
  // density, as in PocketSphinx, so an utterance's scores depend on the frames before it unless reset.
  void reset();

 private:
  struct Top {
    std::int32_t density;
    std::int32_t score;
  };
  void evaluate_codebook(int codebook, const float* const* feature);

  PtmModel model_;
  std::vector<int> senone_codebook_;
  int top_n_;
  std::array<std::uint8_t, 256> log_add_{};  // -log(1 + base^-d) in score units, as PocketSphinx's 8-bit table
  std::vector<float> densities_;             // scratch: one codebook stream's log densities
  std::vector<std::uint8_t> flags_;          // scratch: which Gaussians may enter the top N
  std::vector<std::int32_t> scores_;         // scratch: the same, truncated to integers
  std::vector<Top> top_;                     // [codebook][stream][top_n]
  std::vector<std::int32_t> kept_;           // [codebook][stream][top_n]: the Gaussians of top_ when last evaluated
  std::vector<std::uint32_t> evaluated_;     // per codebook: the call that last evaluated it
  std::vector<int> active_;                  // codebooks evaluated by this call
  std::vector<int> totals_;                  // scratch: the senones' costs before the best is subtracted
  std::uint32_t call_ = 0;
};

}  // namespace vocalip::align
