// Phones from the voice alone (align/phone_recognition.h): the timeline `vocalip animate AUDIO` uses without a
// transcript, checked against the forced alignment of real speech with its transcript.
#include "align/phone_recognition.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "align/aligner.h"
#include "audio/audio.h"
#include "core/error.h"
#include "model/default_model.h"
#include "phones/phone_set.h"
#include "synth/synthesize.h"
#include "test_support.h"
#include "training/grid_corpus.h"

namespace vocalip {
namespace {

using testing::shared_data;

// The lip group of the phone at time t, or "" past the end.
std::string group_at(const Timeline& timeline, double t) {
  for (size_t i = 0; i < timeline.segments.size(); ++i)
    if (timeline.segments[i].start <= t && t < timeline.segments[i].end) return lip_group(timeline, i);
  return "";
}

bool is_vowel_group(const std::string& group) {
  return group.size() == 1 && std::string("aiueo").find(group) != std::string::npos;
}

void expect_contiguous_to(const Timeline& timeline, double duration) {
  ASSERT_FALSE(timeline.segments.empty());
  EXPECT_EQ(timeline.segments.front().start, 0.0);
  EXPECT_NEAR(timeline.segments.back().end, duration, 1e-9);
  for (size_t i = 1; i < timeline.segments.size(); ++i) {
    EXPECT_EQ(timeline.segments[i].start, timeline.segments[i - 1].end);
    EXPECT_LT(timeline.segments[i].start, timeline.segments[i].end);
  }
}

TEST(PhoneRecognition, SilenceIsOnePauseAndTheMouthStaysAtRest) {
  Audio silence;
  silence.samples.assign(3 * kAlignSampleRate, 0.0f);
  const Timeline timeline = recognise_phones(silence);
  EXPECT_TRUE(timeline.recognised);
  expect_contiguous_to(timeline, 3.0);
  for (const PhoneSegment& s : timeline.segments) EXPECT_EQ(s.phone, kPause);
  const SynthesisResult result = synthesize(timeline, default_model());
  for (const auto& weights : result.weights.weights)
    for (double w : weights) EXPECT_EQ(w, 0.0);
}

TEST(PhoneRecognition, EmptyAudioIsAnError) { EXPECT_THROW(recognise_phones(Audio{}), Error); }

// On GRID s1's held-out sentences (the default model never saw them): where the forced alignment with the transcript
// has speech, vowels and p/b/m, the recognised phones have them too, mostly.
TEST(PhoneRecognition, FindsTheSpeechVowelsAndClosuresOfRealSentences) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/manifest.tsv");
  const std::filesystem::path grid = shared_data() / "grid";
  std::vector<GridUtteranceId> ids = grid_utterances(grid, GridSplit::ValidationSentences);
  ids.resize(std::min<size_t>(ids.size(), 12));
  Aligner aligner;
  size_t frames = 0, speech_agrees = 0, vowel_frames = 0, vowel_found = 0, bilabials = 0, bilabials_found = 0;
  for (const GridUtteranceId& id : ids) {
    const Audio audio = load_audio(grid / id.speaker / "audio" / (id.id + ".flac"));
    const Timeline aligned = aligner.align(audio, grid_transcript(id.transcript));
    const Timeline recognised = recognise_phones(audio);
    expect_contiguous_to(recognised, audio.duration());
    for (double t = 0.005; t < audio.duration(); t += 0.01) {
      const std::string truth = group_at(aligned, t), found = group_at(recognised, t);
      ++frames;
      speech_agrees += (truth == "sil") == (found == "sil");
      if (is_vowel_group(truth)) vowel_frames++, vowel_found += is_vowel_group(found);
    }
    for (size_t i = 0; i < aligned.segments.size(); ++i) {
      if (lip_group(aligned, i) != "bilabial") continue;
      ++bilabials;
      const double from = aligned.segments[i].start - 0.05, to = aligned.segments[i].end + 0.05;
      for (size_t j = 0; j < recognised.segments.size(); ++j)
        if (lip_group(recognised, j) == "bilabial" && recognised.segments[j].end > from && recognised.segments[j].start < to) {
          ++bilabials_found;
          break;
        }
    }
  }
  const double speech = double(speech_agrees) / frames, vowels = double(vowel_found) / vowel_frames,
               closures = double(bilabials_found) / bilabials;
  std::printf("speech/pause agree on %.3f of frames; aligned vowel frames recognised as vowels %.3f; p/b/m found %.3f (%zu)\n",
              speech, vowels, closures, bilabials);
  EXPECT_GE(speech, 0.88);    // measured 0.935 (12 sentences)
  EXPECT_GE(vowels, 0.70);    // 0.808
  EXPECT_GE(closures, 0.65);  // 0.792 of 24
}

TEST(PhoneRecognition, TelephoneRateAudioIsResampledAndRecognised) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/manifest.tsv");
  const std::filesystem::path grid = shared_data() / "grid";
  const GridUtteranceId id = grid_utterances(grid, GridSplit::ValidationSentences).front();
  const Audio wide = load_audio(grid / id.speaker / "audio" / (id.id + ".flac"));
  const Audio narrow = to_mono_resampled(wide.samples, 1, kAlignSampleRate, 8000);
  const Timeline timeline = recognise_phones(narrow);
  expect_contiguous_to(timeline, narrow.duration());
  EXPECT_TRUE(narrow_band(narrow));
  EXPECT_FALSE(narrow_band(wide));
  // Narrow band whatever rate it is stored at.
  EXPECT_TRUE(narrow_band(to_mono_resampled(narrow.samples, 1, 8000, 44100)));
  EXPECT_TRUE(
      std::any_of(timeline.segments.begin(), timeline.segments.end(), [](const PhoneSegment& s) { return s.phone != kPause; }));
}

}  // namespace
}  // namespace vocalip
