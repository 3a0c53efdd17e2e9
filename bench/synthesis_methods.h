#pragma once
// The methods the synthesis accuracy benchmark compares (bench/synthesis_accuracy.cpp): this method, and two
// baselines from timing alone with the same model's target shapes.
#include <functional>

#include "core/timeline.h"
#include "model/unit_model.h"
#include "synth/lip_trajectory.h"
#include "synth/synthesize.h"

namespace vocalip::bench {

// What a method produces for one utterance: the trajectory and the lips its weights show, as functions of time.
struct Estimate {
  std::function<LipSample(double)> trajectory;
  std::function<LipSample(double)> shown;
};

// Baseline: each vowel holds its target over its segment, with linear ramps between (as MMDAgent-EX lip keys):
// through consonants from one vowel to the next, to neutral within a pause.
Estimate hold_and_ramp(const Timeline& timeline, const UnitModel& model);

// Baseline: Gaussian interpolation of the vowel targets from timing alone (as Yano et al. 2007): one Gaussian per
// vowel segment at its centre, sigma half its length, weights summed and clamped to [0, 1].
Estimate gaussian_interpolation(const Timeline& timeline, const UnitModel& model);

// This method: synthesize() with the options given.
Estimate from_synthesis(const Timeline& timeline, const UnitModel& model, const SynthesisOptions& options);

}  // namespace vocalip::bench
