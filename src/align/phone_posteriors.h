#pragma once
// Frame-level phone posteriors of a recording, from vocalip's own senone scorer of the pocketsphinx-en-us model:
// per 10 ms frame, the softmax over the context-independent phones of each phone's best state log-likelihood (times
// a scale, 1 by default). No search and no language model: evidence that does not commit to one phone sequence, for
// the lips from the voice alone (synth/lip_regression.h). Each stretch of at most kPosteriorStretchSeconds is
// scored with its own cepstral mean, as the model was trained on utterances.
#include <memory>
#include <optional>

#include "align/aligner.h"
#include "audio/audio.h"
#include "core/frame_posteriors.h"

namespace vocalip {

// The log-likelihoods as they are: one phone has most of the mass on most frames, and the regression's taps, means
// over 50 ms, make them soft. Flatter posteriors did worse on the GRID validation folds (bench/synthesis_accuracy
// --voice-only, regressed height r with ridge 1e-4: 0.684 at 1, 0.667 at 3, 0.661 at 0.1; with 1e-3: 0.681 at 1, 0.673
// at 0.3, 0.529 at 0.1).
inline constexpr double kPosteriorScale = 1;
inline constexpr double kPosteriorStretchSeconds = 30;

class PhonePosteriorScorer {
 public:
  explicit PhonePosteriorScorer(const AlignerOptions& options = {});  // loads the acoustic model; throws Error
  ~PhonePosteriorScorer();

  // Audio at another rate than 16 kHz is resampled. Empty audio gives no frames. progress: the share of the audio
  // scored, every 5 s of it and at the end (it may throw to stop the scoring).
  FramePosteriors score(const Audio& audio, double scale = kPosteriorScale, const Progress& progress = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The posteriors that synthesis regresses lips from beside a transcript's phones (SynthesisOptions::posteriors,
// transcript_regression_weight): English audio only (the regression is learnt on English); none for Japanese or
// empty audio. scorer: one to reuse (null: a new one). Throws Error as the scorer's constructor does.
std::optional<FramePosteriors> transcript_lip_posteriors(const Audio& audio, Language language,
                                                         PhonePosteriorScorer* scorer = nullptr, const Progress& progress = {});

}  // namespace vocalip
