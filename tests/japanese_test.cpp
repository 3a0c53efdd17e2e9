// Japanese front end: kana rules, dictionary readings (particles, long vowels, devoicing), numbers,
// latin letters, punctuation, the real transcripts, thread safety.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <future>
#include <sstream>

#include "core/error.h"
#include "phones/phone_set.h"
#include "test_support.h"
#include "text/japanese.h"
#include "text/kana.h"

namespace vocalip {
namespace {

using Phones = std::vector<std::string>;

const JapaneseFrontEnd& front_end() {
  static const JapaneseFrontEnd instance;
  return instance;
}

Phones all_phones(const Transcript& transcript) {
  Phones phones;
  for (const Word& word : transcript.words) phones.insert(phones.end(), word.phones.begin(), word.phones.end());
  return phones;
}

Phones read_phones(std::string_view text) { return all_phones(front_end().read(text)); }

std::string utf8(char32_t c) {
  std::string out;
  if (c < 0x10000) {
    out += char(0xE0 | (c >> 12));
    out += char(0x80 | ((c >> 6) & 0x3F));
    out += char(0x80 | (c & 0x3F));
  }
  return out;
}

bool contains_run(const Phones& phones, const Phones& run) {
  return std::search(phones.begin(), phones.end(), run.begin(), run.end()) != phones.end();
}

// The 18 real transcripts of ../shared/data/ja-speech (not the romanised *.reading.txt files).
std::vector<std::string> real_transcripts() {
  std::vector<std::string> texts;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(testing::shared_data() / "ja-speech")) {
    std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".txt" && name.find(".reading.") == std::string::npos)
      texts.push_back(testing::read_file(entry.path()));
  }
  return texts;
}

// ---- kana_to_phonemes ---------------------------------------------------------------------------------

TEST(KanaToPhonemes, HiraganaReadsLikeKatakana) {
  EXPECT_EQ(kana_to_phonemes("きょうはいいてんき"), kana_to_phonemes("キョウハイイテンキ"));
  EXPECT_EQ(kana_to_phonemes("ゔぁいおりん"), kana_to_phonemes("ヴァイオリン"));
}

TEST(KanaToPhonemes, SmallYaYuYoMakeOnePalatalConsonant) {
  EXPECT_EQ(kana_to_phonemes("きゃ"), (Phones{"ky", "a"}));
  EXPECT_EQ(kana_to_phonemes("しゅ"), (Phones{"sh", "u"}));
  EXPECT_EQ(kana_to_phonemes("ちょ"), (Phones{"ch", "o"}));
  EXPECT_EQ(kana_to_phonemes("りゅ"), (Phones{"ry", "u"}));
  EXPECT_EQ(kana_to_phonemes("ぴょ"), (Phones{"py", "o"}));
  // Without the small kana, the same characters are two morae.
  EXPECT_EQ(kana_to_phonemes("きや"), (Phones{"k", "i", "y", "a"}));
}

TEST(KanaToPhonemes, SokuonIsClosureAndMoraicNasalIsN) {
  EXPECT_EQ(kana_to_phonemes("きって"), (Phones{"k", "i", "cl", "t", "e"}));
  EXPECT_EQ(kana_to_phonemes("ほん"), (Phones{"h", "o", "N"}));
}

TEST(KanaToPhonemes, LongVowelMarkLengthensThePreviousVowel) {
  EXPECT_EQ(kana_to_phonemes("スーパー"), (Phones{"s", "u:", "p", "a:"}));
  EXPECT_EQ(kana_to_phonemes("キョー"), (Phones{"ky", "o:"}));
  EXPECT_TRUE(kana_to_phonemes("ー").empty());  // nothing to lengthen
}

TEST(KanaToPhonemes, SmallVowelsWriteForeignSounds) {
  EXPECT_EQ(kana_to_phonemes("ファ"), (Phones{"f", "a"}));
  EXPECT_EQ(kana_to_phonemes("ティ"), (Phones{"t", "i"}));
  EXPECT_EQ(kana_to_phonemes("ウェ"), (Phones{"w", "e"}));
  EXPECT_EQ(kana_to_phonemes("ぁ"), (Phones{"a"}));  // alone, a small vowel is its vowel
}

TEST(KanaToPhonemes, DevoicingMarkDevoicesTheVowelBeforeIt) {
  EXPECT_EQ(kana_to_phonemes("デス’"), (Phones{"d", "e", "s", "U"}));
}

TEST(KanaToPhonemes, RejectsTextThatIsNotKana) {
  EXPECT_THROW(kana_to_phonemes("漢字"), Error);
  EXPECT_THROW(kana_to_phonemes("abc"), Error);
}

TEST(KanaToPhonemes, EveryKanaReadsIntoThePhoneSet) {
  const PhoneSet& set = phone_set(Language::Japanese);
  std::vector<std::pair<char32_t, char32_t>> blocks = {{U'ぁ', U'ゖ'}, {U'ァ', U'ヶ'}};
  for (auto [first, last] : blocks)
    for (char32_t c = first; c <= last; ++c) {
      Phones phones = kana_to_phonemes(utf8(c));
      EXPECT_FALSE(phones.empty()) << utf8(c);
      for (const auto& phone : phones) EXPECT_NE(set.find(phone), nullptr) << utf8(c) << " -> " << phone;
    }
}

// ---- Front end ----------------------------------------------------------------------------------------

TEST(JapaneseFrontEnd, ReadsTheRealSampleTranscript) {
  VOCALIP_REQUIRE_SHARED_DATA("julius-segkit-sample-ja/sample.txt");
  std::string text = testing::read_file(testing::shared_data() / "julius-segkit-sample-ja/sample.txt");
  // きょーわいいてんきだ: ー makes a long vowel; いい stays two vowels, as the dictionary gives it.
  EXPECT_EQ(read_phones(text), (Phones{"ky", "o:", "w", "a", "i", "i", "t", "e", "N", "k", "i", "d", "a"}));
}

// Found by fuzz/japanese_fuzzer: a point before digits was joined into the number run, which then had no
// reading (an empty optional was read). The point is not part of the number; the digits still read.
TEST(JapaneseFrontEnd, PointBeforeDigitsIsNotJoinedIntoTheNumber) {
  EXPECT_EQ(read_phones(".11"), read_phones("11"));
}

TEST(JapaneseFrontEnd, ReadsKanjiByTheDictionaryPronunciation) {
  Transcript transcript = front_end().read("今日は良い天気ですね");
  ASSERT_GE(transcript.words.size(), 6u);
  EXPECT_EQ(transcript.words[0].text, "今日");
  EXPECT_EQ(transcript.words[0].phones, (Phones{"ky", "o:"}));  // pronunciation キョー, not reading キョウ
  EXPECT_EQ(transcript.words[1].phones, (Phones{"w", "a"}));    // the particle は
  EXPECT_EQ(read_phones("天気"), kana_to_phonemes("テンキ"));
  EXPECT_TRUE(contains_run(all_phones(transcript), {"d", "e", "s", "U", "n", "e"}));  // です devoiced
}

TEST(JapaneseFrontEnd, ReadsParticlesAsSpokenButOnlyAsParticles) {
  Transcript transcript = front_end().read("花は部屋へ本を");
  ASSERT_EQ(transcript.words.size(), 6u);
  EXPECT_EQ(transcript.words[0].phones, kana_to_phonemes("ハナ"));
  EXPECT_EQ(transcript.words[1].phones, (Phones{"w", "a"}));
  EXPECT_EQ(transcript.words[2].phones, kana_to_phonemes("ヘヤ"));  // へ inside a word is he
  EXPECT_EQ(transcript.words[3].phones, (Phones{"e"}));
  EXPECT_EQ(transcript.words[5].phones, (Phones{"o"}));
  EXPECT_EQ(read_phones("はい"), kana_to_phonemes("ハイ"));  // は inside a word is ha
}

TEST(JapaneseFrontEnd, ReadingsAreKatakanaWithParticlesAsSpoken) {
  EXPECT_EQ(front_end().readings("今日は"), (std::vector<std::string>{"キョー", "ワ"}));
}

TEST(JapaneseFrontEnd, DevoicesBetweenVoicelessConsonants) {
  EXPECT_TRUE(contains_run(read_phones("読みました"), {"sh", "I", "t", "a"}));
  EXPECT_TRUE(contains_run(read_phones("読みます"), {"m", "a", "s", "U"}));
  EXPECT_TRUE(contains_run(read_phones("行きました"), {"m", "a", "sh", "I", "t", "a"}));
}

TEST(JapaneseFrontEnd, ReadsDigitsAsJapaneseNumbers) {
  EXPECT_EQ(read_phones("123"), kana_to_phonemes("ヒャクニジューサン"));
  EXPECT_EQ(read_phones("１２３"), read_phones("123"));  // MeCab splits full-width digits; they are one number
  EXPECT_EQ(read_phones("300"), kana_to_phonemes("サンビャク"));
  EXPECT_EQ(read_phones("8000"), kana_to_phonemes("ハッセン"));
  EXPECT_EQ(read_phones("10000"), kana_to_phonemes("イチマン"));
  EXPECT_EQ(read_phones("2024"), kana_to_phonemes("ニセンニジューヨン"));
  EXPECT_EQ(read_phones("1,000"), kana_to_phonemes("セン"));
  EXPECT_EQ(read_phones("3.5"), kana_to_phonemes("サンテンゴ"));
  EXPECT_EQ(read_phones("0"), kana_to_phonemes("ゼロ"));
}

TEST(JapaneseFrontEnd, SpellsLatinWordsTheDictionaryLacks) {
  Transcript transcript = front_end().read("ABCです");
  ASSERT_FALSE(transcript.words.empty());
  EXPECT_EQ(transcript.words[0].text, "ABC");
  EXPECT_EQ(transcript.words[0].phones, kana_to_phonemes("エービーシー"));
  EXPECT_EQ(read_phones("mp3"), kana_to_phonemes("エムピーサン"));
}

TEST(JapaneseFrontEnd, PunctuationIsNotAWordAndUnreadableTextIsNoted) {
  EXPECT_EQ(read_phones("今日は、「晴れ」。"), read_phones("今日は晴れ"));
  std::vector<std::string> notes;
  Transcript transcript = front_end().read("☃です", &notes);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("☃"), std::string::npos);
  EXPECT_EQ(all_phones(transcript), kana_to_phonemes("デス’"));
}

TEST(JapaneseFrontEnd, TextWithoutWordsIsAnError) {
  for (const char* text : {"", "   ", "。、！？", "「」"}) EXPECT_THROW(front_end().read(text), Error) << text;
}

TEST(JapaneseFrontEnd, ReadsEveryRealTranscriptIntoThePhoneSet) {
  VOCALIP_REQUIRE_SHARED_DATA("ja-speech");
  std::vector<std::string> texts = real_transcripts();
  ASSERT_EQ(texts.size(), 18u);
  const PhoneSet& set = phone_set(Language::Japanese);
  for (const std::string& text : texts) {
    std::vector<std::string> notes;
    Transcript transcript = front_end().read(text, &notes);
    // Only a kanji the dictionary lacks (嗤 in one of them) may be dropped; brackets are silently not words.
    for (const auto& note : notes) EXPECT_NE(note.find("'嗤'"), std::string::npos) << text << ": " << note;
    EXPECT_GE(transcript.words.size(), 3u) << text;
    Phones phones = all_phones(transcript);
    for (const auto& phone : phones) EXPECT_NE(set.find(phone), nullptr) << text << ": " << phone;
    for (size_t i = 2; i < phones.size(); ++i)  // never two devoiced morae in a row
      EXPECT_FALSE(std::isupper(phones[i][0]) && phones[i] != "N" && std::isupper(phones[i - 2][0]) && phones[i - 2] != "N")
          << text;
  }
}

TEST(JapaneseFrontEnd, ReadIsThreadSafe) {
  std::vector<std::string> texts = {"今日は良い天気ですね", "東京へ行きました", "１２３個のりんご", "スマートフォンはスマホと略される。"};
  std::vector<Transcript> expected;
  for (const auto& text : texts) expected.push_back(front_end().read(text));
  std::vector<std::future<bool>> runs;
  for (int thread = 0; thread < 4; ++thread)
    runs.push_back(std::async(std::launch::async, [&] {
      bool same = true;
      for (int round = 0; round < 50; ++round)
        for (size_t i = 0; i < texts.size(); ++i) same = same && front_end().read(texts[i]).words == expected[i].words;
      return same;
    }));
  for (auto& run : runs) EXPECT_TRUE(run.get());
}

TEST(JapaneseFrontEnd, MissingDictionaryIsAnErrorThatSaysWhatToInstall) {
  try {
    JapaneseFrontEnd missing("/nonexistent/dictionary");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("open-jtalk-mecab-naist-jdic"), std::string::npos);
  }
}

TEST(HasPauseMark, FindsJapaneseAndAsciiPunctuation) {
  EXPECT_TRUE(has_pause_mark("、"));
  EXPECT_TRUE(has_pause_mark("です。"));
  EXPECT_TRUE(has_pause_mark("?"));
  EXPECT_FALSE(has_pause_mark("「」"));
  EXPECT_FALSE(has_pause_mark("きょう"));
}

}  // namespace
}  // namespace vocalip
