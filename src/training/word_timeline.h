#pragma once
// A phone timeline from word timings alone: the documented fallback for corpora (and users) that have word
// alignments but no phone alignment. Each word's span is shared among its phones in proportion to typical
// phone durations (approximate TIMIT means, see word_timeline.cpp). Forced alignment (align/) is better
// wherever audio is available; this is what training used before the aligner existed, and what a user with
// word timings from another tool can use.
#include <string>
#include <vector>

#include "core/timeline.h"

namespace vocalip {

struct TimedWord {
  double start = 0;  // seconds
  double end = 0;    // seconds, > start
  std::string text;
  std::vector<std::string> phones;  // phones of the language's set; empty = a pause
};

// Throws Error for unsorted or overlapping words, empty spans, or phones not in the language's set.
// Gaps between words become pauses. Pause words merge with neighbouring pauses.
Timeline timeline_from_word_alignment(const std::vector<TimedWord>& words, Language language = Language::English);

}  // namespace vocalip
