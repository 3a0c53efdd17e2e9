#include "timing/english_timing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <thread>

#include "core/error.h"
#include "phones/phone_set.h"
#include "text/english.h"

namespace vocalip {
namespace {

const EnglishFrontEnd& front_end() {
  static const EnglishFrontEnd instance;
  return instance;
}

Timeline timeline_of(const std::string& text) { return english_timeline_from_text(text, front_end().read(text)); }

double total(const Timeline& timeline) { return timeline.segments.back().end; }

std::vector<std::string> transcript_phones(const Transcript& transcript) {
  std::vector<std::string> phones;
  for (const Word& word : transcript.words) phones.insert(phones.end(), word.phones.begin(), word.phones.end());
  return phones;
}

std::vector<std::string> spoken_phones(const Timeline& timeline) {
  std::vector<std::string> phones;
  for (const PhoneSegment& segment : timeline.segments)
    if (segment.phone != kPause) phones.push_back(segment.phone);
  return phones;
}

// Pauses between the first and the last segment.
int inner_pauses(const Timeline& timeline) {
  int pauses = 0;
  for (size_t k = 1; k + 1 < timeline.segments.size(); ++k) pauses += timeline.segments[k].phone == kPause;
  return pauses;
}

void expect_well_formed(const Timeline& timeline) {
  ASSERT_GE(timeline.segments.size(), 3u);
  EXPECT_EQ(timeline.language, Language::English);
  EXPECT_EQ(timeline.segments.front().start, 0.0);
  EXPECT_EQ(timeline.segments.front().phone, kPause);
  EXPECT_EQ(timeline.segments.back().phone, kPause);
  EXPECT_LE(timeline.segments.front().end, 0.5);  // a short lead-in, not a long silence
  EXPECT_LE(timeline.segments.back().end - timeline.segments.back().start, 0.5);
  for (size_t k = 0; k < timeline.segments.size(); ++k) {
    const PhoneSegment& segment = timeline.segments[k];
    EXPECT_GT(segment.end, segment.start) << k << " " << segment.phone;
    if (k > 0) EXPECT_EQ(segment.start, timeline.segments[k - 1].end) << k;
    if (k > 0) EXPECT_FALSE(segment.phone == kPause && timeline.segments[k - 1].phone == kPause) << k;
    EXPECT_EQ(segment.word.empty(), segment.phone == kPause) << k;
  }
}

const char* const kSentences[] = {
    "The quick brown fox jumps over the lazy dog near the river bank.",
    "Dr. Smith paid $5.50 for 3 zorgleflaps on March 21st, 1984.",
    "I'll hedge my bets and take no risks.",
    "Vocalip animates mouths; it doesn't need a camera!",
    "bin blue at f two now",
};

TEST(EnglishTiming, PhonesAreTheTranscriptsInOrder) {
  for (const char* text : kSentences) {
    Transcript transcript = front_end().read(text);
    Timeline timeline = english_timeline_from_text(text, transcript);
    expect_well_formed(timeline);
    EXPECT_EQ(spoken_phones(timeline), transcript_phones(transcript)) << text;
    // Each phone carries its word: the words appear in order, each over a contiguous run.
    std::vector<std::string> words;
    for (const PhoneSegment& segment : timeline.segments)
      if (!segment.word.empty() && (words.empty() || words.back() != segment.word)) words.push_back(segment.word);
    std::vector<std::string> expected;
    for (const Word& word : transcript.words)
      if (expected.empty() || expected.back() != word.text) expected.push_back(word.text);
    EXPECT_EQ(words, expected) << text;
  }
}

TEST(EnglishTiming, TenWordsTakeAFewSeconds) {
  Timeline timeline = timeline_of("We walked along the quiet road until the sun went down.");
  EXPECT_GT(total(timeline), 2.0);
  EXPECT_LT(total(timeline), 5.0);
}

TEST(EnglishTiming, TwiceTheTextTakesAboutTwiceTheTime) {
  const std::string text = "We walked along the quiet road until the sun went down.";
  double once = total(timeline_of(text));
  double twice = total(timeline_of(text + " " + text));
  EXPECT_GT(twice / once, 1.7);
  EXPECT_LT(twice / once, 2.3);
}

TEST(EnglishTiming, LongTextScalesLinearly) {
  const std::string sentence = "She sells sea shells by the sea shore, and the shells she sells are sea shells. ";
  std::string text;
  for (int k = 0; k < 40; ++k) text += sentence;
  Transcript transcript = front_end().read(text);
  Timeline timeline = english_timeline_from_text(text, transcript);
  expect_well_formed(timeline);
  EXPECT_EQ(spoken_phones(timeline), transcript_phones(transcript));
  double ratio = total(timeline) / total(timeline_of(sentence));
  EXPECT_GT(ratio, 34);
  EXPECT_LT(ratio, 46);
}

TEST(EnglishTiming, PunctuationMakesPauses) {
  Timeline plain = timeline_of("one two three four five six seven eight");
  Timeline comma = timeline_of("one two three four, five six seven eight");
  Timeline sentences = timeline_of("One two three four. Five six seven eight.");
  EXPECT_EQ(inner_pauses(plain), 0);
  ASSERT_EQ(inner_pauses(comma), 1);
  EXPECT_EQ(inner_pauses(sentences), 1);
  for (size_t k = 1; k + 1 < comma.segments.size(); ++k) {
    if (comma.segments[k].phone != kPause) continue;
    EXPECT_EQ(comma.segments[k - 1].word, "four");  // at the comma, between words
    EXPECT_EQ(comma.segments[k + 1].word, "five");
    EXPECT_GE(comma.segments[k].end - comma.segments[k].start, 0.05);
  }
  EXPECT_GT(total(comma), total(plain));
}

TEST(EnglishTiming, VowelsLastLongerThanStops) {
  Timeline timeline = timeline_of(
      "Peter kept a big pot of good tea by the back door, and he gave a cup to everybody who came to talk.");
  const std::set<std::string> stops = {"P", "B", "T", "D", "K", "G"};
  double vowel_time = 0, stop_time = 0;
  int vowels = 0, stop_count = 0;
  for (const PhoneSegment& segment : timeline.segments) {
    double duration = segment.end - segment.start;
    if (segment.phone != kPause && phone_set(Language::English).at(segment.phone).kind == PhoneKind::Vowel) {
      vowel_time += duration;
      ++vowels;
    } else if (stops.contains(segment.phone)) {
      stop_time += duration;
      ++stop_count;
    }
  }
  ASSERT_GT(vowels, 10);
  ASSERT_GT(stop_count, 10);
  EXPECT_GT(vowel_time / vowels, 1.2 * stop_time / stop_count);
}

TEST(EnglishTiming, TimesATranscriptThatDiffersFromTheText) {
  // Words espeak does not say get typical durations; words it says that the transcript lacks are left out.
  Transcript transcript = front_end().read("hello there my friend");
  Timeline timeline = english_timeline_from_text("hello my good old friend", transcript);
  expect_well_formed(timeline);
  EXPECT_EQ(spoken_phones(timeline), transcript_phones(transcript));
  Timeline without_text = english_timeline_from_text("", transcript);
  expect_well_formed(without_text);
  EXPECT_EQ(spoken_phones(without_text), transcript_phones(transcript));
  EXPECT_GT(total(without_text), 0.8);
}

// Same phones, and times within a few milliseconds: espeak-ng carries a little synthesis state (its pitch
// flutter) from one call to the next, so even one thread's runs differ by a millisecond here and there.
bool nearly_equal(const Timeline& a, const Timeline& b) {
  if (a.segments.size() != b.segments.size()) return false;
  for (size_t k = 0; k < a.segments.size(); ++k)
    if (a.segments[k].phone != b.segments[k].phone || std::abs(a.segments[k].end - b.segments[k].end) > 0.03)
      return false;
  return true;
}

TEST(EnglishTiming, IsThreadSafe) {
  const std::string text = kSentences[1];
  const Transcript transcript = front_end().read(text);
  const Timeline expected = english_timeline_from_text(text, transcript);
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 10; ++i)
        if (!nearly_equal(english_timeline_from_text(text, transcript), expected)) ++mismatches[t];
    });
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(mismatches, std::vector<int>(4, 0));
}

// espeak-ng speaks the text as given; a letter it would read with another language's translator (an old
// Hangul final consonant, fuzz/findings/english_espeak_heap_use_after_free) must not reach it.
TEST(EnglishTiming, LettersOfOtherScriptsInTheTextAreLeftOut) {
  const std::string text = "hello \u11F8 world";
  Transcript transcript = front_end().read(text);
  Timeline timeline = english_timeline_from_text(text, transcript);
  expect_well_formed(timeline);
  EXPECT_EQ(spoken_phones(timeline), transcript_phones(transcript));
}

TEST(EnglishTiming, RejectsTranscriptsWithoutPhones) {
  EXPECT_THROW(english_timeline_from_text("hello", Transcript{}), Error);
  Transcript foreign{Language::English, {{"konnichiwa", {"k", "o", "N"}}}};
  EXPECT_THROW(english_timeline_from_text("hello", foreign), Error);
}

}  // namespace
}  // namespace vocalip
