#pragma once
// Adapting a trained model to one person from a little of their lips (about a minute of captured video): the result
// keeps every unit of the base model and adds the person as a speaker of their own, normalised on their own neutral
// and range; their target shapes move from the base model's toward their own peaks (a MAP estimate: the more peaks of
// a vowel they have, the more the shape is theirs), and where they have units of a key, the key offers theirs first,
// next to the base model's.
#include <vector>

#include "model/unit_model.h"
#include "training/train.h"

namespace vocalip {

// One utterance holds too few closures and vowels to find a person's neutral and range.
inline constexpr size_t kMinAdaptationUtterances = 2;

struct AdaptationOptions {
  TrainingOptions training;  // how the person's units are cut and checked
  // Chosen on a split of grid-adapt (bench/run_synthesis_accuracy.sh --grid-adapt: the default model adapted to
  // the odd or even half of s4's videos, scored on the other half; pooled speech-frame height r of what the weights
  // show, 0.745 unadapted).
  // The base model's target shape counts as this many of the person's peaks: K = (n K_person + p K_base) / (n + p).
  // 3 -> 0.771, 10 -> 0.775, 30 -> 0.773.
  double target_prior_peaks = 10;
  // Of a key where the person has units, how many of the base model's representatives stay next to theirs: 0 ->
  // 0.734, 4 -> 0.755, 8 -> 0.759, 16 -> 0.775 (the default model then kept 16 a key, so 16 kept them all); with 32
  // a key, 16 -> 0.834, 32 -> 0.829. Their units alone are too few to choose from; next to the base's, unit
  // selection takes theirs where they fit.
  int base_instances_kept = 16;
};

// Throws Error (and changes nothing) if there are fewer than kMinAdaptationUtterances, they are of more than one
// speaker, the speaker is already in the base model, their lips cannot be normalised, or not one of their units is
// usable.
UnitModel adapt_model(const UnitModel& base, const std::vector<TrainingUtterance>& utterances,
                      const AdaptationOptions& options = {});

}  // namespace vocalip
