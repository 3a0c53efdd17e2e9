#pragma once
// The synthesis stage: phoneme timeline + unit model -> lip motion (eq. 1) -> blend weights (eq. 2).
// A pure function over plain data: no global state, safe to call from many threads with one shared const
// model.
#include <vector>

#include "core/frame_posteriors.h"
#include "core/timeline.h"
#include "model/unit_model.h"
#include "synth/blend_weights.h"
#include "synth/lip_motion.h"
#include "synth/lip_regression.h"
#include "synth/lip_trajectory.h"
#include "synth/phone_confusion.h"
#include "synth/weight_track.h"

namespace vocalip {

inline constexpr double kMinFps = 1;
inline constexpr double kMaxFps = 240;

// The units say how lips move through the phones; the voice says something of how this speaker moved them. Chosen
// on the GRID validation folds (bench/synthesis_accuracy --voice-only, "with the transcript, regressed lips mixed
// in", pooled speech height r traj / shown): 0 (units alone) 0.743 / 0.726, 0.2 0.760 / 0.737, 0.3 0.763 / 0.738,
// 0.4 0.763 / 0.737, 0.5 0.758 / 0.733, 0.7 0.737 / 0.717; s3 left out 0.640 -> 0.710, s1's held-out sentences
// 0.819 -> 0.822 (the model of 16 instances a key; with 32 a key and r rounded, 0.2 / 0.3 / 0.4: 0.768 / 0.745, 0.774 /
// 0.747, 0.769 / 0.741, the units alone 0.757 / 0.752). A regression on the aligned phones as well (--set transcript_features=2)
// does better on GRID, 0.774 / 0.752 at 0.5, but worse on speech unlike GRID's (bench/mocha_lips.py: 0.453 against 0.531 here;
// the units alone 0.240): windows of aligned phones learn GRID's 51 words, not lips in general.
inline constexpr double kTranscriptRegressionWeight = 0.3;

struct SynthesisOptions {
  double fps = 30;  // output frame rate, kMinFps .. kMaxFps
  LipMotionOptions motion;
  BlendOptions blend;
  // Rig shapes beyond the five vowels, e.g. {"closed", {0, -0.05}, {"bilabial"}} or a f/v shape on
  // "labiodental" segments. Their weights follow the vowels' in the track.
  std::vector<BlendTarget> extra_targets;
  // A recognised timeline (Timeline::recognised) gets the lips expected under the recogniser's confusions
  // (synth/expected_lip_motion.h): the mean of this many draws; 0 takes its phones as they are. confusion: null
  // for the embedded table of the timeline's language (default_phone_confusion); phones it has no row for are kept
  // as they are.
  int recognition_samples = 64;
  const PhoneConfusion* confusion = nullptr;
  // The recording's frame-level phone posteriors (align/phone_posteriors.h), for a recognised English timeline: its
  // lip motion is then regressed from them (synth/lip_regression.h; regression: null for the embedded English one),
  // mixed with the expected lips above: regression_weight of the regressed, the rest of the expected (which are
  // not computed at weight 1). The blend weights are fitted on the recognised timeline either way, with the
  // regression's closures added.
  const FramePosteriors* posteriors = nullptr;
  const LipRegression* regression = nullptr;
  double regression_weight = 1;
  // English with a transcript (a timeline not recognised) and posteriors: the share of the regressed lips mixed into
  // the unit-selected ones (0: posteriors unused). The transcript's bilabials close the mouth; none are added.
  double transcript_regression_weight = kTranscriptRegressionWeight;
  // Peaks of the regression's "closed", less height_weight times its height, above the threshold become bilabials for
  // the blend fit (synth/lip_regression.h).
  double regressed_closure_threshold = kRegressedClosureThreshold;
  double regressed_closure_height_weight = kRegressedClosureHeightWeight;
};

struct SynthesisResult {
  LipMotion motion;                  // eq. 1: the estimated trajectory at kLipMotionRate and its units
  std::vector<BlendTarget> targets;  // the K_n the weights refer to, in weight-track order
  WeightTrack weights;               // eq. 2, frame k at k / fps, from 0 to the end of the timeline
  LipTrajectory lip;                 // the estimated trajectory at the same frames
  LipTrajectory reproduction;        // sum_n K_n w_n at the same frames: the lips the weights show
  // Lips regressed from the voice alone: the centres of the closures the regression added for the blend fit (s).
  std::vector<double> regressed_closures;
};

// Throws Error for an fps out of range, invalid extra targets, and everything estimate_lip_motion rejects.
SynthesisResult synthesize(const Timeline& timeline, const UnitModel& model, const SynthesisOptions& options = {});

}  // namespace vocalip
