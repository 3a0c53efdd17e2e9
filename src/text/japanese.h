#pragma once
// Japanese front end: kanji/kana text -> readings with MeCab and the Open JTalk dictionary
// (open-jtalk-mecab-naist-jdic) -> kana -> Julius/Open JTalk phonemes (data/phones/ja.tsv).
// Particles are read as spoken (は wa, へ e, を o). Load once; read() is thread-safe.
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "text/transcript.h"

namespace vocalip {

class JapaneseFrontEnd {
 public:
  explicit JapaneseFrontEnd(const std::filesystem::path& dictionary_dir = default_dictionary_dir());
  ~JapaneseFrontEnd();
  JapaneseFrontEnd(JapaneseFrontEnd&&) noexcept;
  JapaneseFrontEnd& operator=(JapaneseFrontEnd&&) noexcept;

  static std::filesystem::path default_dictionary_dir();

  // Text -> katakana reading of each word (as the dictionary reads it, particles corrected).
  std::vector<std::string> readings(std::string_view text) const;
  // Text -> words with Japanese phonemes. Throws Error if the text has no readable word.
  Transcript read(std::string_view text) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Katakana or hiragana -> phonemes (a i u e o, long vowels a: ..., N, cl, ky ...). Pure; exposed for tests.
std::vector<std::string> kana_to_phonemes(std::string_view kana);

}  // namespace vocalip
