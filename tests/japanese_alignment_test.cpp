// Japanese alignment end to end: text through the Japanese front end, audio through the aligner (whose
// Japanese phones align as the English acoustic phones of data/phones/ja.tsv). Synthesised speech of Open
// JTalk has exact labels, so its boundaries are checked against them; the real sample has no reference
// timing, so its phones and the plausibility of their times are checked. The full measurement is the
// Japanese rows of bench/run_alignment_accuracy.sh; the phone mapping is tuned on other sentences
// (bench/data/ja_sentences.txt) than these.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "align/aligner.h"
#include "audio/audio.h"
#include "test_support.h"
#include "text/japanese.h"
#include "timing/japanese_timing.h"
#include "timing/open_jtalk.h"

namespace vocalip {
namespace {

using Phones = std::vector<std::string>;

Aligner& aligner() {
  static Aligner instance;
  return instance;
}

const JapaneseFrontEnd& front_end() {
  static const JapaneseFrontEnd instance;
  return instance;
}

Phones spoken_phones(const Timeline& timeline) {
  Phones phones;
  for (const auto& segment : timeline.segments)
    if (segment.phone != kPause) phones.push_back(segment.phone);
  return phones;
}

// Ends of the spoken phones, in order.
std::vector<double> spoken_phone_ends(const Timeline& timeline) {
  std::vector<double> ends;
  for (const auto& segment : timeline.segments)
    if (segment.phone != kPause) ends.push_back(segment.end);
  return ends;
}

// Starts at 0, ends at the audio's end, every segment follows the last without a gap and is longer than zero.
void expect_contiguous(const Timeline& timeline, double duration) {
  ASSERT_FALSE(timeline.segments.empty());
  EXPECT_EQ(timeline.segments.front().start, 0.0);
  EXPECT_NEAR(timeline.segments.back().end, duration, 1e-9);
  for (size_t i = 0; i < timeline.segments.size(); ++i) {
    EXPECT_GT(timeline.segments[i].end, timeline.segments[i].start) << "segment " << i;
    if (i > 0) EXPECT_EQ(timeline.segments[i].start, timeline.segments[i - 1].end) << "segment " << i;
  }
}

double rms(const Audio& audio, double start, double end) {
  const size_t first = size_t(start * audio.sample_rate);
  const size_t last = std::min(audio.samples.size(), size_t(end * audio.sample_rate));
  double sum = 0;
  for (size_t i = first; i < last; ++i) sum += double(audio.samples[i]) * audio.samples[i];
  return last > first ? std::sqrt(sum / double(last - first)) : 0;
}

// Sentences none of which is in the tuning set; chosen so that the front end reads each exactly as Open
// JTalk does (checked below), so every boundary between two spoken phones has an exact reference.
const char* const kSentences[] = {
    "今日は良い天気ですね、明日は雨でしょう。",
    "私の趣味は、古いお寺の写真を撮ることです。",
    "りんごを三つと、青い傘を買ってきてください。",
};

TEST(JapaneseAlignment, OpenJTalkSpeechWithinFiftyMillisecondsOfItsLabels) {
  if (!open_jtalk_available())
    GTEST_SKIP() << "Open JTalk or its voice is not installed (open-jtalk, hts-voice-nitech-jp-atr503-m001)";
  testing::TempDir dir;
  size_t boundaries = 0, within_50ms = 0;
  for (const char* text : kSentences) {
    const SynthesisedSpeech speech = open_jtalk_speak(text, dir / "speech.wav");
    const Transcript transcript = front_end().read(text);
    const Timeline reference = timeline_from_open_jtalk_labels(speech.labels, transcript);
    ASSERT_NEAR(reference.segments.back().end, speech.labels.segments.back().end, 1e-9)
        << text << ": the front end reads a phone Open JTalk does not say, so the reference has a guessed time";
    const Audio audio = load_audio(speech.wav);
    const Timeline aligned = aligner().align(audio, transcript);
    ASSERT_EQ(spoken_phones(aligned), spoken_phones(reference)) << text;
    expect_contiguous(aligned, audio.duration());
    EXPECT_FALSE(aligned.low_confidence) << text << ": confidence " << aligned.confidence;

    const std::vector<double> aligned_ends = spoken_phone_ends(aligned), reference_ends = spoken_phone_ends(reference);
    for (size_t i = 0; i < aligned_ends.size(); ++i)
      within_50ms += std::abs(aligned_ends[i] - reference_ends[i]) <= 0.050;
    boundaries += aligned_ends.size();
  }
  const double share = double(within_50ms) / double(boundaries);
  RecordProperty("share_within_50ms", std::to_string(share));
  EXPECT_GE(share, 0.90) << within_50ms << " of " << boundaries << " phone ends within 50 ms";
}

// The real sample through the front end (the CLI's path); aligner_test checks the aligner alone on it
// with a hand-written transcript.
TEST(JapaneseAlignment, RealSampleReadByTheFrontEndAlignsPlausibly) {
  VOCALIP_REQUIRE_SHARED_DATA("julius-segkit-sample-ja/sample.wav");
  const auto dir = testing::shared_data() / "julius-segkit-sample-ja";
  const Audio audio = load_audio(dir / "sample.wav");
  const Timeline timeline = aligner().align(audio, front_end().read(testing::read_file(dir / "sample.txt")));

  // きょーわいいてんきだ
  EXPECT_EQ(spoken_phones(timeline), (Phones{"ky", "o:", "w", "a", "i", "i", "t", "e", "N", "k", "i", "d", "a"}));
  expect_contiguous(timeline, audio.duration());
  EXPECT_FALSE(timeline.low_confidence) << timeline.confidence;
  // The recording starts and ends in silence. Every pause found is quiet: its noise floor is a tenth of the
  // speech's RMS, the short pause before t (てんき) a quarter; a pause put inside a vowel is as loud as speech.
  ASSERT_EQ(timeline.segments.front().phone, kPause);
  ASSERT_EQ(timeline.segments.back().phone, kPause);
  const double speech_rms = rms(audio, timeline.segments.front().end, timeline.segments.back().start);
  for (const auto& segment : timeline.segments)
    if (segment.phone == kPause)
      EXPECT_LT(rms(audio, segment.start, segment.end), 0.4 * speech_rms) << "pause at " << segment.start << " s";
  // Spoken at an ordinary rate: no phone swallows a stretch longer than a long vowel lasts.
  for (const auto& segment : timeline.segments)
    if (segment.phone != kPause) EXPECT_LE(segment.end - segment.start, 0.40) << segment.phone;
}

}  // namespace
}  // namespace vocalip
