#pragma once
// English timing from text alone: espeak-ng speaks the text (no audio out) and its phoneme events give
// the durations, matched onto the transcript's ARPAbet phones by an edit-distance alignment of the two
// readings (espeak's mapped through data/text/espeak_to_arpabet.tsv). Phones espeak says differently keep
// its timing; phones it does not say get this utterance's typical duration for them; words it says that the
// transcript lacks are left out. Pauses come from espeak's (punctuation), moved to the nearest word boundary.
#include <string_view>

#include "core/timeline.h"
#include "text/transcript.h"

namespace vocalip {
// The timeline starts at 0 with a short leading and trailing "sil"; its phones are exactly the transcript's,
// in order, each at least 10 ms. Thread-safe (espeak-ng calls are serialised). Throws Error if the
// transcript has no phones or a phone outside the English set.
Timeline english_timeline_from_text(std::string_view text, const Transcript& transcript);
}  // namespace vocalip
