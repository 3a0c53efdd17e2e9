#pragma once
// Training of the vocalic-unit model from measured lips with phone timelines (DESIGN.md, "Vocalic lip-motion
// units"). Deterministic: the same utterances give the same model, whatever their order.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "capture/lip_track.h"
#include "core/timeline.h"
#include "model/unit_model.h"

namespace vocalip {

struct TrainingUtterance {
  std::string speaker;
  std::string id;  // unique within the speaker
  LipTrack lips;   // gaps already bridged (read_lip_track does that)
  Timeline timeline;
};

struct TrainingOptions {
  int max_instances_per_key = 16;  // representatives kept per key
  std::array<uint16_t, 3> samples_per_part = {8, 12, 8};
  // A unit whose features lie more than this many robust standard deviations (1.4826 MAD) from the median of
  // its speaker's units of the same vowel target is dropped as a tracking or alignment outlier.
  double outlier_sigmas = 5.0;
  // Phone parts with fewer peaks keep the phone set's default target.
  int min_peaks_to_decide_target = 10;
};

// Throws Error if there are no utterances, a speaker has no valid frames in pauses and speech, or no unit
// survives.
UnitModel train_model(const std::vector<TrainingUtterance>& utterances, const TrainingOptions& options = {});

}  // namespace vocalip
