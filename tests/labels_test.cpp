#include "labels/labels.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "phones/phone_set.h"
#include "test_support.h"

namespace vocalip {
namespace {

using testing::TempDir;

// Parses, expecting an Error whose one-line message contains every fragment.
void expect_parse_error(std::string_view text, LabelFormat format, const std::vector<std::string>& fragments) {
  try {
    parse_labels(text, format);
    FAIL() << "expected an error for:\n" << text;
  } catch (const Error& error) {
    std::string message = error.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    for (const auto& fragment : fragments) EXPECT_NE(message.find(fragment), std::string::npos) << message;
  }
}

std::vector<std::string> phones_of(const Timeline& timeline) {
  std::vector<std::string> phones;
  for (const auto& segment : timeline.segments) phones.push_back(segment.phone);
  return phones;
}

// Every segment ends after it starts, and each starts where the previous one ended.
void expect_contiguous(const Timeline& timeline) {
  for (size_t i = 0; i < timeline.segments.size(); ++i) {
    EXPECT_LT(timeline.segments[i].start, timeline.segments[i].end) << i;
    if (i > 0) {
      EXPECT_DOUBLE_EQ(timeline.segments[i].start, timeline.segments[i - 1].end) << i;
    }
  }
}

Timeline english_hello() {
  Timeline timeline;
  timeline.language = Language::English;
  timeline.confidence = -1.25;
  timeline.low_confidence = true;
  timeline.segments = {{0.0, 0.21, "sil", ""},       {0.21, 0.283, "HH", "hello"}, {0.283, 0.35, "AH", "hello"},
                       {0.35, 0.41, "L", "hello"},   {0.41, 0.6125, "OW", "hello"}, {0.6125, 0.7, "sil", ""},
                       {0.7, 0.81, "W", "world"},    {0.81, 0.95, "ER", "world"},  {0.95, 1.01, "L", "world"},
                       {1.01, 1.0633333, "D", "world"}, {1.0633333, 1.4, "sil", ""}};
  return timeline;
}

Timeline japanese_kitte() {
  Timeline timeline;
  timeline.language = Language::Japanese;
  timeline.segments = {{0, 0.1, "sil", ""},      {0.1, 0.16, "k", "切手"}, {0.16, 0.22, "i", "切手"},
                       {0.22, 0.3, "cl", "切手"}, {0.3, 0.35, "t", "切手"}, {0.35, 0.45, "e", "切手"},
                       {0.45, 0.5, "N", "ん"},    {0.5, 0.7, "sil", ""}};
  return timeline;
}

void expect_same_timeline(const Timeline& actual, const Timeline& expected, double tolerance, bool with_words) {
  EXPECT_EQ(actual.language, expected.language);
  ASSERT_EQ(actual.segments.size(), expected.segments.size());
  for (size_t i = 0; i < expected.segments.size(); ++i) {
    EXPECT_NEAR(actual.segments[i].start, expected.segments[i].start, tolerance) << i;
    EXPECT_NEAR(actual.segments[i].end, expected.segments[i].end, tolerance) << i;
    EXPECT_EQ(actual.segments[i].phone, expected.segments[i].phone) << i;
    if (with_words) {
      EXPECT_EQ(actual.segments[i].word, expected.segments[i].word) << i;
    }
  }
}

// --- format by extension -----------------------------------------------------------------------------

TEST(LabelFormat, ChosenByExtensionInAnyCase) {
  EXPECT_EQ(label_format_for("a/b.lab"), LabelFormat::Lab);
  EXPECT_EQ(label_format_for("b.LAB"), LabelFormat::Lab);
  EXPECT_EQ(label_format_for("b.TextGrid"), LabelFormat::TextGrid);
  EXPECT_EQ(label_format_for("b.textgrid"), LabelFormat::TextGrid);
  EXPECT_EQ(label_format_for("b.json"), LabelFormat::Json);
  try {
    label_format_for("out.txt");
    FAIL();
  } catch (const Error& error) {
    std::string message = error.what();
    for (const char* extension : {".lab", ".TextGrid", ".json", "out.txt"}) EXPECT_NE(message.find(extension), std::string::npos) << message;
  }
}

// --- .lab ----------------------------------------------------------------------------------------------

TEST(LabFile, JuliusSegmentationKitSeconds) {
  Timeline timeline = parse_labels(
      "0.0000000 0.1250000 silB\n0.1250000 0.2000000 ky\n0.2000000 0.3500000 o:\n0.3500000 0.4100000 w\n"
      "0.4100000 0.5000000 a\n0.5000000 0.5300000 sp\n0.5300000 0.6000000 q\n0.6000000 0.6500000 t\n"
      "0.6500000 0.7000000 e\n0.7000000 0.9000000 silE\n",
      LabelFormat::Lab);
  EXPECT_EQ(timeline.language, Language::Japanese);
  EXPECT_EQ(phones_of(timeline), (std::vector<std::string>{"sil", "ky", "o:", "w", "a", "sil", "cl", "t", "e", "sil"}));
  EXPECT_DOUBLE_EQ(timeline.segments[1].start, 0.125);
  EXPECT_DOUBLE_EQ(timeline.segments.back().end, 0.9);
  expect_contiguous(timeline);
}

TEST(LabFile, VoicevoxHundredNanosecondUnits) {
  Timeline timeline = parse_labels("0 1250000 pau\n1250000 2000000 k\n2000000 3500000 o\n3500000 4250000 N\n"
                                   "4250000 5000000 n\n5000000 6000000 i\n6000000 7000000 ch\n7000000 8000000 i\n"
                                   "8000000 8500000 w\n8500000 9500000 a\n9500000 12000000 pau\n",
                                   LabelFormat::Lab);
  EXPECT_EQ(timeline.language, Language::Japanese);
  ASSERT_EQ(timeline.segments.size(), 11u);
  EXPECT_DOUBLE_EQ(timeline.segments[0].end, 0.125);
  EXPECT_DOUBLE_EQ(timeline.segments[3].start, 0.35);
  EXPECT_EQ(timeline.segments[3].phone, "N");
  EXPECT_DOUBLE_EQ(timeline.segments.back().end, 1.2);
}

TEST(LabFile, SmallIntegerTimesAreSeconds) {
  Timeline timeline = parse_labels("0 1 sil\n1 2 AA\n2 3 sil\n", LabelFormat::Lab);
  EXPECT_DOUBLE_EQ(timeline.segments.back().end, 3.0);
}

TEST(LabFile, HtsFullContextLabelsReadAsMonophones) {
  Timeline timeline = parse_labels(
      "0 3000000 xx^xx-sil+m=i/A:xx+xx+xx/B:xx-xx_xx\n3000000 3400000 xx^sil-m+i=z/A:-1+1+3/B:xx-xx_xx\n"
      "3400000 4200000 sil^m-i+z=u/A:-1+1+3/B:xx-xx_xx\n4200000 5100000 m^i-z+u=sil/A:0+2+2/B:xx-xx_xx\n"
      "5100000 5600000 i^z-u+sil=xx/A:1+3+1/B:xx-xx_xx\n5600000 7000000 z^u-sil+xx=xx/A:xx+xx+xx/B:xx-xx_xx\n",
      LabelFormat::Lab);
  EXPECT_EQ(timeline.language, Language::Japanese);
  EXPECT_EQ(phones_of(timeline), (std::vector<std::string>{"sil", "m", "i", "z", "u", "sil"}));
  EXPECT_DOUBLE_EQ(timeline.segments[1].start, 0.3);
}

TEST(LabFile, EnglishInLowerCaseWithStressAndExtraColumns) {
  Timeline timeline = parse_labels("0.0 0.1 sil -12.5 x\n0.1 0.2 hh -3.0 hello\n0.2 0.3 ah0\n0.3 0.4 l\n"
                                   "0.4 0.55 OW1\n0.55 0.6 ax\n0.6 0.7 SIL\n",
                                   LabelFormat::Lab);
  EXPECT_EQ(timeline.language, Language::English);
  EXPECT_EQ(phones_of(timeline), (std::vector<std::string>{"sil", "HH", "AH", "L", "OW", "AH", "sil"}));
}

TEST(LabFile, AdjacentPausesMergeIntoOne) {
  Timeline timeline = parse_labels("0 0.1 silB\n0.1 0.2 sp\n0.2 0.3 AA\n0.3 0.4 pau\n0.4 0.5 #\n0.5 0.6 h#\n",
                                   LabelFormat::Lab);
  ASSERT_EQ(phones_of(timeline), (std::vector<std::string>{"sil", "AA", "sil"}));
  EXPECT_DOUBLE_EQ(timeline.segments[0].end, 0.2);
  EXPECT_DOUBLE_EQ(timeline.segments[2].start, 0.3);
  EXPECT_DOUBLE_EQ(timeline.segments[2].end, 0.6);
}

TEST(LabFile, GapsAreFilledWithPausesAndRoundingGapsClosed) {
  Timeline timeline = parse_labels("0 0.1 AA\n0.1004 0.2 B\n0.25 0.3 AA\n", LabelFormat::Lab);
  ASSERT_EQ(phones_of(timeline), (std::vector<std::string>{"AA", "B", "sil", "AA"}));
  EXPECT_DOUBLE_EQ(timeline.segments[1].start, 0.1);  // the 0.4 ms gap closed
  EXPECT_DOUBLE_EQ(timeline.segments[2].start, 0.2);
  EXPECT_DOUBLE_EQ(timeline.segments[2].end, 0.25);
  expect_contiguous(timeline);
}

TEST(LabFile, GapNextToAPauseExtendsThePause) {
  Timeline timeline = parse_labels("0 0.1 AA\n0.2 0.3 sil\n0.3 0.4 AA\n", LabelFormat::Lab);
  ASSERT_EQ(phones_of(timeline), (std::vector<std::string>{"AA", "sil", "AA"}));
  EXPECT_DOUBLE_EQ(timeline.segments[1].start, 0.1);
}

TEST(LabFile, RoundingOverlapIsClampedButRealOverlapIsAnError) {
  Timeline timeline = parse_labels("0 0.1005 AA\n0.1 0.2 B\n", LabelFormat::Lab);
  EXPECT_DOUBLE_EQ(timeline.segments[1].start, 0.1005);
  expect_parse_error("0 0.1 AA\n0.1 0.2 B\n0.15 0.3 AA\n", LabelFormat::Lab, {"line 3", "overlaps"});
}

TEST(LabFile, Errors) {
  expect_parse_error("0 0.1 AA\n0.1 0.3 B\n0.05 0.4 AA\n", LabelFormat::Lab, {"line 3", "not in time order"});
  expect_parse_error("0 0.1 AA\n\n0.2 0.2 B\n", LabelFormat::Lab, {"line 3", "not after"});
  expect_parse_error("0 0.1 AA\n0.3 0.2 B\n", LabelFormat::Lab, {"line 2", "not after"});
  expect_parse_error("0 0.1 AA\n0.1 B\n", LabelFormat::Lab, {"line 2", "start end phone", "0.1 B"});
  expect_parse_error("0 abc AA\n", LabelFormat::Lab, {"line 1", "numeric"});
  expect_parse_error("-0.1 0.1 AA\n", LabelFormat::Lab, {"line 1", "negative"});
  expect_parse_error("0 0.1 sil\n0.1 0.2 QX\n", LabelFormat::Lab, {"line 2", "'QX'", "English"});
  expect_parse_error("0 0.1 a\n0.1 0.2 k\n0.2 0.3 xyz\n", LabelFormat::Lab, {"line 3", "'xyz'", "Japanese"});
  expect_parse_error("", LabelFormat::Lab, {"no segments"});
  expect_parse_error("  \n\n\t\n", LabelFormat::Lab, {"no segments"});
}

TEST(LabFile, LanguageGuessFromSharedConsonants) {
  EXPECT_EQ(parse_labels("0 0.1 s\n0.1 0.2 N\n", LabelFormat::Lab).language, Language::Japanese);
  EXPECT_EQ(parse_labels("0 0.1 S\n0.1 0.2 N\n", LabelFormat::Lab).language, Language::English);
  EXPECT_EQ(parse_labels("0 0.1 sil\n0.1 0.2 n\n", LabelFormat::Lab).language, Language::English);
}

TEST(LabFile, WritesJuliusSecondsWithSevenDecimals) {
  std::string text = format_labels(english_hello(), LabelFormat::Lab);
  std::istringstream lines(text);
  std::string first, second;
  std::getline(lines, first);
  std::getline(lines, second);
  EXPECT_EQ(first, "0.0000000 0.2100000 sil");
  EXPECT_EQ(second, "0.2100000 0.2830000 HH");
}

TEST(LabFile, RoundTripKeepsTimesToTheTenthOfAMicrosecond) {
  for (const Timeline& original : {english_hello(), japanese_kitte()}) {
    Timeline read = parse_labels(format_labels(original, LabelFormat::Lab), LabelFormat::Lab);
    expect_same_timeline(read, original, 1e-7, false);
  }
}

TEST(LabFile, RawIntervalsKeepForeignLabels) {
  auto intervals = parse_lab_intervals("0 1250000 x^x-ax+t=y@\n1250000 2500000 H#\n");
  ASSERT_EQ(intervals.size(), 2u);
  EXPECT_EQ(intervals[0], (LabelInterval{0, 0.125, "ax"}));
  EXPECT_EQ(intervals[1].label, "H#");
}

// --- TextGrid ------------------------------------------------------------------------------------------

constexpr const char* kShortTextGrid = R"(File type = "ooTextFile"
Object class = "TextGrid"

0
0.5
<exists>
3
"IntervalTier"
"words"
0
0.5
3
0
0.1
""
0.1
0.4
"say ""hi"""
0.4
0.5
""
"TextTier"
"events"
0
0.5
1
0.25
"click"
"IntervalTier"
"phones"
0
0.5
5
0
0.1
""
0.1
0.2
"S"
0.2
0.3
"EY1"
0.3
0.4
"HH"
0.4
0.5
"spn"
)";

TEST(TextGrid, ReadsShortFormatWithPointTiersAndQuotes) {
  std::vector<TextGridTier> tiers = parse_textgrid(kShortTextGrid);
  ASSERT_EQ(tiers.size(), 3u);
  EXPECT_EQ(tiers[0].intervals[1].label, "say \"hi\"");
  EXPECT_FALSE(tiers[1].is_interval_tier);
  EXPECT_EQ(tiers[1].intervals[0], (LabelInterval{0.25, 0.25, "click"}));
  Timeline timeline = parse_labels(kShortTextGrid, LabelFormat::TextGrid);
  EXPECT_EQ(phones_of(timeline), (std::vector<std::string>{"sil", "S", "EY", "HH", "sil"}));
  EXPECT_EQ(timeline.segments[1].word, "say \"hi\"");
  EXPECT_EQ(timeline.segments[4].word, "");
}

std::string long_textgrid(const std::vector<std::pair<std::string, std::vector<LabelInterval>>>& tiers) {
  std::string out = "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\nxmin = 0\nxmax = 1\ntiers? <exists>\n";
  out += "size = " + std::to_string(tiers.size()) + "\nitem []:\n";
  for (size_t t = 0; t < tiers.size(); ++t) {
    out += "    item [" + std::to_string(t + 1) + "]:\n        class = \"IntervalTier\"\n        name = \"" +
           tiers[t].first + "\"\n        xmin = 0\n        xmax = 1\n        intervals: size = " +
           std::to_string(tiers[t].second.size()) + "\n";
    for (size_t i = 0; i < tiers[t].second.size(); ++i) {
      const LabelInterval& interval = tiers[t].second[i];
      out += "        intervals [" + std::to_string(i + 1) + "]:\n            xmin = " + std::to_string(interval.start) +
             "\n            xmax = " + std::to_string(interval.end) + "\n            text = \"" + interval.label + "\"\n";
    }
  }
  return out;
}

TEST(TextGrid, PicksThePhoneTierByNameIncludingMfaSpeakerTiers) {
  std::string text = long_textgrid({{"speaker1 - words", {{0, 0.5, "a"}, {0.5, 1, "bee"}}},
                                    {"speaker1 - phones", {{0, 0.5, "AH0"}, {0.5, 0.6, "B"}, {0.6, 1, "IY1"}}},
                                    {"notes", {{0, 0.1, "x"}, {0.1, 0.2, "y"}, {0.2, 0.3, "z"}, {0.3, 1, "w"}}}});
  Timeline timeline = parse_labels(text, LabelFormat::TextGrid);
  EXPECT_EQ(phones_of(timeline), (std::vector<std::string>{"AH", "B", "IY"}));
  EXPECT_EQ(timeline.segments[0].word, "a");
  EXPECT_EQ(timeline.segments[2].word, "bee");
}

TEST(TextGrid, WithoutANamedTierTakesTheOneWithMostIntervals) {
  std::string text = long_textgrid({{"utterance", {{0, 1, "kore"}}}, {"tier2", {{0, 0.2, ""}, {0.2, 0.4, "k"}, {0.4, 0.6, "o"}, {0.6, 1, ""}}}});
  Timeline timeline = parse_labels(text, LabelFormat::TextGrid);
  EXPECT_EQ(timeline.language, Language::Japanese);
  EXPECT_EQ(phones_of(timeline), (std::vector<std::string>{"sil", "k", "o", "sil"}));
}

TEST(TextGrid, WritesLongFormatWithWordsAndPhonesTiers) {
  std::string text = format_labels(english_hello(), LabelFormat::TextGrid);
  EXPECT_TRUE(text.starts_with("File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n")) << text;
  std::vector<TextGridTier> tiers = parse_textgrid(text);
  ASSERT_EQ(tiers.size(), 2u);
  EXPECT_EQ(tiers[0].name, "words");
  EXPECT_EQ(tiers[1].name, "phones");
  std::vector<std::string> words;
  for (const auto& interval : tiers[0].intervals) words.push_back(interval.label);
  EXPECT_EQ(words, (std::vector<std::string>{"", "hello", "", "world", ""}));
  EXPECT_DOUBLE_EQ(tiers[0].intervals[1].start, 0.21);
  EXPECT_DOUBLE_EQ(tiers[0].intervals[1].end, 0.6125);
  EXPECT_EQ(tiers[1].intervals.size(), english_hello().segments.size());
  EXPECT_EQ(tiers[1].intervals[0].label, "");  // pauses are empty intervals, as Praat and MFA write them
}

TEST(TextGrid, RoundTripIsExactWithWords) {
  for (const Timeline& original : {english_hello(), japanese_kitte()}) {
    Timeline read = parse_labels(format_labels(original, LabelFormat::TextGrid), LabelFormat::TextGrid);
    expect_same_timeline(read, original, 0, true);
  }
}

TEST(TextGrid, TimelineStartingLateReadsBackWithALeadingPause) {
  Timeline late{Language::English, {{0.5, 0.6, "AA", "ah"}, {0.6, 0.8, "sil", ""}}};
  Timeline read = parse_labels(format_labels(late, LabelFormat::TextGrid), LabelFormat::TextGrid);
  EXPECT_EQ(phones_of(read), (std::vector<std::string>{"sil", "AA", "sil"}));
  EXPECT_DOUBLE_EQ(read.segments[1].start, 0.5);
}

std::string utf16_little_endian_with_bom(const std::string& ascii_or_utf8) {
  // Enough UTF-8 decoding for the test's text (1 to 3 byte sequences).
  std::string out = "\xFF\xFE";
  for (size_t i = 0; i < ascii_or_utf8.size();) {
    auto byte = static_cast<unsigned char>(ascii_or_utf8[i]);
    unsigned code = byte;
    size_t length = 1;
    if (byte >= 0xE0) {
      code = (byte & 0x0F) << 12 | (ascii_or_utf8[i + 1] & 0x3F) << 6 | (ascii_or_utf8[i + 2] & 0x3F);
      length = 3;
    } else if (byte >= 0xC0) {
      code = (byte & 0x1F) << 6 | (ascii_or_utf8[i + 1] & 0x3F);
      length = 2;
    }
    out += char(code & 0xFF);
    out += char(code >> 8);
    i += length;
  }
  return out;
}

TEST(TextGrid, ReadsUtf16AsPraatSavesNonAsciiLabels) {
  std::string utf8 = format_labels(japanese_kitte(), LabelFormat::TextGrid);
  Timeline read = parse_labels(utf16_little_endian_with_bom(utf8), LabelFormat::TextGrid);
  expect_same_timeline(read, japanese_kitte(), 0, true);
  EXPECT_EQ(read.segments[1].word, "切手");
}

TEST(TextGrid, Errors) {
  expect_parse_error("0 0.1 AA\n", LabelFormat::TextGrid, {"expected", "ooTextFile"});
  expect_parse_error("File type = \"ooTextFile\"\nObject class = \"Sound\"\n", LabelFormat::TextGrid, {"not a TextGrid", "Sound"});
  expect_parse_error("File type = \"ooBinaryFile\"\n", LabelFormat::TextGrid, {"binary"});
  std::string full = kShortTextGrid;
  expect_parse_error(full.substr(0, full.find("\"EY1\"")), LabelFormat::TextGrid, {"ends early"});
  expect_parse_error(full.substr(0, full.find("\"EY1\"") + 3), LabelFormat::TextGrid, {"unterminated"});
  std::string overlapping = long_textgrid({{"phones", {{0, 0.5, "AA"}, {0.3, 1, "B"}}}});
  expect_parse_error(overlapping, LabelFormat::TextGrid, {"line 22", "phones", "overlaps"});
  std::string unknown = long_textgrid({{"phones", {{0, 0.5, "AA"}, {0.5, 1, "@:"}}}});
  expect_parse_error(unknown, LabelFormat::TextGrid, {"line 22", "'@:'"});
}

TEST(TextGrid, CountsTooLargeForAnIntegerAreAnError) {
  // Fuzz finding: a tier count of 2.3e30 was converted to size_t, undefined behaviour (UBSan).
  for (const char* count : {"2333333333333333330E30", "1e300", "18446744073709551616"}) {
    std::string grid = long_textgrid({{"phones", {{0, 0.5, "AA"}}}});
    const size_t at = grid.find("intervals: size = 1");
    ASSERT_NE(at, std::string::npos);
    grid.replace(at, 19, std::string("intervals: size = ") + count);
    expect_parse_error(grid, LabelFormat::TextGrid, {"whole number", count});
  }
}

TEST(TextGrid, MissingTierNamesTheTiersThereAre) {
  try {
    parse_textgrid_tier(kShortTextGrid, "Phonetic");
    FAIL();
  } catch (const Error& error) {
    std::string message = error.what();
    EXPECT_NE(message.find("'Phonetic'"), std::string::npos) << message;
    EXPECT_NE(message.find("'words', 'events', 'phones'"), std::string::npos) << message;
  }
  EXPECT_EQ(parse_textgrid_tier(kShortTextGrid, "phones").size(), 5u);
}

// --- JSON ----------------------------------------------------------------------------------------------

TEST(JsonTimeline, WritesTheDocumentedFields) {
  Timeline timeline = japanese_kitte();
  nlohmann::json document = nlohmann::json::parse(format_labels(timeline, LabelFormat::Json));
  EXPECT_EQ(document["version"], 1);
  EXPECT_EQ(document["language"], "ja");
  EXPECT_DOUBLE_EQ(document["duration"].get<double>(), 0.7);
  EXPECT_EQ(document["low_confidence"], false);
  ASSERT_EQ(document["phonemes"].size(), timeline.segments.size());
  for (size_t i = 0; i < timeline.segments.size(); ++i) {
    const auto& entry = document["phonemes"][i];
    EXPECT_EQ(entry["phone"], timeline.segments[i].phone);
    EXPECT_EQ(entry["group"], lip_group(timeline, i));
    EXPECT_EQ(entry["word"], timeline.segments[i].word);
    EXPECT_DOUBLE_EQ(entry["start"].get<double>(), timeline.segments[i].start);
  }
  EXPECT_EQ(document["phonemes"][3]["group"], "coronal");  // cl takes the group of the t it doubles
}

TEST(JsonTimeline, RoundTripKeepsTimesToTheMicrosecondWithWordsAndConfidence) {
  for (const Timeline& original : {english_hello(), japanese_kitte()}) {
    Timeline read = parse_labels(format_labels(original, LabelFormat::Json), LabelFormat::Json);
    expect_same_timeline(read, original, 5e-7, true);
    EXPECT_EQ(read.confidence, original.confidence);
    EXPECT_EQ(read.low_confidence, original.low_confidence);
  }
}

TEST(JsonTimeline, LanguageIsGuessedWhenAbsent) {
  Timeline timeline = parse_labels(R"({"version":1,"phonemes":[{"start":0,"end":0.1,"phone":"k"},
                                       {"start":0.1,"end":0.2,"phone":"a"}]})",
                                   LabelFormat::Json);
  EXPECT_EQ(timeline.language, Language::Japanese);
}

TEST(JsonTimeline, Errors) {
  const std::string one = R"({"start":0,"end":0.1,"phone":"AA"})";
  auto with = [&](const std::string& fields, const std::string& phonemes) {
    return "{" + fields + (fields.empty() ? "" : ",") + "\"phonemes\":[" + phonemes + "]}";
  };
  expect_parse_error("{\"version\":1,", LabelFormat::Json, {"not a valid JSON", "line 1"});
  expect_parse_error("[1, 2]", LabelFormat::Json, {"must be an object"});
  // Found by fuzz/labels_fuzzer: a number too large for a double is nlohmann's out_of_range, not parse_error.
  expect_parse_error("{\"version\":1e999}", LabelFormat::Json, {"not a valid JSON", "overflow"});
  expect_parse_error(with("", one), LabelFormat::Json, {"no \"version\""});
  expect_parse_error(with("\"version\":2", one), LabelFormat::Json, {"version 2", "not supported"});
  expect_parse_error(with("\"version\":1,\"language\":\"fr\"", one), LabelFormat::Json, {"\"en\" or \"ja\"", "\"fr\""});
  expect_parse_error("{\"version\":1}", LabelFormat::Json, {"\"phonemes\" must be an array"});
  expect_parse_error(with("\"version\":1", ""), LabelFormat::Json, {"empty"});
  expect_parse_error(with("\"version\":1", one + R"(,{"start":"0.1","end":0.2,"phone":"B"})"), LabelFormat::Json,
                     {"phonemes[1]", "\"start\"", "number"});
  expect_parse_error(with("\"version\":1", one + R"(,{"start":0.1,"end":0.2})"), LabelFormat::Json,
                     {"phonemes[1]", "\"phone\" is missing"});
  expect_parse_error(with("\"version\":1", one + R"(,{"start":0.1,"end":0.05,"phone":"B"})"), LabelFormat::Json,
                     {"phonemes[1]", "not after"});
  expect_parse_error(with("\"version\":1,\"language\":\"en\"", one + R"(,{"start":0.1,"end":0.2,"phone":"a:"})"),
                     LabelFormat::Json, {"phonemes[1]", "'a:'", "English"});
  expect_parse_error(with("\"version\":1,\"duration\":0.05", one), LabelFormat::Json, {"duration", "shorter"});
  expect_parse_error(with("\"version\":1,\"low_confidence\":1", one), LabelFormat::Json, {"low_confidence"});
}

TEST(JsonTimeline, UnknownPhoneCannotBeWritten) {
  Timeline timeline{Language::English, {{0, 0.1, "QX", ""}}};
  EXPECT_THROW(format_labels(timeline, LabelFormat::Json), Error);
  EXPECT_THROW(format_labels(Timeline{}, LabelFormat::Lab), Error);
}

// --- files ---------------------------------------------------------------------------------------------

TEST(LabelFiles, WriteThenReadEveryFormat) {
  TempDir dir;
  for (const char* name : {"out.lab", "out.TextGrid", "out.json"}) {
    write_labels(japanese_kitte(), dir / name);
    Timeline read = read_labels(dir / name);
    expect_same_timeline(read, japanese_kitte(), 1e-7, false);
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 3);  // no temporary files left
}

TEST(LabelFiles, WriteReplacesAnExistingFile) {
  TempDir dir;
  testing::write_file(dir / "out.lab", "old contents\n");
  write_labels(english_hello(), dir / "out.lab");
  EXPECT_EQ(testing::read_file(dir / "out.lab"), format_labels(english_hello(), LabelFormat::Lab));
}

TEST(LabelFiles, FailedWriteLeavesTheTargetUntouchedAndNoTemporaryFile) {
  TempDir dir;
  testing::write_file(dir / "out.json", "old contents\n");
  Timeline unwritable{Language::English, {{0, 0.1, "QX", ""}}};
  EXPECT_THROW(write_labels(unwritable, dir / "out.json"), Error);
  EXPECT_EQ(testing::read_file(dir / "out.json"), "old contents\n");

  std::filesystem::create_directories(dir / "taken.lab" / "inside");
  try {
    write_labels(english_hello(), dir / "taken.lab");
    FAIL();
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("taken.lab"), std::string::npos) << error.what();
  }
  EXPECT_TRUE(std::filesystem::is_directory(dir / "taken.lab" / "inside"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 2);  // out.json, taken.lab
}

TEST(LabelFiles, MissingFolderIsNamed) {
  TempDir dir;
  try {
    write_labels(english_hello(), dir / "no" / "such" / "out.lab");
    FAIL();
  } catch (const Error& error) {
    std::string message = error.what();
    EXPECT_NE(message.find("does not exist"), std::string::npos) << message;
    EXPECT_NE(message.find((dir / "no" / "such").string()), std::string::npos) << message;
  }
}

TEST(LabelFiles, ReadOnlyFolderIsAnError) {
  TempDir dir;
  std::filesystem::create_directory(dir / "locked");
  chmod((dir / "locked").c_str(), 0555);
  if (access((dir / "locked").c_str(), W_OK) == 0) {
    chmod((dir / "locked").c_str(), 0755);
    GTEST_SKIP() << "running with permissions that ignore a read-only folder (root)";
  }
  try {
    write_labels(english_hello(), dir / "locked" / "out.lab");
    ADD_FAILURE() << "expected an error";
  } catch (const Error& error) {
    std::string message = error.what();
    EXPECT_NE(message.find("cannot write to folder"), std::string::npos) << message;
    EXPECT_NE(message.find("locked"), std::string::npos) << message;
  }
  chmod((dir / "locked").c_str(), 0755);
  EXPECT_TRUE(std::filesystem::is_empty(dir / "locked"));
}

TEST(LabelFiles, ReadErrorsNameTheFile) {
  TempDir dir;
  try {
    read_labels(dir / "missing.lab");
    FAIL();
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("not found"), std::string::npos) << error.what();
  }
  testing::write_file(dir / "bad.lab", "0 0.1 AA\n0.1 x B\n");
  try {
    read_labels(dir / "bad.lab");
    FAIL();
  } catch (const Error& error) {
    std::string message = error.what();
    EXPECT_TRUE(message.starts_with("'" + (dir / "bad.lab").string() + "' line 2:")) << message;
  }
}

// --- real files ----------------------------------------------------------------------------------------

TEST(LabelsRealData, CmuArcticFullContextLabels) {
  VOCALIP_REQUIRE_SHARED_DATA("cmu-arctic/arctic_a0009_phone.lab");
  Timeline timeline = read_labels(testing::shared_data() / "cmu-arctic/arctic_a0009_phone.lab");
  EXPECT_EQ(timeline.language, Language::English);
  ASSERT_EQ(timeline.segments.size(), 40u);
  std::vector<std::string> phones = phones_of(timeline);
  // "He turned sharply, ..." : hh iy t er n d sh aa r p l iy
  EXPECT_EQ(std::vector<std::string>(phones.begin(), phones.begin() + 13),
            (std::vector<std::string>{"sil", "HH", "IY", "T", "ER", "N", "D", "SH", "AA", "R", "P", "L", "IY"}));
  EXPECT_EQ(phones.back(), "sil");
  EXPECT_DOUBLE_EQ(timeline.segments.front().start, 0);
  EXPECT_NEAR(timeline.segments.back().end, 3.075, 1e-9);  // the recording is 3.095 s
  expect_contiguous(timeline);
  for (const auto& segment : timeline.segments) EXPECT_LT(segment.end - segment.start, 0.5) << segment.phone;
}

// The ESPS label file beside each TextGrid gives each phone's end time: the Phonetic tier must agree.
std::vector<LabelInterval> esps_phones(const std::string& text) {
  std::istringstream lines(text.substr(text.find("\n#") + 2));
  std::vector<LabelInterval> phones;
  double time = 0, start = 0;
  int color = 0;
  std::string label;
  while (lines >> time >> color >> label) {
    phones.push_back({start, time, label});
    start = time;
  }
  return phones;
}

TEST(LabelsRealData, EmuAndoslTextGridsMatchTheirEspsLabels) {
  VOCALIP_REQUIRE_SHARED_DATA("emuR-ae-andosl/TextGrid");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::shared_data() / "emuR-ae-andosl/TextGrid")) {
    SCOPED_TRACE(entry.path().string());
    std::string text = testing::read_file(entry.path());
    std::vector<TextGridTier> tiers = parse_textgrid(text);
    ASSERT_EQ(tiers.size(), 11u);
    for (const TextGridTier& tier : tiers)
      for (size_t i = 0; i < tier.intervals.size(); ++i) {
        EXPECT_LE(tier.intervals[i].start, tier.intervals[i].end) << tier.name;
        // Monotonic, not always contiguous: msajc022's Phoneme tier skips the aspiration after "p".
        if (i > 0 && tier.is_interval_tier) {
          EXPECT_GE(tier.intervals[i].start, tier.intervals[i - 1].end) << tier.name;
        }
      }
    std::vector<LabelInterval> phonetic;
    for (const LabelInterval& interval : parse_textgrid_tier(text, "Phonetic"))
      if (!interval.label.empty()) phonetic.push_back(interval);
    std::filesystem::path lab = entry.path().parent_path().parent_path() / "lab" / entry.path().filename().replace_extension(".lab");
    std::vector<LabelInterval> esps = esps_phones(testing::read_file(lab));
    ASSERT_FALSE(phonetic.empty());
    // ESPS lists every segment including the leading H#; the TextGrid leaves the pauses empty.
    size_t matched = 0;
    for (const LabelInterval& phone : phonetic)
      for (const LabelInterval& reference : esps)
        if (reference.label == phone.label && std::abs(reference.end - phone.end) < 1e-5) ++matched;
    EXPECT_EQ(matched, phonetic.size());
    // MRPA symbols are not our phone set: reading them as a timeline names the first foreign phone.
    expect_parse_error(text, LabelFormat::TextGrid, {"unknown phone", "Phonetic"});
    ++files;
  }
  EXPECT_EQ(files, 7);
}

}  // namespace
}  // namespace vocalip
