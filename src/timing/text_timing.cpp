#include "timing/text_timing.h"

#include "timing/english_timing.h"
#include "timing/japanese_timing.h"

namespace vocalip {

Timeline timeline_from_text(std::string_view text, const Transcript& transcript) {
  return transcript.language == Language::Japanese ? japanese_timeline_from_text(text, transcript)
                                                   : english_timeline_from_text(text, transcript);
}

}  // namespace vocalip
