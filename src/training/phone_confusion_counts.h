#pragma once
// Counting the recogniser's confusions (synth/phone_confusion.h) over utterances that have both a recognised
// timeline (align/phone_recognition.h) and a forced alignment with their transcript.
#include <map>
#include <string>
#include <string_view>

#include "core/timeline.h"

namespace vocalip {

using PhoneConfusionCounts = std::map<std::string, std::map<std::string, long>>;  // recognised -> spoken -> segments

// Adds one count per recognised segment: the aligned phone at the segment's middle (the last one past its end).
void count_phone_confusion(const Timeline& recognised, const Timeline& aligned, PhoneConfusionCounts& counts);

// The rows parse_phone_confusion reads, sorted by phone names, after `comment` (each of its lines gets "# ").
std::string phone_confusion_tsv(const PhoneConfusionCounts& counts, std::string_view comment);

}  // namespace vocalip
