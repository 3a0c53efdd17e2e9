#pragma once
// A timeline from text alone (no audio). English: phone durations from espeak-ng's phoneme events while it
// speaks the text, matched onto the transcript's ARPAbet phones. Japanese: Open JTalk's durations where its
// voice is installed, else per-phone duration statistics (data/durations/ja.tsv, derived from JSUT labels).
#include <string_view>

#include "core/timeline.h"
#include "text/transcript.h"

namespace vocalip {

// text: what the transcript was read from. The timeline starts at 0 with a short leading and trailing pause.
Timeline timeline_from_text(std::string_view text, const Transcript& transcript);

}  // namespace vocalip
