#pragma once
// Lips from the voice alone by regression (no phone sequence): the lip width and height at a frame, in model units,
// as a linear function of the phone posteriors (core/frame_posteriors.h) in a window around it. Learnt from GRID's
// measured lips (training/lip_regression_training.h, data/recognition/en_lip_regression.tsv): it does what audio-
// driven lip sync does, but its targets are real lips, and it never commits to one phone where the recogniser is
// unsure, so its errors are soft ones.
//
// Features of frame f: for each tap offset o, the mean of each class's posterior over the tap_frames frames centred
// on f + o (frames beyond the recording repeat its first or last one); a bias term first.
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "core/frame_posteriors.h"
#include "synth/lip_trajectory.h"

namespace vocalip {

struct LipRegression {
  std::vector<std::string> classes;  // the posteriors' classes, in feature order
  std::vector<int> taps;             // frame offsets of the window's taps
  int tap_frames = 5;
  // [0] width, [1] height: the bias, then one coefficient per tap and class (tap-major).
  std::array<std::vector<double>, 2> coefficients;
  size_t features() const { return 1 + taps.size() * classes.size(); }
  bool operator==(const LipRegression&) const = default;
};

// Features of every frame, frames x features, row by row. posteriors' classes must be the regression's (any
// order); throws Error naming the first one missing.
std::vector<double> regression_features(const FramePosteriors& posteriors, const LipRegression& layout);

// The regressed lips at kLipMotionRate from 0 to duration (the frame nearest each sample's time). No frames: the
// mouth at rest. Throws Error as regression_features does.
LipTrajectory regress_lips(const FramePosteriors& posteriors, const LipRegression& regression, double duration);

// The file format (data/recognition/en_lip_regression.tsv): rows "classes NAME...", "taps OFFSET...",
// "tap_frames N", "width BIAS COEFFICIENT...", "height ..."; '#' comments. Throws Error naming source and line.
LipRegression parse_lip_regression(std::string_view tsv, std::string_view source);
std::string lip_regression_tsv(const LipRegression& regression, std::string_view comment);

// English: data/recognition/en_lip_regression.tsv, parsed on first use. Empty (no classes) if none is embedded.
const LipRegression& default_lip_regression();

}  // namespace vocalip
