#pragma once
// English front end: normalisation (numbers, abbreviations, punctuation, contractions; see
// english_normaliser.h), pronunciations from the CMU dictionary shipped by pocketsphinx-en-us (a word's first
// variant, stress removed), and for words it lacks espeak-ng's en-us reading mapped to ARPAbet
// (data/text/espeak_to_arpabet.tsv). Never fails on an unknown word; a token nothing can say (an emoji) is
// dropped. Load once (the whole dictionary is read in the constructor, about 30 ms); read() and normalise()
// are const and thread-safe.
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "text/transcript.h"

namespace vocalip {

class EnglishFrontEnd {
 public:
  // dictionary: a CMU-format dictionary ("word PH PH", variants "word(2) ..."; cmudict-0.7b's capitals,
  // stress digits and ";;;" comments are accepted). Default: the pocketsphinx-en-us cmudict. Throws Error if
  // it is unreadable, empty, or uses a phone outside data/phones/en.tsv (naming the line).
  explicit EnglishFrontEnd(const std::filesystem::path& dictionary = default_dictionary());
  ~EnglishFrontEnd();
  EnglishFrontEnd(EnglishFrontEnd&&) noexcept;
  EnglishFrontEnd& operator=(EnglishFrontEnd&&) noexcept;

  static std::filesystem::path default_dictionary();

  // Text -> normalised words (lower case, digits spelled out, punctuation dropped). A letter said by its
  // name is written "x." as in the dictionary ("U.S." -> "u." "s.").
  std::vector<std::string> normalise(std::string_view text) const;
  // Text -> words with ARPAbet phones (stress removed). Throws Error only if the text has no speakable word.
  Transcript read(std::string_view text) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vocalip
