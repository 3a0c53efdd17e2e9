#pragma once
// English timing from text alone: espeak-ng speaks the text (no audio out) and its phoneme events give
// the durations, matched onto the transcript's ARPAbet phones.
#include <string_view>

#include "core/timeline.h"
#include "text/transcript.h"

namespace vocalip {
Timeline english_timeline_from_text(std::string_view text, const Transcript& transcript);
}  // namespace vocalip
