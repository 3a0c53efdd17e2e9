#pragma once
// Training of the vocalic-unit model from measured lips with phone timelines (DESIGN.md, "Vocalic lip-motion units").
// Deterministic: the same utterances give the same model, whatever their order.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/timeline.h"
#include "model/unit_model.h"
#include "tracks/lip_track.h"

namespace vocalip {

struct TrainingUtterance {
  std::string speaker;
  std::string id;  // unique within the speaker
  LipTrack lips;   // gaps already bridged (read_lip_track does that)
  Timeline timeline;
};

struct TrainingOptions {
  // Representatives kept per key. Leave-one-speaker-out validation, pooled speech-frame height r trajectory / shown:
  // 8 -> 0.756 / 0.732, 16 -> 0.763 / 0.739, 32 -> 0.769 / 0.743, 64 -> 0.768 / 0.740 (with R coronal). Six
  // speakers' instances of a key differ more than one speaker's did: a wider choice fits more contexts.
  int max_instances_per_key = 32;
  std::array<uint16_t, 3> samples_per_part = {8, 12, 8};
  // A unit whose features lie more than this many robust standard deviations (1.4826 MAD) from the median of its
  // speaker's units of the same vowel target is dropped as a tracking or alignment outlier.
  double outlier_sigmas = 5.0;
  // Phone parts with fewer peaks keep the phone set's default target.
  int min_peaks_to_decide_target = 10;
  // How far speakers are balanced against each other in the target shapes and the choice of representatives: each
  // unit weighs 1 / (its speaker's accepted units)^speaker_balance (0: every unit alike, so the speaker with most
  // data weighs most; 1: every speaker alike). Chosen on the leave-one-speaker-out validation (pooled speech-frame
  // height r of the trajectory, bench/run_synthesis_accuracy.sh): 0 -> 0.701, 0.5 -> 0.683 (before unit selection's
  // typicality cost: 0 -> 0.672, 0.25 -> 0.660, 0.5 -> 0.649, 1 -> 0.611). The small GRID speakers' lips are
  // tracked less cleanly (lip/audio r 0.23-0.55 against 0.64 for s1): weighting them up brings in their noise more
  // than their manner.
  double speaker_balance = 0;
};

// Each speaker is normalised on their own neutral and range (training/speaker_normalisation.h). Throws Error if there
// are no utterances, a speaker's lips cannot be normalised, or no unit survives.
UnitModel train_model(const std::vector<TrainingUtterance>& utterances, const TrainingOptions& options = {});

}  // namespace vocalip
