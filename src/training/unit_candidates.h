#pragma once
// One speaker's vocalic units cut from their measured lips: the step training and adaptation share. Each vocalic span
// of a timeline (model/vocalic_units.h) becomes a unit whose trajectory is the speaker's lips, normalised by their
// SpeakerModel, sampled per part; spans that cannot be cut, and outliers among the rest, are counted as dropped in
// the SpeakerModel.
#include <string>
#include <vector>

#include "core/timeline.h"
#include "model/unit_model.h"
#include "training/speaker_normalisation.h"
#include "training/train.h"

namespace vocalip {

struct UnitCandidate {
  Unit unit;
  Language language = Language::English;
  std::string default_target;  // the phone set's target of the span (a model may
                               // map the phone elsewhere)
  LipPoint peak;               // the vowel sample furthest from neutral
};

struct SpeakerUnits {
  SpeakerModel speaker;  // normalisation and counts
  std::vector<UnitCandidate> accepted;
};

// The speaker's normalisation (from the takes whose alignment is not low-confidence) and accepted units, each with
// Unit::speaker = speaker_index. Low-confidence utterances give no unit (counted as dropped). Throws Error
// (speaker_normalisation) when the speaker's lips cannot be normalised.
SpeakerUnits cut_speaker_units(const std::string& name, const std::vector<const TrainingUtterance*>& utterances,
                               uint32_t speaker_index, const TrainingOptions& options);

// Up to k representatives of a pool of units: greedy weighted facility location over their trajectories.
// Deterministic; returns positions in `pool`, in pool order.
std::vector<size_t> pick_representatives(const std::vector<const Unit*>& pool, const std::vector<double>& weight, size_t k);

}  // namespace vocalip
