#pragma once
// Japanese front end: kanji/kana text -> readings with MeCab and the Open JTalk dictionary
// (open-jtalk-mecab-naist-jdic) -> kana -> Julius/Open JTalk phonemes (data/phones/ja.tsv).
//
// Each word is read by the dictionary's pronunciation field, which already says particles as spoken
// (は wa, へ e, を o) and long vowels with ー (今日 キョー). Words the dictionary lacks are read from
// their surface: kana as written, digits as Japanese numbers, latin letters spelled (data/text/*.tsv);
// anything else is dropped with a note. Pause punctuation (data/text/ja_pause_marks.tsv) is not a word:
// the aligner finds pauses itself. Long vowels are only those written ー (いい stays i i, as the
// dictionary gives it). i and u are devoiced (I, U) where the dictionary marks it (です’) and between
// voiceless consonants, as Open JTalk does. Load once; read() is thread-safe.
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "text/transcript.h"

namespace vocalip {

class JapaneseFrontEnd {
 public:
  // Throws Error if the dictionary cannot be loaded.
  explicit JapaneseFrontEnd(const std::filesystem::path& dictionary_dir = default_dictionary_dir());
  ~JapaneseFrontEnd();
  JapaneseFrontEnd(JapaneseFrontEnd&&) noexcept;
  JapaneseFrontEnd& operator=(JapaneseFrontEnd&&) noexcept;

  // $VOCALIP_MECAB_DIC, else the Open JTalk dictionary of Debian's open-jtalk-mecab-naist-jdic.
  static std::filesystem::path default_dictionary_dir();

  // Text -> katakana reading of each word (as the dictionary reads it, particles as spoken; the
  // devoicing mark ’ kept where the dictionary gives it).
  std::vector<std::string> readings(std::string_view text) const;
  // Text -> words with Japanese phonemes. Throws Error if the text has no readable word. If notes is
  // given, it receives one line for every piece of text that was dropped because it has no reading.
  Transcript read(std::string_view text, std::vector<std::string>* notes = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vocalip
