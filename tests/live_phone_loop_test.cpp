// Live phone posteriors and the live phone loop over them (align/live_phone_posteriors.h, align/live_phone_loop.h),
// and the live lip regression's reach (synth/lip_regression.h, training/lip_regression_training.h).
#include "align/live_phone_loop.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "align/live_phone_posteriors.h"
#include "align/phone_loop.h"
#include "audio/audio.h"
#include "synth/lip_regression.h"
#include "test_support.h"
#include "training/grid_corpus.h"
#include "training/lip_regression_training.h"

namespace vocalip {
namespace {

Audio grid_held_out(size_t which) {
  const auto grid = testing::shared_data() / "grid";
  const GridUtteranceId id = grid_utterances(grid, GridSplit::ValidationSentences).at(which);
  return load_audio(grid / id.speaker / "audio" / (id.id + ".flac"));
}

Audio example() { return load_audio(std::filesystem::path(VOCALIP_BUILD_DIR) / "examples/hello.wav"); }

TEST(LivePhonePosteriors, DoNotDependOnThePiecesAndAreWhatScoreGives) {
  const std::vector<std::int16_t> pcm = to_pcm16(example().samples);
  LivePhonePosteriors whole;
  const FramePosteriors scored = whole.score(example());
  ASSERT_GT(scored.frames(), 50u);
  for (size_t piece : {size_t(1), size_t(160), size_t(333), pcm.size()}) {
    LivePhonePosteriors live;
    for (size_t i = 0; i < pcm.size(); i += piece) live.push(std::span(pcm).subspan(i, std::min(piece, pcm.size() - i)));
    live.finish();
    const FramePosteriors p = live.since(0);
    ASSERT_EQ(p.values, scored.values) << piece;
    EXPECT_EQ(p.first_frame_time, scored.first_frame_time);
  }
  for (size_t f = 0; f < scored.frames(); ++f) {
    double sum = 0;
    for (size_t c = 0; c < scored.classes.size(); ++c) sum += scored.frame(f)[c];
    ASSERT_NEAR(sum, 1, 1e-4);
  }
}

// The newest frame scored lies kLivePosteriorLagSeconds or more behind the audio fed, and no more than a frame
// further: the lag the live regression's taps are worked out from.
TEST(LivePhonePosteriors, LagTheAudioByTheFrontEndsDelay) {
  const std::vector<std::int16_t> pcm = to_pcm16(example().samples);
  LivePhonePosteriors live;
  size_t fed = 0;
  double least = INFINITY, most = 0;
  for (size_t piece = 1; fed + 1000 < pcm.size(); piece = piece * 7 % 401 + 1) {
    live.push(std::span(pcm).subspan(fed, piece));
    fed += piece;
    if (live.frames() == 0) continue;
    const double newest = live.first_frame_time() + double(live.frames() - 1) * 0.01;
    const double lag = double(fed) / kAlignSampleRate - newest;
    least = std::min(least, lag), most = std::max(most, lag);
  }
  EXPECT_GE(least, kLivePosteriorLagSeconds - 1e-9);
  EXPECT_LT(least, kLivePosteriorLagSeconds + 0.001);
  EXPECT_LT(most, kLivePosteriorLagSeconds + 0.01 + 1e-9);
}

// A frame at t is decided with the audio to t + 0.15 s fed in whole 10 ms blocks: the live regression's taps (the
// embedded table's) then read only posteriors that exist, for the lip samples either side of t, at 25, 30 and 60 fps.
TEST(LiveLipRegression, ReachesAheadNoFurtherThanAStreamsPosteriorsAtTheDecision) {
  const LipRegression& regression = default_live_lip_regression();
  ASSERT_FALSE(regression.classes.empty());
  const int ahead = *std::max_element(regression.taps.begin(), regression.taps.end()) + regression.tap_frames / 2;
  EXPECT_EQ(ahead, kLiveRegressionAheadFrames + kRegressionStepFrames / 2);
  const std::vector<std::int16_t> pcm = to_pcm16(example().samples);
  for (double fps : {25.0, 30.0, 60.0}) {
    LivePhonePosteriors live;
    size_t fed = 0;
    for (size_t k = 0;; ++k) {
      const double t = double(k) / fps;
      const size_t decision = size_t(std::ceil((t + 0.15) * kAlignSampleRate - 1e-6)) / 160 * 160;
      if (decision > pcm.size()) break;
      live.push(std::span(pcm).subspan(fed, decision - fed));
      fed = decision;
      // The later of the 100 Hz lip samples t lies between, on any window's grid: at most t + 10 ms.
      const long frame = std::lround((t + 0.01 - live.first_frame_time()) / 0.01);
      ASSERT_LE(frame + ahead, long(live.frames()) - 1) << "fps " << fps << " frame " << k;
    }
  }
}

// Without commits before the end, the live loop's phones are the offline loop's over the same posteriors.
TEST(LivePhoneLoop, IsTheOfflineLoopWhenNothingIsCommittedEarly) {
  const Audio audio = example();
  const std::vector<std::int16_t> pcm = to_pcm16(audio.samples);
  LivePhoneLoop loop;
  for (size_t i = 0; i < pcm.size(); i += 1600) loop.push(std::span(pcm).subspan(i, std::min<size_t>(1600, pcm.size() - i)));
  loop.finish();
  const StreamPhones live = loop.phones(0);
  LivePhonePosteriors scorer;
  const Timeline offline = phone_loop_timeline(scorer.score(audio), audio.duration());
  ASSERT_EQ(live.segments.size(), offline.segments.size());
  for (size_t i = 0; i < live.segments.size(); ++i) {
    EXPECT_EQ(live.segments[i].phone, offline.segments[i].phone) << i;
    EXPECT_NEAR(live.segments[i].start, offline.segments[i].start, 1e-9) << i;
  }
}

// Committed with a fixed lag as a stream does: contiguous phones that never change once committed, none shorter than
// the loop allows, close to the offline loop's (speech where it has speech).
TEST(LivePhoneLoop, CommitsAtAFixedLagAndNeverChangesWhatItCommitted) {
  VOCALIP_REQUIRE_SHARED_DATA("grid");
  const Audio audio = grid_held_out(3);
  const std::vector<std::int16_t> pcm = to_pcm16(audio.samples);
  auto run = [&](size_t piece, std::vector<PhoneSegment>* first_commits) {  // first_commits: those to 1 s
    LivePhoneLoop loop;
    for (size_t i = 0; i < pcm.size(); i += piece) {
      loop.push(std::span(pcm).subspan(i, std::min(piece, pcm.size() - i)));
      loop.commit(loop.scored_until() - 0.1);
      if (first_commits && first_commits->empty() && loop.phones(0).committed_until > 1) {
        const StreamPhones p = loop.phones(0);
        for (const PhoneSegment& s : p.segments)
          if (s.end <= p.committed_until) first_commits->push_back(s);
      }
    }
    loop.finish();
    return loop.phones(0);
  };
  std::vector<PhoneSegment> early;
  const StreamPhones phones = run(160, &early);
  ASSERT_FALSE(early.empty());
  for (size_t i = 0; i < early.size(); ++i) {
    EXPECT_EQ(phones.segments[i].phone, early[i].phone);
    EXPECT_EQ(phones.segments[i].start, early[i].start);
    EXPECT_EQ(phones.segments[i].end, early[i].end);
  }
  for (size_t i = 1; i < phones.segments.size(); ++i) {
    EXPECT_EQ(phones.segments[i].start, phones.segments[i - 1].end);
    EXPECT_NE(phones.segments[i].phone, phones.segments[i - 1].phone);
  }
  // One path of the loop, committed pieces and all: every phone at least its least length (no fragment where a
  // later best path disagreed with a commit).
  for (const PhoneSegment& s : phones.segments)
    EXPECT_GE(s.end - s.start, kPhoneLoopMinimumFrames * 0.01 - 1e-9) << s.phone << " at " << s.start;
  LivePhonePosteriors scorer;
  const Timeline offline = phone_loop_timeline(scorer.score(audio), audio.duration());
  auto speech_at = [](const std::vector<PhoneSegment>& segments, double t) {
    for (const PhoneSegment& s : segments)
      if (t >= s.start && t < s.end) return s.phone != kPause;
    return false;
  };
  int agree = 0, frames = 0;
  for (double t = 0; t < audio.duration(); t += 0.01, ++frames)
    agree += speech_at(phones.segments, t) == speech_at(offline.segments, t);
  EXPECT_GT(double(agree) / frames, 0.9);
}

}  // namespace
}  // namespace vocalip
