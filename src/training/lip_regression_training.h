#pragma once
// Learning the lip regression (synth/lip_regression.h) from measured lips: ridge regression of each frame's lips,
// in the speaker's model units, on the phone posterior features around it. The sums of the normal equations add up
// utterance by utterance and speaker by speaker, so a leave-one-speaker-out fold costs one solve, not a new pass.
#include <optional>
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

// Live (stream/, 150 ms look-ahead): the taps reach back as far, but ahead only to the newest posterior that a stream
// has scored when it decides a frame. A frame at t is decided once the audio to t + 0.15 s is in, fed to the front end
// in whole 10 ms blocks (up to 10 ms less), whose newest scored frame lies at least kLivePosteriorLagSeconds behind it
// (align/live_phone_posteriors.h); the lips at t are interpolated from the 100 Hz samples either side, the later one's
// nearest posterior frame up to 1 frame after t's. Worked out over every frame at 25, 30 and 60 fps: 9 frames past
// t's frame always exist. So the last tap's centre is 7 frames ahead (its 5 frames reach 9), the taps every 5 frames
// back from there to the reach (7, 2, ..., -23: frames -25 to +9).
inline constexpr int kLiveRegressionAheadFrames = 7;

// Taps every step frames out to reach frames either side; or, given ahead, every step frames back from ahead to
// reach frames behind.
LipRegression lip_regression_layout(std::vector<std::string> classes, int reach = kRegressionReachFrames,
                                    int step = kRegressionStepFrames, std::optional<int> ahead = std::nullopt);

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
