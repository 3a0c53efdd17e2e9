#pragma once
// The vocalic-unit model: what training learns from measured lips and synthesis reads. Plain data; the file
// format is in model/model_file.h and docs/model-format.md. Numbers are float because that is what the file
// stores: a loaded model equals the one that was saved.
//
// Lip values are displacements from the speaker's neutral (closed, relaxed) mouth in speaker-normalised
// units: width and height divided by the interocular distance, minus the neutral, divided by the speaker's
// range (SpeakerModel). Height 0 is the closed mouth; height 1 is a wide-open vowel for that speaker.
#include <array>
#include <compare>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/timeline.h"

namespace vocalip {

inline constexpr const char* kAnyContext = "*";

// (left context, vowel target, right context). Contexts are consonant groups, "sil", "vowel" (see
// model/vocalic_units.h) or kAnyContext in back-off keys.
struct UnitKey {
  std::string left;
  std::string vowel;
  std::string right;
  auto operator<=>(const UnitKey&) const = default;
  std::string text() const { return left + "-" + vowel + "-" + right; }
};

struct LipPoint {
  float width = 0;
  float height = 0;
  bool operator==(const LipPoint&) const = default;
};

// Sub-segments of a unit: left context, vowel, right context.
enum UnitPart { kLeftPart = 0, kVowelPart = 1, kRightPart = 2 };

struct Unit {
  UnitKey key;
  std::string phone;   // the vowel phone it came from (English: ARPAbet)
  int phone_part = 0;  // 0, or 1 for the second half of a diphthong
  uint32_t speaker = 0;  // index into UnitModel::speakers
  std::string utterance;
  float start = 0;  // source time of the unit's start in its utterance, seconds
  std::array<float, 3> durations{};  // seconds, per part
  // Per part, the trajectory sampled at UnitModel::samples_per_part points evenly over the part's own
  // normalised time [0, 1] (both ends included), so each part can be time-warped on its own.
  std::array<std::vector<LipPoint>, 3> parts;
  bool operator==(const Unit&) const = default;
};

struct SpeakerModel {
  std::string name;
  float neutral_width = 0;   // interocular units
  float neutral_height = 0;  // interocular units
  float width_scale = 1;     // interocular units per model unit
  float height_scale = 1;
  uint32_t utterances = 0;     // used for training
  uint32_t units_found = 0;    // vocalic spans in those utterances
  uint32_t units_accepted = 0;  // after the drops below; the pool representatives are picked from
  std::map<std::string, uint32_t> dropped;  // reason -> count
  bool operator==(const SpeakerModel&) const = default;
};

struct TargetShape {
  std::string name;  // a i u e o
  LipPoint shape;    // displacement at the vowel peak
  uint32_t peaks = 0;  // how many vowel peaks it was learned from (0: none; shape is then zero)
  bool operator==(const TargetShape&) const = default;
};

// Which target a vowel phone (each part of a diphthong) is closest to, decided from measured peaks.
struct VowelTarget {
  std::string phone;
  std::vector<std::string> targets;  // one per part
  std::vector<uint32_t> peaks;       // per part: peaks the decision rests on
  std::vector<bool> learned;         // per part: false = too few peaks, the phone set's default was kept
  bool operator==(const VowelTarget&) const = default;
};

struct KeyInstances {
  std::vector<uint32_t> units;  // indices into UnitModel::units, the key's representatives
  uint32_t pool = 0;            // how many accepted instances they were picked from
  bool operator==(const KeyInstances&) const = default;
};

struct UnitModel {
  std::array<uint16_t, 3> samples_per_part{};
  std::vector<SpeakerModel> speakers;
  std::vector<TargetShape> targets;       // in phones/groups.tsv order
  std::vector<VowelTarget> vowel_targets;  // English vowels, in phones/en.tsv order
  std::vector<Unit> units;
  // Exact keys, and back-off keys with kAnyContext on one or both sides (precomputed at training).
  std::map<UnitKey, KeyInstances> instances;
  bool operator==(const UnitModel&) const = default;
};

struct UnitLookup {
  UnitKey key;  // the key whose instances were found (the request itself unless backed off)
  const KeyInstances* instances = nullptr;
  int backoff = 0;  // 0 exact, 1 one side generalised, 2 vowel only
};

// Instances for a key, backing off to (left, vowel, *) or (*, vowel, right) — whichever keeps the more
// lip-constraining context (context_rank) — then (*, vowel, *). Throws Error if the vowel has no unit.
UnitLookup find_units(const UnitModel& model, const UnitKey& key);

// The target of a vowel phone part: for English as the model decided it from data, otherwise (and for
// vowels the model has no entry for) the phone set's. Throws Error for unknown phones.
std::string vowel_target(const UnitModel& model, Language language, const std::string& phone, int part);

}  // namespace vocalip
