// Japanese timing from text alone (Open JTalk and duration statistics), the Open JTalk runner and its
// synthesised speech with exact labels.
#include <gtest/gtest.h>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"
#include "test_support.h"
#include "text/japanese.h"
#include "timing/japanese_timing.h"
#include "timing/open_jtalk.h"

namespace vocalip {
namespace {

using Phones = std::vector<std::string>;

const JapaneseFrontEnd& front_end() {
  static const JapaneseFrontEnd instance;
  return instance;
}

#define REQUIRE_OPEN_JTALK()                                                                                 \
  do {                                                                                                       \
    if (!open_jtalk_available())                                                                             \
      GTEST_SKIP() << "Open JTalk or its voice is not installed (open-jtalk, hts-voice-nitech-jp-atr503-m001)"; \
  } while (0)

Phones transcript_phones(const Transcript& transcript) {
  Phones phones;
  for (const Word& word : transcript.words) phones.insert(phones.end(), word.phones.begin(), word.phones.end());
  return phones;
}

Phones phones_without_pauses(const Timeline& timeline) {
  Phones phones;
  for (const auto& segment : timeline.segments)
    if (segment.phone != kPause) phones.push_back(segment.phone);
  return phones;
}

double length(const PhoneSegment& segment) { return segment.end - segment.start; }

// What every timeline from text must be: the transcript's phones in order, between a leading and a
// trailing pause, contiguous from 0, every segment of positive length, word names on the phones.
void expect_well_formed(const Timeline& timeline, const Transcript& transcript) {
  ASSERT_GE(timeline.segments.size(), 3u);
  EXPECT_EQ(timeline.language, Language::Japanese);
  EXPECT_EQ(phones_without_pauses(timeline), transcript_phones(transcript));
  EXPECT_EQ(timeline.segments.front().phone, kPause);
  EXPECT_EQ(timeline.segments.back().phone, kPause);
  EXPECT_DOUBLE_EQ(timeline.segments.front().start, 0.0);
  for (size_t i = 0; i < timeline.segments.size(); ++i) {
    const PhoneSegment& segment = timeline.segments[i];
    EXPECT_GT(length(segment), 0) << i;
    EXPECT_EQ(segment.word.empty(), segment.phone == kPause) << i;
    if (i > 0) {
      EXPECT_DOUBLE_EQ(segment.start, timeline.segments[i - 1].end) << i;
      EXPECT_FALSE(segment.phone == kPause && timeline.segments[i - 1].phone == kPause) << "two pauses in a row at " << i;
    }
  }
}

size_t inner_pauses(const Timeline& timeline) {
  return size_t(std::count_if(timeline.segments.begin() + 1, timeline.segments.end() - 1,
                              [](const PhoneSegment& s) { return s.phone == kPause; }));
}

Phones expand_long_vowels(const Phones& phones) {
  Phones expanded;
  for (const auto& phone : phones) {
    if (phone.size() == 2 && phone[1] == ':') expanded.insert(expanded.end(), 2, std::string(1, phone[0]));
    else expanded.push_back(phone);
  }
  return expanded;
}

size_t edit_distance(const Phones& a, const Phones& b) {
  std::vector<size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), 0);
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row.back();
}

std::vector<std::string> real_transcripts() {
  std::vector<std::string> texts;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(testing::shared_data() / "ja-speech")) {
    std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".txt" && name.find(".reading.") == std::string::npos)
      texts.push_back(testing::read_file(entry.path()));
  }
  return texts;
}

constexpr const char* kSentence = "今日は良い天気ですね。東京へ行きましょう";

// ---- Duration statistics ------------------------------------------------------------------------------

TEST(JapaneseStatisticsTiming, GivesTheTranscriptPhonesWithTableDurations) {
  Transcript transcript = front_end().read(kSentence);
  Timeline timeline = japanese_timeline_from_text(kSentence, transcript, JapaneseDurations::Statistics);
  expect_well_formed(timeline, transcript);
  // Within the utterance, a phone lasts its mean from data/durations/ja.tsv (phrase-final before a pause).
  for (size_t i = 1; i + 1 < timeline.segments.size(); ++i) {
    const PhoneSegment& segment = timeline.segments[i];
    if (segment.phone == kPause) continue;
    bool before_pause = timeline.segments[i + 1].phone == kPause;
    EXPECT_NEAR(length(segment), japanese_phone_duration(segment.phone, before_pause), 1e-9) << i << " " << segment.phone;
  }
}

TEST(JapaneseStatisticsTiming, PausesWherePunctuationIs) {
  Transcript with_comma = front_end().read("今日は、晴れ");
  Transcript without = front_end().read("今日は晴れ");
  EXPECT_EQ(inner_pauses(japanese_timeline_from_text("今日は、晴れ", with_comma, JapaneseDurations::Statistics)), 1u);
  EXPECT_EQ(inner_pauses(japanese_timeline_from_text("今日は晴れ", without, JapaneseDurations::Statistics)), 0u);
}

TEST(JapaneseStatisticsTiming, TableLengthensPhraseFinalVowelsAndLongVowels) {
  for (const char* vowel : {"a", "i", "u", "e", "o"}) {
    EXPECT_GT(japanese_phone_duration(vowel, true), japanese_phone_duration(vowel, false)) << vowel;
    EXPECT_GT(japanese_phone_duration(std::string(vowel) + ":", false), 1.5 * japanese_phone_duration(vowel, false)) << vowel;
  }
  EXPECT_LT(japanese_phone_duration("U", false), japanese_phone_duration("a", false));  // devoiced: short
  EXPECT_THROW(japanese_phone_duration("xx", false), Error);
}

TEST(JapaneseStatisticsTiming, TimesEveryRealTranscript) {
  VOCALIP_REQUIRE_SHARED_DATA("ja-speech");
  for (const std::string& text : real_transcripts()) {
    Transcript transcript = front_end().read(text);
    Timeline timeline = japanese_timeline_from_text(text, transcript, JapaneseDurations::Statistics);
    expect_well_formed(timeline, transcript);
    // Read speech runs at roughly 5 to 12 morae a second; the statistics should land in that range.
    double seconds = timeline.segments.back().end;
    double phones = double(transcript_phones(transcript).size());
    EXPECT_GT(phones / seconds, 5) << text;
    EXPECT_LT(phones / seconds, 25) << text;
  }
}

TEST(JapaneseTiming, RejectsATranscriptWithoutPhones) {
  Transcript empty;
  empty.language = Language::Japanese;
  EXPECT_THROW(japanese_timeline_from_text("", empty, JapaneseDurations::Statistics), Error);
}

// ---- Open JTalk ---------------------------------------------------------------------------------------

TEST(OpenJTalk, UnavailableProgramIsReportedNotCrashed) {
  OpenJTalkOptions missing;
  missing.program = "/nonexistent/open_jtalk";
  EXPECT_FALSE(open_jtalk_available(missing));
  EXPECT_THROW(open_jtalk_phones("今日は", missing), Error);
  OpenJTalkOptions no_voice;
  no_voice.voice = "/nonexistent/voice.htsvoice";
  EXPECT_FALSE(open_jtalk_available(no_voice));
}

TEST(OpenJTalk, PhonesAreContiguousFramesOfFiveMilliseconds) {
  REQUIRE_OPEN_JTALK();
  Timeline labels = open_jtalk_phones(kSentence);
  ASSERT_GT(labels.segments.size(), 10u);
  EXPECT_EQ(labels.segments.front().phone, kPause);
  EXPECT_EQ(labels.segments.back().phone, kPause);
  EXPECT_EQ(inner_pauses(labels), 1u);  // at 。
  for (size_t i = 0; i < labels.segments.size(); ++i) {
    const PhoneSegment& segment = labels.segments[i];
    EXPECT_GT(length(segment), 0);
    double frames = segment.end / 0.005;
    EXPECT_NEAR(frames, std::round(frames), 1e-6) << "boundary not on the 5 ms frame grid: " << segment.end;
    if (i > 0) {
      EXPECT_DOUBLE_EQ(segment.start, labels.segments[i - 1].end);
    }
  }
}

TEST(OpenJTalk, ReadsEveryLineAndTextLongerThanItsBuffer) {
  REQUIRE_OPEN_JTALK();
  std::string sentence = "今日は良い天気ですね。";
  size_t one = phones_without_pauses(open_jtalk_phones(sentence)).size();
  EXPECT_EQ(phones_without_pauses(open_jtalk_phones(sentence + "\n" + sentence)).size(), 2 * one);
  std::string long_text;
  for (int i = 0; i < 40; ++i) long_text += sentence;  // 1320 bytes: more than Open JTalk reads in one run
  Timeline labels = open_jtalk_phones(long_text);
  EXPECT_EQ(phones_without_pauses(labels).size(), 40 * one);
  for (size_t i = 1; i < labels.segments.size(); ++i) EXPECT_DOUBLE_EQ(labels.segments[i].start, labels.segments[i - 1].end);
}

TEST(OpenJTalk, FrontEndReadsTheRealTranscriptsAsOpenJTalkDoes) {
  REQUIRE_OPEN_JTALK();
  VOCALIP_REQUIRE_SHARED_DATA("ja-speech");
  size_t phones = 0, differences = 0;
  for (const std::string& text : real_transcripts()) {
    Phones ours = expand_long_vowels(transcript_phones(front_end().read(text)));
    Phones theirs = phones_without_pauses(open_jtalk_phones(text));
    phones += ours.size();
    differences += edit_distance(ours, theirs);
  }
  double agreement = 1 - double(differences) / double(phones);
  RecordProperty("phone_agreement", std::to_string(agreement));
  std::cout << "front end vs Open JTalk on " << phones << " phones: " << differences << " differ (agreement "
            << agreement << ")\n";
  EXPECT_GE(agreement, 0.98);
}

TEST(OpenJTalkTiming, KeepsOpenJTalkDurationsOnTheTranscriptPhones) {
  REQUIRE_OPEN_JTALK();
  Transcript transcript = front_end().read(kSentence);
  Timeline labels = open_jtalk_phones(kSentence);
  Timeline timeline = japanese_timeline_from_text(kSentence, transcript);
  expect_well_formed(timeline, transcript);
  EXPECT_NEAR(timeline.segments.back().end, labels.segments.back().end, 1e-9);  // no time lost or made up
  EXPECT_EQ(inner_pauses(timeline), inner_pauses(labels));
  // 今日 is ky o: for us and ky o o for Open JTalk: the long vowel lasts both of its vowels.
  ASSERT_EQ(timeline.segments[2].phone, "o:");
  EXPECT_NEAR(length(timeline.segments[2]), length(labels.segments[2]) + length(labels.segments[3]), 1e-9);
  // The pauses differ from the statistics path: this is Open JTalk's timing, not the table's.
  Timeline statistics = japanese_timeline_from_text(kSentence, transcript, JapaneseDurations::Statistics);
  EXPECT_NE(timeline.segments.back().end, statistics.segments.back().end);
}

TEST(OpenJTalkTiming, TimesEveryRealTranscript) {
  REQUIRE_OPEN_JTALK();
  VOCALIP_REQUIRE_SHARED_DATA("ja-speech");
  for (const std::string& text : real_transcripts()) {
    Transcript transcript = front_end().read(text);
    expect_well_formed(japanese_timeline_from_text(text, transcript), transcript);
  }
}

TEST(OpenJTalkTiming, MatchesLabelsThatDifferFromTheTranscript) {
  Transcript transcript{Language::Japanese, {{"きょう", {"ky", "o:"}}, {"は", {"w", "a"}}, {"いい", {"i", "i"}}}};
  // Open JTalk's labels with an extra phone (h), a missing one (the second i) and a devoicing difference.
  Timeline labels{Language::Japanese, {}};
  double t = 0;
  for (auto [phone, seconds] : std::vector<std::pair<const char*, double>>{
           {"sil", 0.3}, {"ky", 0.1}, {"o", 0.05}, {"o", 0.07}, {"h", 0.02}, {"w", 0.06}, {"A", 0.08}, {"pau", 0.2}, {"i", 0.09}, {"sil", 0.4}}) {
    labels.segments.push_back({t, t + seconds, std::string(phone) == "pau" ? kPause : phone, ""});
    t += seconds;
  }
  Timeline timeline = timeline_from_open_jtalk_labels(labels, transcript);
  expect_well_formed(timeline, transcript);
  EXPECT_NEAR(length(timeline.segments[2]), 0.07 + 0.05 + 0.02, 1e-9);  // o: = o + o, and the extra h after it
  EXPECT_NEAR(length(timeline.segments[4]), 0.08, 1e-9);                // a took A's time
  // One i takes Open JTalk's i, the other (missing there) its duration from the statistics.
  auto near = [](double a, double b) { return std::abs(a - b) < 1e-9; };
  double first_i = length(timeline.segments[6]), second_i = length(timeline.segments[7]);
  EXPECT_TRUE((near(first_i, 0.09) && near(second_i, japanese_phone_duration("i", true))) ||
              (near(second_i, 0.09) && near(first_i, japanese_phone_duration("i", false))))
      << first_i << " " << second_i;
  EXPECT_EQ(inner_pauses(timeline), 1u);
  EXPECT_NEAR(length(timeline.segments.front()), 0.3, 1e-9);
  EXPECT_NEAR(length(timeline.segments.back()), 0.4, 1e-9);
}

// ---- Synthesised speech with exact labels ------------------------------------------------------------

struct WavSamples {
  std::vector<float> samples;
  int rate = 0;
};

WavSamples read_wav(const std::filesystem::path& path) {
  SF_INFO info{};
  SNDFILE* file = sf_open(path.c_str(), SFM_READ, &info);
  if (!file) return {};
  WavSamples wav{std::vector<float>(size_t(info.frames) * size_t(info.channels)), info.samplerate};
  sf_readf_float(file, wav.samples.data(), info.frames);
  sf_close(file);
  return wav;
}

double rms(const WavSamples& wav, double start, double end) {
  size_t first = size_t(start * wav.rate), last = std::min(wav.samples.size(), size_t(end * wav.rate));
  double sum = 0;
  for (size_t i = first; i < last; ++i) sum += double(wav.samples[i]) * wav.samples[i];
  return last > first ? std::sqrt(sum / double(last - first)) : 0;
}

TEST(OpenJTalkSpeech, LabelsMatchTheAudioTheyCameWith) {
  REQUIRE_OPEN_JTALK();
  testing::TempDir dir;
  SynthesisedSpeech speech = open_jtalk_speak("今日は良い天気ですね、明日は雨でしょう。", dir / "speech.wav");
  WavSamples wav = read_wav(speech.wav);
  ASSERT_FALSE(wav.samples.empty());
  EXPECT_EQ(speech.sample_rate, 48000);
  EXPECT_EQ(wav.rate, speech.sample_rate);
  double audio_seconds = double(wav.samples.size()) / wav.rate;
  EXPECT_NEAR(speech.labels.segments.back().end, audio_seconds, 0.005);  // same time base, to the frame
  // Pauses in the labels are quiet in the audio, and speech is not.
  double speech_rms = 0, loudest_pause = 0;
  size_t pauses = 0;
  for (const PhoneSegment& segment : speech.labels.segments) {
    // The edges of a pause carry the neighbours' onset and release: look at its middle.
    double quarter = length(segment) / 4;
    if (segment.phone == kPause) {
      loudest_pause = std::max(loudest_pause, rms(wav, segment.start + quarter, segment.end - quarter));
      ++pauses;
    }
  }
  speech_rms = rms(wav, speech.labels.segments.front().end, speech.labels.segments.back().start);
  std::cout << "synthesised " << audio_seconds << " s at " << wav.rate << " Hz; labels end at " << speech.labels.segments.back().end
            << " s; loudest pause RMS " << loudest_pause << " vs speech RMS " << speech_rms << "\n";
  EXPECT_EQ(pauses, 3u);  // leading, at 、, trailing
  EXPECT_GT(speech_rms, 0.02);
  EXPECT_LT(loudest_pause, 0.1 * speech_rms) << "a labelled pause is not silent: the labels are not on the audio's time base";
}

TEST(OpenJTalkSpeech, RefusesTextThatNeedsMoreThanOneRun) {
  REQUIRE_OPEN_JTALK();
  testing::TempDir dir;
  EXPECT_THROW(open_jtalk_speak("一行目\n二行目", dir / "speech.wav"), Error);
}

}  // namespace
}  // namespace vocalip
