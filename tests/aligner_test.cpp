#include "align/aligner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "audio/audio.h"
#include "core/error.h"
#include "labels/labels.h"
#include "test_support.h"

namespace vocalip {
namespace {

using testing::shared_data;

// One aligner for the whole suite: loading the model is the slow part.
Aligner& aligner() {
  static Aligner instance;
  return instance;
}

Word word(std::string text, std::vector<std::string> phones) { return {std::move(text), std::move(phones)}; }

// "He turned sharply, and faced Gregson across the table." in the CMU dictionary's phones, written out so
// the test does not depend on the text front end.
Transcript arctic_a0009_transcript() {
  return {Language::English,
          {word("he", {"HH", "IY"}), word("turned", {"T", "ER", "N", "D"}), word("sharply", {"SH", "AA", "R", "P", "L", "IY"}),
           word("and", {"AE", "N", "D"}), word("faced", {"F", "EY", "S", "T"}),
           word("gregson", {"G", "R", "EH", "G", "S", "AH", "N"}), word("across", {"AH", "K", "R", "AO", "S"}),
           word("the", {"DH", "AH"}), word("table", {"T", "EY", "B", "AH", "L"})}};
}

Audio arctic_a0009() { return load_audio(shared_data() / "cmu-arctic" / "arctic_a0009.wav"); }

std::vector<std::string> spoken_phones(const Timeline& timeline) {
  std::vector<std::string> phones;
  for (const auto& segment : timeline.segments)
    if (segment.phone != kPause) phones.push_back(segment.phone);
  return phones;
}

std::vector<std::string> transcript_phones(const Transcript& transcript) {
  std::vector<std::string> phones;
  for (const auto& w : transcript.words) phones.insert(phones.end(), w.phones.begin(), w.phones.end());
  return phones;
}

// Covers [0, duration] without gaps, every segment longer than zero, no two pauses in a row.
void expect_contiguous(const Timeline& timeline, double duration) {
  ASSERT_FALSE(timeline.segments.empty());
  EXPECT_EQ(timeline.segments.front().start, 0.0);
  EXPECT_NEAR(timeline.segments.back().end, duration, 1e-9);
  for (size_t i = 0; i < timeline.segments.size(); ++i) {
    const auto& segment = timeline.segments[i];
    EXPECT_GT(segment.end, segment.start) << "segment " << i;
    if (i == 0) continue;
    EXPECT_EQ(segment.start, timeline.segments[i - 1].end) << "segment " << i;
    EXPECT_FALSE(segment.phone == kPause && timeline.segments[i - 1].phone == kPause) << "segment " << i;
  }
}

void expect_error(const Audio& audio, const Transcript& transcript, const std::string& fragment) {
  try {
    aligner().align(audio, transcript);
    FAIL() << "expected an error containing '" << fragment << "'";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos) << error.what();
  }
}

TEST(Aligner, RealSpeechFollowsTheTranscriptAndTheReferenceLabels) {
  VOCALIP_REQUIRE_SHARED_DATA("cmu-arctic/arctic_a0009.wav");
  const Audio audio = arctic_a0009();
  const Transcript transcript = arctic_a0009_transcript();
  const Timeline timeline = aligner().align(audio, transcript);

  EXPECT_EQ(spoken_phones(timeline), transcript_phones(transcript));
  expect_contiguous(timeline, audio.duration());
  EXPECT_EQ(timeline.segments.front().phone, kPause);  // the recording starts and ends with silence
  EXPECT_EQ(timeline.segments.back().phone, kPause);
  EXPECT_FALSE(timeline.low_confidence) << timeline.confidence;
  for (const auto& segment : timeline.segments) EXPECT_EQ(segment.phone == kPause, segment.word.empty());

  // The HTS labels have the same phones (ax for AH) and no pause after "sharply,": compare every boundary
  // between two spoken phones, in order.
  std::vector<double> reference;
  for (const auto& interval : parse_lab_intervals(testing::read_file(shared_data() / "cmu-arctic" / "arctic_a0009_phone.lab")))
    if (interval.label != "sil" && interval.label != "pau") reference.push_back(interval.end);
  std::vector<double> aligned;
  for (const auto& segment : timeline.segments)
    if (segment.phone != kPause) aligned.push_back(segment.end);
  ASSERT_EQ(aligned.size(), reference.size());
  int within_50ms = 0;
  for (size_t i = 0; i < aligned.size(); ++i) within_50ms += std::abs(aligned[i] - reference[i]) <= 0.050;
  EXPECT_GE(within_50ms, int(0.9 * double(aligned.size())));
}

TEST(Aligner, ReportsProgressUpToTheEnd) {
  VOCALIP_REQUIRE_SHARED_DATA("cmu-arctic/arctic_a0009.wav");
  std::vector<double> shares;
  aligner().align(arctic_a0009(), arctic_a0009_transcript(), [&](double share) { shares.push_back(share); });
  ASSERT_FALSE(shares.empty());
  EXPECT_TRUE(std::is_sorted(shares.begin(), shares.end()));
  EXPECT_DOUBLE_EQ(shares.back(), 1.0);
}

TEST(Aligner, DetectsAPauseBetweenWordsAndAddsNoneElsewhere) {
  VOCALIP_REQUIRE_SHARED_DATA("cmu-arctic/arctic_a0009.wav");
  // The sentence twice with 0.6 s of silence between: one pause there, none inside either sentence.
  const Audio once = arctic_a0009();
  Audio twice = once;
  twice.samples.insert(twice.samples.end(), size_t(0.6 * kAlignSampleRate), 0.0f);
  twice.samples.insert(twice.samples.end(), once.samples.begin(), once.samples.end());
  Transcript transcript = arctic_a0009_transcript();
  const auto words = transcript.words;
  transcript.words.insert(transcript.words.end(), words.begin(), words.end());

  const Timeline timeline = aligner().align(twice, transcript);
  expect_contiguous(timeline, twice.duration());
  EXPECT_EQ(spoken_phones(timeline), transcript_phones(transcript));
  std::vector<PhoneSegment> inner_pauses;
  for (size_t i = 1; i + 1 < timeline.segments.size(); ++i)
    if (timeline.segments[i].phone == kPause) inner_pauses.push_back(timeline.segments[i]);
  ASSERT_EQ(inner_pauses.size(), 1u);
  const double gap_start = once.duration(), gap_end = once.duration() + 0.6;
  // The pause covers the inserted silence (and the recording's own trailing and leading silence).
  EXPECT_LE(inner_pauses[0].start, gap_start + 0.02);
  EXPECT_GE(inner_pauses[0].end, gap_end - 0.02);
}

TEST(Aligner, FlagsOrRejectsATranscriptOfOtherWords) {
  VOCALIP_REQUIRE_SHARED_DATA("cmu-arctic/arctic_a0009.wav");
  const Transcript other{Language::English,
                         {word("now", {"N", "AW"}), word("is", {"IH", "Z"}), word("winter", {"W", "IH", "N", "T", "ER"}),
                          word("of", {"AH", "V"}), word("our", {"AW", "ER"}), word("discontent", {"D", "IH", "S", "K", "AH", "N", "T", "EH", "N", "T"}),
                          word("made", {"M", "EY", "D"}), word("glorious", {"G", "L", "AO", "R", "IY", "AH", "S"}),
                          word("summer", {"S", "AH", "M", "ER"})}};
  try {
    const Timeline timeline = aligner().align(arctic_a0009(), other);
    EXPECT_TRUE(timeline.low_confidence) << timeline.confidence;
    EXPECT_LT(timeline.confidence, aligner().align(arctic_a0009(), arctic_a0009_transcript()).confidence);
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("does not match"), std::string::npos) << error.what();
  }
}

TEST(Aligner, JapanesePhonesAlignThroughTheirAcousticPhones) {
  VOCALIP_REQUIRE_SHARED_DATA("julius-segkit-sample-ja/sample.wav");
  // きょーわいいてんきだ (kyou wa ii tenki da); ky aligns as K Y but is one segment.
  const Transcript transcript{Language::Japanese,
                              {word("きょう", {"ky", "o:"}), word("は", {"w", "a"}), word("いい", {"i:"}),
                               word("天気", {"t", "e", "N", "k", "i"}), word("だ", {"d", "a"})}};
  const Audio audio = load_audio(shared_data() / "julius-segkit-sample-ja" / "sample.wav");
  const Timeline timeline = aligner().align(audio, transcript);
  EXPECT_EQ(timeline.language, Language::Japanese);
  EXPECT_EQ(spoken_phones(timeline), transcript_phones(transcript));
  expect_contiguous(timeline, audio.duration());
  EXPECT_FALSE(timeline.low_confidence) << timeline.confidence;
}

TEST(Aligner, OnePhoneTranscriptOnShortSpeech) {
  VOCALIP_REQUIRE_SHARED_DATA("cmu-arctic/arctic_a0009.wav");
  Audio audio = arctic_a0009();
  audio.samples.resize(size_t(0.45 * kAlignSampleRate));  // leading silence and "he"
  const Timeline timeline = aligner().align(audio, {Language::English, {word("he", {"IY"})}});
  EXPECT_EQ(spoken_phones(timeline), std::vector<std::string>{"IY"});
  expect_contiguous(timeline, audio.duration());
}

TEST(Aligner, ResamplesAudioAtAnotherRate) {
  VOCALIP_REQUIRE_SHARED_DATA("cmu-arctic/arctic_a0009.wav");
  const Audio audio = arctic_a0009();
  const Audio at_8k = to_mono_resampled(audio.samples, 1, kAlignSampleRate, 8000);
  const Timeline timeline = aligner().align(at_8k, arctic_a0009_transcript());
  expect_contiguous(timeline, at_8k.duration());
  EXPECT_EQ(spoken_phones(timeline), transcript_phones(arctic_a0009_transcript()));
}

TEST(Aligner, RejectsAudioTooShortForTheTranscript) {
  Audio audio;
  audio.samples.assign(size_t(0.3 * kAlignSampleRate), 0.0f);
  for (size_t i = 0; i < audio.samples.size(); ++i) audio.samples[i] = 0.1f * float(std::sin(double(i) * 0.05));
  Transcript long_text = arctic_a0009_transcript();  // 40 phones need at least 1.2 s
  expect_error(audio, long_text, "too short");
}

TEST(Aligner, RejectsTinyAndEmptyInputs) {
  expect_error(Audio{}, arctic_a0009_transcript(), "empty");
  Audio tiny;
  tiny.samples.assign(400, 0.01f);  // 25 ms: not one analysis frame
  expect_error(tiny, {Language::English, {word("a", {"AH"})}}, "too short");
  Audio one_second;
  one_second.samples.assign(kAlignSampleRate, 0.0f);
  expect_error(one_second, {Language::English, {word("", {})}}, "no phones");
}

TEST(Aligner, NoiseEndsInAnErrorOrAFlaggedResult) {
  std::mt19937 random(7);
  std::normal_distribution<float> noise(0.0f, 0.1f);
  Audio audio;
  for (int i = 0; i < 3 * kAlignSampleRate; ++i) audio.samples.push_back(std::clamp(noise(random), -1.0f, 1.0f));
  try {
    const Timeline timeline = aligner().align(audio, arctic_a0009_transcript());
    expect_contiguous(timeline, audio.duration());
    EXPECT_TRUE(timeline.low_confidence) << timeline.confidence;
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("does not match"), std::string::npos) << error.what();
  }
}

// "he was not an ill disposed young man" (pocketsphinx-testdata's LibriVox 0880), in CMU dictionary phones.
Transcript librivox_0880_transcript() {
  return {Language::English,
          {word("he", {"HH", "IY"}), word("was", {"W", "AA", "Z"}), word("not", {"N", "AA", "T"}), word("an", {"AE", "N"}),
           word("ill", {"IH", "L"}), word("disposed", {"D", "IH", "S", "P", "OW", "Z", "D"}), word("young", {"Y", "AH", "NG"}),
           word("man", {"M", "AE", "N"})}};
}

const std::filesystem::path kLibrivox = "/usr/share/pocketsphinx/test/data/librivox";

// An utterance's alignment depends on that utterance alone: an aligner that has aligned other recordings
// (another speaker, other room noise) first gives the same boundaries and the same confidence, to the bit,
// as a fresh one.
TEST(Aligner, ResultDoesNotDependOnWhatTheAlignerAlignedBefore) {
  VOCALIP_REQUIRE_SHARED_DATA("cmu-arctic/arctic_a0009.wav");
  const auto librivox_0880 = kLibrivox / "sense_and_sensibility_01_austen_64kb-0880.wav";
  if (!std::filesystem::exists(librivox_0880)) GTEST_SKIP() << "pocketsphinx-testdata not installed";
  const Audio arctic = arctic_a0009(), librivox = load_audio(librivox_0880);

  Aligner fresh;
  const Timeline arctic_alone = fresh.align(arctic, arctic_a0009_transcript());
  Aligner other;
  const Timeline librivox_alone = other.align(librivox, librivox_0880_transcript());

  // other: LibriVox, then ARCTIC; fresh: ARCTIC, then LibriVox.
  const Timeline arctic_after = other.align(arctic, arctic_a0009_transcript());
  const Timeline librivox_after = fresh.align(librivox, librivox_0880_transcript());
  EXPECT_EQ(arctic_after.segments, arctic_alone.segments);
  EXPECT_EQ(arctic_after.confidence, arctic_alone.confidence);
  EXPECT_EQ(librivox_after.segments, librivox_alone.segments);
  EXPECT_EQ(librivox_after.confidence, librivox_alone.confidence);

  // Again after noise, and the same utterance twice in a row.
  std::mt19937 random(3);
  std::normal_distribution<float> noise(0.0f, 0.05f);
  Audio noisy;
  for (int i = 0; i < 2 * kAlignSampleRate; ++i) noisy.samples.push_back(noise(random));
  try {
    other.align(noisy, {Language::English, {word("he", {"HH", "IY"})}});
  } catch (const Error&) {
  }
  const Timeline arctic_after_noise = other.align(arctic, arctic_a0009_transcript());
  EXPECT_EQ(arctic_after_noise.segments, arctic_alone.segments);
  EXPECT_EQ(arctic_after_noise.confidence, arctic_alone.confidence);
  const Timeline arctic_again = other.align(arctic, arctic_a0009_transcript());
  EXPECT_EQ(arctic_again.segments, arctic_alone.segments);
  EXPECT_EQ(arctic_again.confidence, arctic_alone.confidence);
}

TEST(Aligner, UnknownModelDirectoryIsAClearError) {
  try {
    Aligner broken(AlignerOptions{"/nonexistent/model"});
    FAIL() << "expected an error";
  } catch (const Error& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/model"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace vocalip
