#pragma once
// Lip-motion estimation (the poster's eq. 1). Each vocalic span of the timeline (model/vocalic_units.h) gets
// one unit instance j_i of its key (with back-off) and a scale a_i; each of the unit's three parts is
// time-warped onto the span's new durations. Neighbouring units overlap on the consonants between them, and
//   E(j, a) = sum over overlaps of  integral |a_i x_i - a_{i+1} x_{i+1}|^2 + tau^2 |a_i x_i' - a_{i+1} x_{i+1}'|^2 dt
//             + prior * sum_i (a_i - 1)^2
// (D and G of the poster; tau = gradient_time_scale makes the two terms commensurate). Unit selection adds a
// target cost per instance (another phone of the same vowel target, timing far from the instance's own),
// as unit-selection synthesis does; it does not depend on a, so the scale problem stays eq. 1's.
//
// Minimisation alternates two exact steps from a = 1: the instances by dynamic programming over the chain
// (Viterbi; with the scales fixed, the pairwise costs are exact), then the scales by the tridiagonal solve
// (synth/unit_scales.h). Neither step can raise E, so it stops when the instances no longer change. The first
// round therefore picks the instances that fit best at unit scale, which is what a unit is in the data.
// With a selection temperature, each span then plays the mean of its candidates weighted by their probability
// under exp(-E / T) (forward-backward over the chain at those scales): another speaker's one best chain is a
// worse prediction of a new speaker's lips than what the well-fitting instances share.
//
// The overlaps are then cross-faded (raised cosine) into one trajectory. Where no unit covers the time (pauses
// beyond a unit's own silence context, before the first and after the last unit) the mouth relaxes to neutral
// within relax_seconds, so it is closed in long pauses and only dips in short ones.
#include <cstdint>
#include <vector>

#include "core/timeline.h"
#include "model/unit_model.h"
#include "model/vocalic_units.h"
#include "synth/bilabial_closure.h"
#include "synth/lip_trajectory.h"

namespace vocalip {

// Internal sample rate of the estimated trajectory (the lips move below 10 Hz; 100 Hz resolves phone edges).
inline constexpr double kLipMotionRate = 100;

enum class UnitSelection { Viterbi, FirstInstance };  // FirstInstance: the ablation without unit selection
enum class ScaleSolver { Exact, GradientDescent };     // GradientDescent: the poster's solver, as an ablation

struct LipMotionOptions {
  UnitSelection selection = UnitSelection::Viterbi;
  ScaleSolver solver = ScaleSolver::Exact;
  // Defaults chosen on a development split of the GRID training data with forced-aligned timelines (s1 alone, before
  // issue 11); typicality_cost on the leave-one-speaker-out validation (synthesis_accuracy --set NAME=VALUE).
  double scale_prior = 0.2;            // model units^2 * s: a 10 % scale change costs about two poor joins
  double gradient_time_scale = 0.02;   // s
  // A part is stretched at most this much; beyond that it plays at this stretch and holds (the vowel in its
  // middle, a context at its far end), because a long vowel is a held mouth, not a slow-motion one.
  double max_stretch = 2.5;
  // Target cost of unit selection, added to eq. 1's join cost: an instance of another phone of the same
  // target (AE for AA, the first half of AY for AA) or one warped far from its own timing fits worse.
  // Per unit whose source phone (or diphthong half) differs: 0.01 on s1 alone; on the leave-one-speaker-out
  // validation (pooled speech height r of the trajectory) 0.01 -> 0.701, 0.03 -> 0.709, 0.1 -> 0.710, 0.3 -> 0.710.
  double phone_mismatch_cost = 0.1;
  double duration_mismatch_cost = 0.02;  // times sum over parts of log(new / source duration)^2
  // Times the instance's mean squared distance from its key's median trajectory (model units^2): prefers the
  // instances typical of the key, whichever speaker they come from, over its unusual ones. Leave-one-speaker-
  // out validation, pooled speech-frame height r of the trajectory: 0 -> 0.672, 0.05 -> 0.694, 0.1 -> 0.701,
  // 0.2 -> 0.693, 0.4 -> 0.692, 1 -> 0.690.
  double typicality_cost = 0.1;
  // Model units^2 * s, as E. 0: each span plays the instance of least E (the poster's argmin). Above 0 it plays
  // the mean of its candidates weighted by their probability under exp(-E / T) at the chosen scales
  // (synth/instance_selection.h): the mean over all choices, of which the least E is the limit at T = 0. Leave-
  // one-speaker-out validation, pooled speech height r trajectory / shown: 0 -> 0.711 / 0.707, 0.01 -> 0.739 /
  // 0.724, 0.03 -> 0.743 / 0.726, 0.1 -> 0.734 / 0.713.
  double selection_temperature = 0.03;
  // s: neighbours closer than this still cross-fade over at least this long. It also bridges the short
  // pauses (30-60 ms) the aligner puts between words spoken in one breath: the mouth does not relax there.
  double min_overlap = 0.1;
  double relax_seconds = 0.5;  // s: from any opening to neutral in a pause (GRID speakers relax slowly)
  // The timeline's first / last segment is where the utterance starts / ends: a pause there moves between
  // neutral and the speech within its own length, so the mouth is at rest at the very start / end. False
  // for a window cut from a longer stream (streaming), where the speech goes on beyond it.
  bool rest_at_start = true;
  bool rest_at_end = true;
  // Model units per second, in width and in height. A unit warped onto a span much shorter than its own
  // plays its motion faster than lips move (a 150 ms vowel's closing squeezed into 50 ms); beyond this speed the
  // trajectory is slowed (lip_motion.cpp, limit_speed), and where the timeline starts or ends on a pause it
  // leaves or reaches rest no faster either. GRID's lips open and close at up to about 10. 0: no limit.
  double max_speed = 15;
  // Bilabials must close the mouth. The units carry the closure where the data does; where the estimate
  // stays above closed_height through a p/b/m segment, its height is pulled to 0 around closure_centre.
  bool enforce_bilabial_closure = true;
  // s: the closure is centred this far ahead of the p/b/m's middle (synth/bilabial_closure.h). 0 live, where a
  // closure is found at most the look-ahead before its frames go out.
  double closure_lead = kClosureLeadSeconds;
  // Model units. About as closed as the measured mouth in relaxed pauses (their 90th percentile height is
  // about 0.35 in the default model's units): a unit that gets that low already closes; pulling it further
  // down to 0 made the estimate worse on the development split.
  double closed_height = 0.3;
};

struct PlacedUnit {
  VocalicSpan span;
  UnitKey key;      // as requested, with the model's vowel target
  int backoff = 0;  // of the key whose instances were used (UnitLookup::backoff)
  uint32_t unit = 0;  // index into UnitModel::units: the instance of least E (the most probable one)
  double scale = 1;
};

struct LipMotion {
  LipTrajectory trajectory;  // at kLipMotionRate, covering the timeline
  std::vector<PlacedUnit> units;
  double cost = 0;  // E (with the target cost) at the chosen instances and scales
};

// Throws Error for timelines check_timeline() rejects and for vowels the model has no unit for.
LipMotion estimate_lip_motion(const Timeline& timeline, const UnitModel& model, const LipMotionOptions& options = {});

// Rising raised-cosine cross-fade: 0 at u <= 0, 1 at u >= 1, smooth in between.
double raised_cosine(double u);

}  // namespace vocalip
