#pragma once
// Learning the lip regression (synth/lip_regression.h) from measured lips: ridge regression of each frame's lips,
// in the speaker's model units, on the phone posterior features around it. The sums of the normal equations add up
// utterance by utterance and speaker by speaker, so a leave-one-speaker-out fold costs one solve, not a new pass.
#include <vector>

#include "core/frame_posteriors.h"
#include "model/unit_model.h"
#include "synth/lip_regression.h"
#include "training/train.h"

namespace vocalip {

// How far around the first and last spoken phone the measured lips are targets; beyond, the target is the mouth at
// rest (a rig rests closed, while many people rest with their lips apart).
inline constexpr double kRegressionSpeechMarginSeconds = 0.1;

// The window: taps every step frames out to reach frames either side, each the mean over step frames (so the window
// is covered without gaps); the ridge. Chosen on the GRID validation folds (bench/synthesis_accuracy --voice-only).
inline constexpr int kRegressionReachFrames = 25;
inline constexpr int kRegressionStepFrames = 5;
// (ridge: height r 0.684 at 1e-4, 0.683 at 1e-5, 0.681 at 1e-3 with posterior scale 1; at scale 0.1 1e-3 gave 0.529.)
inline constexpr double kRegressionRidge = 1e-4;

LipRegression lip_regression_layout(std::vector<std::string> classes, int reach = kRegressionReachFrames,
                                    int step = kRegressionStepFrames);

class LipRegressionSums {
 public:
  explicit LipRegressionSums(LipRegression layout);  // classes, taps, tap_frames; coefficients ignored

  // Adds each validly tracked lip frame of the utterance, normalised with its speaker's model, as a target for the
  // posteriors' frame nearest its time. The utterance's (forced-aligned) timeline says where its speech is, and where
  // its bilabials are: the "closed" target.
  void add(const TrainingUtterance& utterance, const SpeakerModel& speaker, const FramePosteriors& posteriors);
  LipRegressionSums& operator+=(const LipRegressionSums& other);

  // The coefficients minimising the squared error plus ridge * frames * |w|^2 (the bias unpenalised). Throws Error
  // if no frame was added.
  LipRegression solve(double ridge) const;
  double frames() const { return count_; }

 private:
  LipRegression layout_;
  double count_ = 0;
  std::vector<double> gram_, cross_;  // X'X (lower triangle) and X'Y, features^2 and features x 3, column-major
};

}  // namespace vocalip
