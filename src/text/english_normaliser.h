#pragma once
// English text -> the words a speaker says: lower case, numbers, times, money and abbreviations spelled out
// (abbreviations and symbols from data/text/en_abbreviations.tsv), punctuation dropped, hyphenated words
// split, apostrophes kept inside words ("don't") and dropped around them (quotes, "the dogs'").
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace vocalip {

struct SpokenWord {
  std::string text;      // lower case; a letter said by its name is "x." as the CMU dictionary spells it
  std::string spelling;  // as written, case kept: what espeak-ng reads when the dictionary lacks the word
};

// Whether a word is in the pronunciation dictionary: keeps "'cause" and "goin'" whole.
using IsKnownWord = std::function<bool(std::string_view)>;

class EnglishNormaliser {
 public:
  // Loads the abbreviation table; throws Error if it is malformed.
  EnglishNormaliser();

  std::vector<SpokenWord> normalise(std::string_view text, const IsKnownWord& is_known) const;

  struct Abbreviation {
    std::vector<std::string> spoken;
    std::vector<std::string> spoken_before_lower_case;  // empty: same as spoken
  };
  using AbbreviationTable = std::map<std::string, Abbreviation, std::less<>>;

 private:
  AbbreviationTable abbreviations_;
};

}  // namespace vocalip
