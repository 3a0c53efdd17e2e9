#pragma once
// Lips from the voice alone by regression (no phone sequence): the lip width and height at a frame, in model units,
// as a linear function of the phone posteriors (core/frame_posteriors.h) in a window around it. Learnt from GRID's
// measured lips (training/lip_regression_training.h, data/recognition/en_lip_regression.tsv): it does what audio-
// driven lip sync does, but its targets are real lips, and it never commits to one phone where the recogniser is
// unsure, so its errors are soft ones.
//
// Features of frame f: for each tap offset o, the mean of each class's posterior over the tap_frames frames centred
// on f + o (frames beyond the recording repeat its first or last one); a bias term first.
//
// A third output, "closed", regresses whether the lips are shut for a p/b/m there (1 in the force-aligned bilabials
// of the training speech, 0 elsewhere): the recogniser finds bilabials poorly, and a rig's mouth closes only where
// the blend fit is told of one (synth/blend_weights.h), so each clear peak of it becomes a bilabial for the fit.
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "core/frame_posteriors.h"
#include "core/timeline.h"
#include "synth/lip_trajectory.h"

namespace vocalip {

struct LipRegression {
  std::vector<std::string> classes;  // the posteriors' classes, in feature order
  std::vector<int> taps;             // frame offsets of the window's taps
  int tap_frames = 5;
  // [0] width, [1] height, [2] closed: the bias, then one coefficient per tap and class (tap-major).
  std::array<std::vector<double>, 3> coefficients;
  size_t features() const { return 1 + taps.size() * classes.size(); }
  bool operator==(const LipRegression&) const = default;
};

// Features of every frame, frames x features, row by row. posteriors' classes must be the regression's (any
// order); throws Error naming the first one missing.
std::vector<double> regression_features(const FramePosteriors& posteriors, const LipRegression& layout);

struct RegressedLips {
  LipTrajectory lips;
  std::vector<double> closed;  // at the same samples
};

// The regressed lips at kLipMotionRate from 0 to duration (the frame nearest each sample's time). No frames: the
// mouth at rest. Throws Error as regression_features does.
RegressedLips regress_lips(const FramePosteriors& posteriors, const LipRegression& regression, double duration);

// Closures found by the regression: how high a peak of the evidence ("closed" less kRegressedClosureHeightWeight times
// the regressed height) must be, how far apart two must be, and how long the bilabial segment made of one is. Chosen
// on the GRID validation folds (bench/synthesis_accuracy --voice-only, a rig's mouth shut at the transcript's p/b/m,
// per speaker; pooled shown height r): "closed" alone: none 38-83 %, 0.649; 0.5 62-98 %, 0.648; 0.4 69-100 %, 0.646;
// 0.3 81-100 %, 0.643 (with the mean over instances: 0.3 85.7-100 %, 0.643; 0.25 87.5-100 %, 0.632; 0.2 93.8-100 %,
// 0.618: every speaker above 90 % cost 0.025 of r). Less half the height: 0.15 87.5-100 %, 0.645; 0.1 93.8-100 %,
// 0.642: the open vowels, where "closed" has false peaks, no longer shut, so a lower threshold finds the faint true ones.
inline constexpr double kRegressedClosureThreshold = 0.1;
inline constexpr double kRegressedClosureHeightWeight = 0.5;
inline constexpr double kRegressedClosureSpacingSeconds = 0.1;
inline constexpr double kRegressedClosureSeconds = 0.06;

// The centres of the closures, in time order: every peak of regressed.closed above threshold that is no closer than
// kRegressedClosureSpacingSeconds to a bilabial of the timeline or to the closure before it. Each sample's evidence of a
// closure is its "closed" less height_weight times its regressed height (the lips the regression opens are not shut).
std::vector<double> regressed_closures(const Timeline& timeline, const RegressedLips& regressed,
                                       double threshold = kRegressedClosureThreshold,
                                       double height_weight = kRegressedClosureHeightWeight);

// The timeline with a bilabial ("M", kRegressedClosureSeconds long within the timeline, cut out of the segments it
// overlaps) centred on each of `centres` (in time order, further apart than kRegressedClosureSeconds).
Timeline with_closures(const Timeline& timeline, const std::vector<double>& centres);

// The file format (data/recognition/en_lip_regression.tsv): rows "classes NAME...", "taps OFFSET...",
// "tap_frames N", "width BIAS COEFFICIENT...", "height ...", "closed ..."; '#' comments. Throws Error naming source and line.
LipRegression parse_lip_regression(std::string_view tsv, std::string_view source);
std::string lip_regression_tsv(const LipRegression& regression, std::string_view comment);

// English: data/recognition/en_lip_regression.tsv, parsed on first use. Empty (no classes) if none is embedded.
const LipRegression& default_lip_regression();
// English, live (stream/ without a transcript): data/recognition/en_lip_regression_live.tsv, learnt on the posteriors
// as a live stream scores them (running cepstral mean), its taps reaching no further ahead than a stream's posteriors
// do when a frame is decided (training/lip_regression_training.h). Empty if none is embedded.
const LipRegression& default_live_lip_regression();

}  // namespace vocalip
