#pragma once
// The phones of a recording without its transcript, as every voice-only command takes them (`animate`, `render`,
// `view`, `batch`, `align`): one place, so that `batch` writes what `animate` writes and `align` the phones `animate`
// fits its weights on. English: the frame-level phone posteriors (kept for synthesis: the lips are regressed from
// them) and a loop over them (phone_loop.h); Japanese: Japanese phone classes decoded from the same posteriors
// (japanese_phone_decoder.h).
// The audio is resampled to 16 kHz once for all of it. Where the recognition is unsure (narrow-band audio, or sound
// that is mostly not speech: recognition_confidence.h), the timeline is low_confidence and the warnings say why.
#include <optional>
#include <string>
#include <vector>

#include "align/aligner.h"
#include "align/phone_posteriors.h"
#include "audio/audio.h"
#include "core/frame_posteriors.h"
#include "core/timeline.h"

namespace vocalip {

struct VoiceOnlyPhones {
  Timeline timeline;  // low_confidence where there are warnings
  std::optional<FramePosteriors> posteriors;
  std::vector<std::string> warnings;  // one line each: kNarrowBandWarning, kUnsureRecognitionWarning
};

// scorer: one to reuse for the posteriors (null: a new one). Throws Error if the audio is empty.
VoiceOnlyPhones voice_only_phones(const Audio& audio, Language language, bool for_synthesis, const Progress& progress = {},
                                  PhonePosteriorScorer* scorer = nullptr);

}  // namespace vocalip
