#pragma once
// Japanese timing from text alone: Open JTalk's phone durations where its voice is installed
// (hts-voice-nitech-jp-atr503-m001), otherwise per-phone duration statistics (data/durations/ja.tsv).
#include <string_view>

#include "core/timeline.h"
#include "text/transcript.h"

namespace vocalip {
Timeline japanese_timeline_from_text(std::string_view text, const Transcript& transcript);
}  // namespace vocalip
