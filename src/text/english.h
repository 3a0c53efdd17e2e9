#pragma once
// English front end: normalisation (numbers, abbreviations, punctuation, contractions; see
// english_normaliser.h), pronunciations from the CMU dictionary shipped by pocketsphinx-en-us (a word's first
// variant, stress removed), and for words it lacks espeak-ng's en-us reading mapped to ARPAbet
// (data/text/espeak_to_arpabet.tsv). Never fails on an unknown word; a token nothing can say (an emoji) is
// dropped. The default dictionary is searched in place (mapped, never parsed: a run reads only the lines it looks
// up); a dictionary given by path is read whole in the constructor. read() and normalise() are const and
// thread-safe.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "text/transcript.h"

namespace vocalip {

class EnglishFrontEnd {
 public:
  // The pocketsphinx-en-us cmudict (default_dictionary()), whose words are in byte order: throws Error if it is
  // unreadable or empty; a line with a phone outside data/phones/en.tsv throws (naming the line) when looked up.
  EnglishFrontEnd();
  // dictionary: a CMU-format dictionary in any order ("word PH PH", variants "word(2) ..."; cmudict-0.7b's
  // capitals, stress digits and ";;;" comments are accepted). Throws Error if it is unreadable, empty, or uses a
  // phone outside data/phones/en.tsv (naming the line).
  explicit EnglishFrontEnd(const std::filesystem::path& dictionary);
  ~EnglishFrontEnd();
  EnglishFrontEnd(EnglishFrontEnd&&) noexcept;
  EnglishFrontEnd& operator=(EnglishFrontEnd&&) noexcept;

  static std::filesystem::path default_dictionary();

  // Text -> normalised words (lower case, digits spelled out, punctuation dropped). A letter said by its
  // name is written "x." as in the dictionary ("U.S." -> "u." "s.").
  std::vector<std::string> normalise(std::string_view text) const;
  // The dictionary's first pronunciation of a normalised word (lower case), stress removed; nullopt if it lacks it.
  std::optional<std::vector<std::string>> dictionary_pronunciation(std::string_view word) const;
  // Text -> words with ARPAbet phones (stress removed). Throws Error only if the text has no speakable word.
  Transcript read(std::string_view text) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vocalip
