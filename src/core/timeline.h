#pragma once
// The phoneme timeline: the plain data that flows from text/ and align/ to synthesis and export.
// Time is seconds as double; frames exist only at the edges.
#include <string>
#include <vector>

namespace vocalip {

enum class Language { English, Japanese };

// One phone of the utterance's language (ARPAbet for English, Open JTalk/Julius phonemes for Japanese),
// or the pause symbol "sil".
struct PhoneSegment {
  double start = 0;  // seconds
  double end = 0;    // seconds, > start
  std::string phone;
  std::string word;  // the word this phone belongs to ("" for pauses)
  bool operator==(const PhoneSegment&) const = default;
};

struct Timeline {
  Language language = Language::English;
  std::vector<PhoneSegment> segments;  // sorted, non-overlapping
  // Mean per-frame acoustic score of the alignment (log-likelihood per frame, higher is better) and
  // whether it is too low to trust; 0 and false for timelines that did not come from audio.
  double confidence = 0;
  bool low_confidence = false;
  // The phones were recognised from the voice alone (no transcript): English phones, words empty.
  bool recognised = false;
};

inline constexpr const char* kPause = "sil";

}  // namespace vocalip
