#include "text/english.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <thread>

#include "core/error.h"
#include "core/espeak.h"
#include "phones/phone_set.h"
#include "text/espeak_to_arpabet.h"
#include "test_support.h"

namespace vocalip {
namespace {

using Words = std::vector<std::string>;
using Phones = std::vector<std::string>;

// Loading the 135k-entry dictionary is shared by all tests, as an application would share it.
const EnglishFrontEnd& front_end() {
  static const EnglishFrontEnd instance;
  return instance;
}

Words normalise(std::string_view text) { return front_end().normalise(text); }

Phones phones_of(std::string_view word) {
  Transcript transcript = front_end().read(word);
  EXPECT_EQ(transcript.words.size(), 1u) << word;
  return transcript.words.empty() ? Phones{} : transcript.words.front().phones;
}

void expect_all_in_phone_set(const Transcript& transcript) {
  const PhoneSet& english = phone_set(Language::English);
  for (const Word& word : transcript.words) {
    EXPECT_FALSE(word.phones.empty()) << word.text;
    for (const auto& phone : word.phones) {
      EXPECT_NE(english.find(phone), nullptr) << phone << " in " << word.text;
      EXPECT_NE(phone, kPause) << word.text;
    }
  }
}

// A small dictionary in the original cmudict-0.7b style: capitals, stress digits, comments, variants.
std::filesystem::path write_dictionary(const testing::TempDir& dir, const std::string& contents) {
  auto path = dir / "test.dict";
  testing::write_file(path, contents);
  return path;
}

TEST(EnglishNormalise, LowerCasesAndDropsPunctuation) {
  EXPECT_EQ(normalise("Hello, World! (Really?)  Yes; \"quite\"."), (Words{"hello", "world", "really", "yes", "quite"}));
}

TEST(EnglishNormalise, SpellsOutCardinalsUpToBillions) {
  EXPECT_EQ(normalise("0"), (Words{"zero"}));
  EXPECT_EQ(normalise("13 40 99"), (Words{"thirteen", "forty", "ninety", "nine"}));
  EXPECT_EQ(normalise("105"), (Words{"one", "hundred", "five"}));
  EXPECT_EQ(normalise("1,234,567"),
            (Words{"one", "million", "two", "hundred", "thirty", "four", "thousand", "five", "hundred", "sixty",
                   "seven"}));
  EXPECT_EQ(normalise("3,000,000,012"), (Words{"three", "billion", "twelve"}));
  EXPECT_EQ(normalise("-4"), (Words{"minus", "four"}));
}

TEST(EnglishNormalise, ReadsDigitStringsThatAreNotQuantitiesDigitByDigit) {
  EXPECT_EQ(normalise("007"), (Words{"zero", "zero", "seven"}));
  EXPECT_EQ(normalise("1234567890123").size(), 13u);  // beyond billions
}

TEST(EnglishNormalise, DecimalsOrdinalsAndPlurals) {
  EXPECT_EQ(normalise("3.5"), (Words{"three", "point", "five"}));
  EXPECT_EQ(normalise("0.25"), (Words{"zero", "point", "two", "five"}));
  EXPECT_EQ(normalise("1st 2nd 3rd 4th"), (Words{"first", "second", "third", "fourth"}));
  EXPECT_EQ(normalise("21st"), (Words{"twenty", "first"}));
  EXPECT_EQ(normalise("the 40th"), (Words{"the", "fortieth"}));
  EXPECT_EQ(normalise("100th"), (Words{"one", "hundredth"}));
  EXPECT_EQ(normalise("the 1980s"), (Words{"the", "nineteen", "eighties"}));
}

TEST(EnglishNormalise, FourDigitNumbersAreYears) {
  EXPECT_EQ(normalise("1984"), (Words{"nineteen", "eighty", "four"}));
  EXPECT_EQ(normalise("1905"), (Words{"nineteen", "oh", "five"}));
  EXPECT_EQ(normalise("1900"), (Words{"nineteen", "hundred"}));
  EXPECT_EQ(normalise("2005"), (Words{"two", "thousand", "five"}));
  EXPECT_EQ(normalise("2024"), (Words{"twenty", "twenty", "four"}));
  // With grouping commas it is a quantity.
  EXPECT_EQ(normalise("1,984"), (Words{"one", "thousand", "nine", "hundred", "eighty", "four"}));
}

TEST(EnglishNormalise, MoneyPercentAndTimes) {
  EXPECT_EQ(normalise("$5"), (Words{"five", "dollars"}));
  EXPECT_EQ(normalise("$1"), (Words{"one", "dollar"}));
  EXPECT_EQ(normalise("$1.50"), (Words{"one", "dollar", "fifty", "cents"}));
  EXPECT_EQ(normalise("$0.99"), (Words{"ninety", "nine", "cents"}));
  EXPECT_EQ(normalise("£20"), (Words{"twenty", "pounds"}));
  EXPECT_EQ(normalise("50%"), (Words{"fifty", "percent"}));
  EXPECT_EQ(normalise("2.5%"), (Words{"two", "point", "five", "percent"}));
  EXPECT_EQ(normalise("10:30"), (Words{"ten", "thirty"}));
  EXPECT_EQ(normalise("7:05"), (Words{"seven", "oh", "five"}));
  EXPECT_EQ(normalise("at 9:00."), (Words{"at", "nine", "o'clock"}));
  EXPECT_EQ(normalise("6pm"), (Words{"six", "p.m."}));
}

TEST(EnglishNormalise, AbbreviationsFromTheTable) {
  EXPECT_EQ(normalise("Mr. and Mrs. Smith"), (Words{"mister", "and", "missus", "smith"}));
  EXPECT_EQ(normalise("e.g. apples, etc."), (Words{"for", "example", "apples", "et", "cetera"}));
  EXPECT_EQ(normalise("(i.e., now)"), (Words{"that", "is", "now"}));
  EXPECT_EQ(normalise("salt & pepper"), (Words{"salt", "and", "pepper"}));
}

TEST(EnglishNormalise, AbbreviationsReadByTheWordThatFollows) {
  EXPECT_EQ(normalise("Dr. Jones lives on Elm Dr. now"), (Words{"doctor", "jones", "lives", "on", "elm", "drive", "now"}));
  EXPECT_EQ(normalise("St. Louis"), (Words{"saint", "louis"}));
  EXPECT_EQ(normalise("Main St."), (Words{"main", "street"}));
}

TEST(EnglishNormalise, DottedAcronymsAreSpelled) {
  EXPECT_EQ(normalise("the U.S.A."), (Words{"the", "u.", "s.", "a."}));
}

TEST(EnglishNormalise, KeepsContractionsAndDropsQuoteApostrophes) {
  EXPECT_EQ(normalise("Don't, it's; we'll"), (Words{"don't", "it's", "we'll"}));
  EXPECT_EQ(normalise("'hello' she said"), (Words{"hello", "she", "said"}));
  EXPECT_EQ(normalise("the zorgles' bones"), (Words{"the", "zorgles", "bones"}));
  EXPECT_EQ(normalise("'cause"), (Words{"'cause"}));  // a cmudict word with its apostrophe
}

TEST(EnglishNormalise, SplitsHyphenatedWords) {
  EXPECT_EQ(normalise("twenty-one well-known"), (Words{"twenty", "one", "well", "known"}));
  EXPECT_EQ(normalise("and/or"), (Words{"and", "or"}));
}

TEST(EnglishNormalise, HandlesTypographicPunctuation) {
  EXPECT_EQ(normalise("\u201CDon\u2019t\u201D \u2014 she said\u2026"), (Words{"don't", "she", "said"}));
  EXPECT_EQ(normalise("yes\u2013no"), (Words{"yes", "no"}));
  EXPECT_EQ(normalise("\u2018quoted\u2019"), (Words{"quoted"}));
}

TEST(EnglishNormalise, KeepsNonAsciiLettersAndDropsEmoji) {
  EXPECT_EQ(normalise("Caf\u00E9 na\u00EFve"), (Words{"caf\u00E9", "na\u00EFve"}));
  EXPECT_EQ(normalise("hi \U0001F600 there \U0001F44D\U0001F3FD!"), (Words{"hi", "there"}));
}

TEST(EnglishRead, KnownWordsGetDictionaryPhones) {
  EXPECT_EQ(phones_of("hello"), (Phones{"HH", "AH", "L", "OW"}));
  EXPECT_EQ(phones_of("Hello!"), (Phones{"HH", "AH", "L", "OW"}));
  EXPECT_EQ(phones_of("don't"), (Phones{"D", "OW", "N", "T"}));
}

TEST(EnglishRead, WordsKeepTheirNormalisedText) {
  Transcript transcript = front_end().read("Dr. Smith paid $5.");
  ASSERT_EQ(transcript.language, Language::English);
  Words texts;
  for (const Word& word : transcript.words) texts.push_back(word.text);
  EXPECT_EQ(texts, (Words{"doctor", "smith", "paid", "five", "dollars"}));
  expect_all_in_phone_set(transcript);
}

TEST(EnglishRead, UnknownWordsGetPlausiblePhonesFromEspeak) {
  for (const char* word : {"vocalip", "zorgleflap", "xyzzy", "Blorptastic", "caf\u00E9", "M\u00FCller"}) {
    Transcript transcript = front_end().read(word);
    ASSERT_EQ(transcript.words.size(), 1u) << word;
    expect_all_in_phone_set(transcript);
  }
  Phones zorgleflap = phones_of("zorgleflap");
  EXPECT_EQ(zorgleflap.front(), "Z");
  EXPECT_EQ(zorgleflap.back(), "P");
  Phones vocalip = phones_of("vocalip");
  EXPECT_EQ(vocalip.front(), "V");
  EXPECT_GE(vocalip.size(), 6u);
}

TEST(EnglishRead, PossessiveOfAKnownWordFollowsItsLastPhone) {
  testing::TempDir dir;
  EnglishFrontEnd small(write_dictionary(dir, "pat P AE T\nalice AE L IH S\njohn JH AA N\n"));
  EXPECT_EQ(small.read("pat's").words.at(0).phones, (Phones{"P", "AE", "T", "S"}));
  EXPECT_EQ(small.read("alice's").words.at(0).phones, (Phones{"AE", "L", "IH", "S", "IH", "Z"}));
  EXPECT_EQ(small.read("john's").words.at(0).phones, (Phones{"JH", "AA", "N", "Z"}));
}

TEST(EnglishRead, EmojiOnlyTokensAreDropped) {
  Transcript transcript = front_end().read("good \U0001F600 morning");
  ASSERT_EQ(transcript.words.size(), 2u);
  EXPECT_EQ(transcript.words[1].text, "morning");
}

TEST(EnglishRead, TextWithoutWordsThrows) {
  for (const char* text : {"", "   ", "...", "?!, ;", "\u2014 \u2026", "\U0001F600\U0001F600"})
    EXPECT_THROW(front_end().read(text), Error) << text;
}

TEST(EnglishRead, IsThreadSafe) {
  const std::string text = "The quick brown zorgleflap jumps over 21 lazy vocalips, doesn't it?";
  const Transcript expected = front_end().read(text);
  std::vector<std::thread> threads;
  std::vector<int> mismatches(4, 0);
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 20; ++i)
        if (front_end().read(text).words != expected.words) ++mismatches[t];
    });
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(mismatches, std::vector<int>(4, 0));
}

TEST(EspeakToArpabet, CoversTheMnemonicsEspeakUses) {
  // Words that between them use every mnemonic espeak-ng's en-us voice produced for the 126k cmudict words.
  const char* const text =
      "aardvark aeroscience abasia deshler achenbach aix-en-provence 'twas caf\u00E9 na\u00EFve "
      "Ang\u00F6str\u00F6m M\u00FCller albritton abbreviate utah's abhorrence accuride aaron tolkien wii "
      "denouement middle-of-the-road acreage aberrational abbotstown mishler church judge thing this measure "
      "sing bought boat boot book bird bait bite boy cow cat cut cot bet bit beat fire near yes hello";
  std::set<std::string> unknown;
  for (const auto& mnemonic : espeak::text_to_phonemes(text, "en-us"))
    if (arpabet_for_espeak(mnemonic) == nullptr) unknown.insert(mnemonic);
  EXPECT_TRUE(unknown.empty()) << "not in data/text/espeak_to_arpabet.tsv: " << ::testing::PrintToString(unknown);
}

TEST(EnglishDictionary, ReadsCmudictStyleFiles) {
  testing::TempDir dir;
  EnglishFrontEnd small(write_dictionary(dir,
                                         ";;; a comment\n"
                                         "TOMATO  T AH0 M EY1 T OW2\n"
                                         "TOMATO(2)  T AH0 M AA1 T OW2\n"
                                         "HELLO  HH AH0 L OW1\r\n"));
  EXPECT_EQ(small.read("tomato").words.at(0).phones, (Phones{"T", "AH", "M", "EY", "T", "OW"}));
  EXPECT_EQ(small.read("Hello").words.at(0).phones, (Phones{"HH", "AH", "L", "OW"}));
}

TEST(EnglishDictionary, RejectsUnknownPhonesNamingTheLine) {
  testing::TempDir dir;
  auto path = write_dictionary(dir, "good G UH D\nbad B QQ D\n");
  try {
    EnglishFrontEnd broken(path);
    FAIL() << "expected an Error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("line 2"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("QQ"), std::string::npos) << error.what();
  }
}

// The default dictionary is searched in place, on the assumption that its words are in byte order: every word
// of it, and words it lacks, must be answered as the parsed dictionary answers them.
TEST(EnglishDictionary, TheDefaultDictionarySearchedInPlaceAnswersAsTheParsedOne) {
  const EnglishFrontEnd parsed(EnglishFrontEnd::default_dictionary());
  const std::string text = testing::read_file(EnglishFrontEnd::default_dictionary());
  std::vector<std::string> words = {"", "zzzzzzzz", "aaaa", "one(2)", "a(2)", "\xff", "'"};
  for (size_t pos = 0; pos < text.size();) {
    size_t end = std::min(text.find('\n', pos), text.size());
    words.push_back(text.substr(pos, text.find(' ', pos) - pos));
    words.push_back(words.back() + "x");
    words.push_back(words.back().substr(0, words.back().size() - 2));
    pos = end + 1;
  }
  size_t known = 0;
  for (const std::string& word : words) {
    const auto expected = parsed.dictionary_pronunciation(word);
    ASSERT_EQ(front_end().dictionary_pronunciation(word), expected) << "'" << word << "'";
    known += expected.has_value();
  }
  EXPECT_GT(known, 120000u);
}

TEST(EnglishDictionary, MissingFileThrows) {
  testing::TempDir dir;
  EXPECT_THROW(EnglishFrontEnd(dir / "absent.dict"), Error);
}

TEST(EnglishRead, ReadsEmuRTranscripts) {
  VOCALIP_REQUIRE_SHARED_DATA("emuR-ae-andosl/txt");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::shared_data() / "emuR-ae-andosl/txt")) {
    if (entry.path().extension() != ".txt") continue;
    std::string text = testing::read_file(entry.path());
    Transcript transcript = front_end().read(text);
    EXPECT_EQ(transcript.words.size(), normalise(text).size()) << entry.path();
    expect_all_in_phone_set(transcript);
    ++files;
  }
  EXPECT_GT(files, 0);
}

TEST(EnglishRead, ReadsGridSentences) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/manifest.tsv");
  std::ifstream manifest(testing::shared_data() / "grid/manifest.tsv");
  std::string line;
  std::getline(manifest, line);  // header
  int sentences = 0;
  while (std::getline(manifest, line)) {
    // speaker <TAB> id <TAB> transcript ...
    size_t first = line.find('\t');
    size_t second = line.find('\t', first + 1);
    std::string sentence = line.substr(second + 1, line.find('\t', second + 1) - second - 1);
    Transcript transcript = front_end().read(sentence);
    ASSERT_EQ(transcript.words.size(), 6u) << sentence;  // GRID: command colour preposition letter digit adverb
    expect_all_in_phone_set(transcript);
    ++sentences;
  }
  EXPECT_GT(sentences, 100);
}

}  // namespace
}  // namespace vocalip

namespace vocalip {
namespace {

TEST(EspeakInput, ControlCharactersAndBrokenUtf8BecomeSpacesOfTheSameLength) {
  EXPECT_EQ(espeak::readable_text("caf\xC3\xA9 ok"), "caf\xC3\xA9 ok");      // é kept
  EXPECT_EQ(espeak::readable_text("a\x01" "b\r\x0b" "c\x7f"), "a b  c ");     // controls
  EXPECT_EQ(espeak::readable_text("x\xE7\x87y"), "x  y");                    // truncated sequence
  EXPECT_EQ(espeak::readable_text("\xC0\xAF"), "  ");                        // overlong '/'
  EXPECT_EQ(espeak::readable_text("\xED\xA0\x80"), "   ");                   // a surrogate
  EXPECT_EQ(espeak::readable_text(std::string("n\0t", 3)), "n t");
}

TEST(EspeakInput, LettersOfOtherScriptsBecomeOneSpaceEach) {
  EXPECT_EQ(espeak::readable_text("na\u00EFve \u0153uvre \u1EBF"), "na\u00EFve \u0153uvre \u1EBF");  // Latin kept
  EXPECT_EQ(espeak::readable_text("5 \u20AC, \u2014 \u2122"), "5 \u20AC, \u2014 \u2122");  // symbols kept
  EXPECT_EQ(espeak::readable_text("a\u11F8b"), "a b");                      // Hangul jamo
  EXPECT_EQ(espeak::readable_text("\u041C\u0438\u0440 \u6F22"), "     ");  // Cyrillic, Han
}

// fuzz/findings/english_espeak_heap_use_after_free, minimised by libFuzzer to one old Hangul final consonant:
// espeak-ng 1.51 switches to its Korean translator for it, finds no reading, falls back to English for the
// character's name and on switching back reads the Korean dictionary it has just freed. AddressSanitizer
// reports that in the sanitizer build (scripts/sanitize.sh); the front end must never hand it such letters.
TEST(EspeakInput, LettersEspeakWouldReadInAnotherLanguageNeverReachIt) {
  for (const char* text : {"\u11F8", "\u11F9", "\u11FF", "\u041C\u0438\u0440"})
    EXPECT_THROW(front_end().read(text), Error) << text;  // no English word in it
  const Transcript mixed = front_end().read("ok \u11F8 zorgleflap");
  ASSERT_EQ(mixed.words.size(), 2u);
  EXPECT_EQ(mixed.words[1].text, "zorgleflap");
  const std::string finding =
      testing::read_file(std::filesystem::path(VOCALIP_SOURCE_DIR) / "fuzz/findings/english_espeak_heap_use_after_free");
  EXPECT_EQ(testing::error_of([&] { front_end().read(finding); }), "") << "it holds the word 'nt'";
}

}  // namespace
}  // namespace vocalip
