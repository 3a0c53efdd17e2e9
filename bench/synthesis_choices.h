#pragma once
// What one synthesis_accuracy run tries (--set NAME=VALUE): an option of "this method" and its ablations, of training
// (speaker_balance, max_instances_per_key, outlier_sigmas) or adaptation (target_prior_peaks, base_instances_kept); the lip
// regression's choices (regression_ridge, posterior_scale, regression_reach, regression_step, regression_weight: the
// share of the regressed lips in the mixed row; transcript_regression_weight, transcript_features) and the live path's
// (live_ahead, live_ridge, live_history, live_seam, live_closure_threshold); and the validation folds' training
// speakers (fewer_fold_speakers).
#include <string>

#include "align/phone_loop.h"
#include "align/phone_posteriors.h"
#include "core/frame_posteriors.h"
#include "core/timeline.h"
#include "stream/streaming_lip_sync.h"
#include "synth/synthesize.h"
#include "training/adapt.h"
#include "training/lip_regression_training.h"
#include "training/train.h"

namespace vocalip::bench {

struct RegressionChoice {
  double ridge = kRegressionRidge, posterior_scale = kPosteriorScale, weight = 0.5, loop_entry_cost = kPhoneLoopEntryCost,
         transcript_weight = kTranscriptRegressionWeight;
  // With a transcript, the regression's features: 0 the posteriors (as animate), 1 the aligned phones, 2 both (an
  // experiment: one class per phone, 1 for the aligned phone at the frame).
  int transcript_features = 0;
  int reach = kRegressionReachFrames, step = kRegressionStepFrames;
  // Live: how far ahead the taps reach, the ridge, and the s of phones before the frame in each window.
  int live_ahead = kLiveRegressionAheadFrames;
  double live_ridge = kRegressionRidge, live_history = StreamOptions{}.live_recognition_history;
  double live_seam = StreamOptions{}.live_seam_seconds, live_closure_threshold = StreamOptions{}.live_closure_threshold;
};

struct Choices {
  SynthesisOptions synthesis;
  TrainingOptions training;
  AdaptationOptions adaptation;
  RegressionChoice regression;
  // Each validation fold's model also leaves out this many more of the small speakers (the next ones after the fold's
  // own, in grid_fold_speakers order, cyclic): how the validation figures grow with the number of training speakers.
  int fewer_fold_speakers = 0;
};

// Applies one NAME=VALUE; throws Error for an unknown name or a malformed assignment.
void set_choice(Choices& choices, const std::string& assignment);

// The regression's features with a transcript (RegressionChoice::transcript_features): the posteriors themselves (0),
// the aligned phones as "posteriors" at the posteriors' frame times, 1 for the phone the frame lies in (1), or both (2).
FramePosteriors transcript_features(const Timeline& timeline, const FramePosteriors& posteriors, int kind);

}  // namespace vocalip::bench
