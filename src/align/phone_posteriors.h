#pragma once
// Frame-level phone posteriors of a recording, from vocalip's own senone scorer of the pocketsphinx-en-us model:
// per 10 ms frame, the softmax over the context-independent phones of each phone's best state log-likelihood, scaled
// by kPosteriorScale. No search and no language model: evidence that does not commit to one phone sequence, for
// the lips from the voice alone (synth/lip_regression.h). Each stretch of at most kPosteriorStretchSeconds is
// scored with its own cepstral mean, as the model was trained on utterances.
#include <memory>

#include "align/aligner.h"
#include "audio/audio.h"
#include "core/frame_posteriors.h"

namespace vocalip {

// The acoustic log-likelihoods are sums over frames of correlated features: taken as they are, one phone has
// nearly all the mass on every frame. Scaled down, the runners-up keep some (chosen on the GRID validation
// folds, bench/synthesis_accuracy --voice-only).
inline constexpr double kPosteriorScale = 0.1;
inline constexpr double kPosteriorStretchSeconds = 30;

class PhonePosteriorScorer {
 public:
  explicit PhonePosteriorScorer(const AlignerOptions& options = {});  // loads the acoustic model; throws Error
  ~PhonePosteriorScorer();

  // Audio at another rate than 16 kHz is resampled. Empty audio gives no frames.
  FramePosteriors score(const Audio& audio, double scale = kPosteriorScale);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vocalip
