#pragma once
// A transcript read into phones: the output of the text front ends and the input of alignment.
#include <string>
#include <string_view>
#include <vector>

#include "core/timeline.h"

namespace vocalip {

struct Word {
  std::string text;                 // the word as written (normalised), for labels
  std::vector<std::string> phones;  // phones of the language's phone set (data/phones/<lang>.tsv)
  bool operator==(const Word&) const = default;
};

struct Transcript {
  Language language = Language::English;
  std::vector<Word> words;
};

// "en", "ja" or "auto"; auto picks Japanese when the text contains kana or kanji, else English.
Language choose_language(std::string_view lang_option, std::string_view text);

}  // namespace vocalip
