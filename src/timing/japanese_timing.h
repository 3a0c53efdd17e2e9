#pragma once
// Japanese timing from text alone: Open JTalk's phone durations where its voice is installed
// (hts-voice-nitech-jp-atr503-m001), otherwise per-phone duration statistics (data/durations/ja.tsv,
// derived from the JSUT corpus by scripts/derive_ja_durations.py).
//
// The result always has the transcript's phones in order, with a leading and a trailing pause, and
// pauses inside where Open JTalk pauses (or, from statistics, at pause punctuation of the text);
// segments are contiguous and of positive length, starting at 0.
#include <string_view>

#include "core/timeline.h"
#include "text/transcript.h"

namespace vocalip {

enum class JapaneseDurations {
  OpenJTalkIfAvailable,  // Open JTalk where open_jtalk_available(), else statistics
  Statistics,            // always the duration statistics
};

Timeline japanese_timeline_from_text(std::string_view text, const Transcript& transcript,
                                     JapaneseDurations durations = JapaneseDurations::OpenJTalkIfAvailable);

// Open JTalk's labels (from open_jtalk_phones or open_jtalk_speak) laid onto the transcript's phones, by
// a dynamic-programming alignment of the two phone sequences: Open JTalk's "o o" becomes the transcript's
// "o:", a voiced/devoiced difference is a cheap substitution, a phone only Open JTalk has gives its time
// to its neighbour, and a phone only the transcript has gets its duration from the statistics. Times stay
// Open JTalk's wherever the phones match, so this is also the reference timeline for synthesised speech.
Timeline timeline_from_open_jtalk_labels(const Timeline& labels, const Transcript& transcript);

// The mean duration in seconds of a Japanese phone (or of "sil") from data/durations/ja.tsv;
// before_pause picks the phrase-final figure where the table has one. Throws Error for an unknown phone.
double japanese_phone_duration(std::string_view phone, bool before_pause);

}  // namespace vocalip
