#pragma once
// How a phone timeline is cut into vocalic units: one unit per vowel segment (a diphthong gives two), with
// the context on each side. Training and synthesis both use this, so a unit is cut the same way when it is
// learned and when it is placed.
//
// Rules:
// - Each phone takes its lip group (phones/phone_set.h); a vowel with two targets (a diphthong) becomes two
//   vowel segments of equal length, one per target.
// - The consonants between two vowels (or between a vowel and a pause) form one context, named after the most
//   lip-visible group among them (kLipDominance): in "bin blue" the cluster N B L between IH and UW is
//   bilabial for both units, so the closure of B is inside both.
// - Two vowels in a row (also the halves of a diphthong) give the context "vowel"; each unit's context span
//   is the neighbouring vowel's half next to it, so neighbouring units overlap on the transition.
// - A pause gives the context "sil", spanning at most kPauseContextSeconds of the pause next to the vowel;
//   the start and end of the timeline count as pauses (with an empty span).
#include <array>
#include <string>
#include <vector>

#include "core/timeline.h"

namespace vocalip {

inline constexpr const char* kVowelContext = "vowel";
inline constexpr double kPauseContextSeconds = 0.2;

// Consonant groups from most to least visible on the lips; a cluster's context is its first group here.
inline constexpr std::array<const char*, 6> kLipDominance = {"bilabial", "labiodental", "rounded",
                                                             "postalveolar", "coronal", "velar"};

struct VocalicSpan {
  size_t segment = 0;  // index of the vowel phone in the timeline
  int part = 0;        // 0, or 1 for the second half of a diphthong
  std::string phone;
  std::string target;  // the phone set's target for this part (a model may map the phone differently)
  std::string left;    // context: a consonant group, "sil" or "vowel"
  std::string right;
  // left-context start, vowel start, vowel end, right-context end (seconds, non-decreasing)
  std::array<double, 4> bounds{};
  double duration(int sub_segment) const { return bounds[sub_segment + 1] - bounds[sub_segment]; }
};

// Throws Error for unknown phones (from the phone set).
std::vector<VocalicSpan> vocalic_spans(const Timeline& timeline);

// Rank of a context in kLipDominance (consonant groups), then "sil", then "vowel": lower = more constraining.
int context_rank(const std::string& context);

}  // namespace vocalip
