#pragma once
// English front end: normalisation (numbers, abbreviations, punctuation, contractions), pronunciations from
// the CMU dictionary shipped by pocketsphinx-en-us, espeak-ng (mapped to ARPAbet) for words it lacks.
// Never fails on an unknown word. Load once; read() is const and thread-safe.
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "text/transcript.h"

namespace vocalip {

class EnglishFrontEnd {
 public:
  // dictionary: a CMU-format dictionary (default: the pocketsphinx-en-us cmudict). Throws Error if unreadable.
  explicit EnglishFrontEnd(const std::filesystem::path& dictionary = default_dictionary());
  ~EnglishFrontEnd();
  EnglishFrontEnd(EnglishFrontEnd&&) noexcept;
  EnglishFrontEnd& operator=(EnglishFrontEnd&&) noexcept;

  static std::filesystem::path default_dictionary();

  // Text -> normalised words (lower case, digits spelled out, punctuation dropped).
  std::vector<std::string> normalise(std::string_view text) const;
  // Text -> words with ARPAbet phones (stress removed). Throws Error only if the text has no words at all.
  Transcript read(std::string_view text) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vocalip
