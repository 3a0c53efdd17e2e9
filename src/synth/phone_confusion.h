#pragma once
// What the phone recogniser's phones stand for: for each recognised phone, how often the phone really spoken
// (the forced alignment with the transcript, at the recognised segment's middle) is each phone. Counted by
// tools/train_phone_confusion: English on the GRID training split (data/recognition/en_confusion.tsv), Japanese on
// the real speech of ja-speech (data/recognition/ja_confusion.tsv); used by synthesis of recognised timelines
// (synth/expected_lip_motion.h).
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/timeline.h"

namespace vocalip {

struct PhoneConfusion {
  struct Outcome {
    std::string phone;   // spoken
    double probability;  // given the recognised phone; a row's outcomes sum to 1
    bool operator==(const Outcome&) const = default;
  };
  // recognised phone -> its outcomes, in the spoken phones' name order
  std::map<std::string, std::vector<Outcome>, std::less<>> given;
  bool operator==(const PhoneConfusion&) const = default;
};

// recognised -> spoken -> how many recognised segments were that (training/phone_confusion_counts.h counts them).
using PhoneConfusionCounts = std::map<std::string, std::map<std::string, long>>;
PhoneConfusion phone_confusion_from_counts(const PhoneConfusionCounts& counts);

// Parses rows "recognised<TAB>spoken<TAB>count" (count a positive integer; '#' starts a comment). Throws Error
// naming source and line for a malformed row.
PhoneConfusion parse_phone_confusion(std::string_view tsv, std::string_view source);

// The embedded table of the language (data/recognition/en_confusion.tsv or ja_confusion.tsv), parsed on first
// use. Empty if this build has none embedded.
const PhoneConfusion& default_phone_confusion(Language language = Language::English);

}  // namespace vocalip
