#include "stream/kept_closures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "align/aligner.h"
#include "audio/audio.h"
#include "model/default_model.h"
#include "phones/phone_set.h"
#include "stream/streaming_lip_sync.h"
#include "synth/blend_weights.h"
#include "synth/lip_regression.h"
#include "test_support.h"
#include "training/grid_corpus.h"

namespace vocalip {
namespace {

// The frames decided now are at 1.00 s (first = last, as at 100 fps).
TEST(KeptClosures, AClosureShapingTheFramesOutIsKeptOnceAndALateOneIsMovedAhead) {
  std::vector<double> kept;
  keep_closures(kept, {0.90, 1.02, 1.10}, 1.0, 1.0);  // over before the frame; begun at 0.99; beginning after it
  ASSERT_EQ(kept, std::vector<double>{1.02});
  // Found again a frame later, and a little later on: already kept, not doubled nor moved.
  keep_closures(kept, {1.04}, 1.01, 1.01);
  EXPECT_EQ(kept, std::vector<double>{1.02});
  // Found only when 10 ms of it are left: moved so that kLateClosureSeconds of it lie ahead.
  keep_closures(kept, {1.50}, 1.52, 1.52);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_DOUBLE_EQ(kept[1] + kRegressedClosureSeconds / 2, 1.52 + kLateClosureSeconds);
  // Several frames decided at once (30 fps): a closure beginning by the last of them is kept; kept stays in order.
  keep_closures(kept, {1.30, 2.0}, 1.25, 1.30);
  EXPECT_EQ(kept, (std::vector<double>{1.02, 1.30, kept[2]}));
}

// The kept closures become bilabials of a window's timeline, cut out of its phones and within it.
TEST(KeptClosures, KeptClosuresAreBilabialsOfTheWindow) {
  Timeline t;
  t.recognised = true;
  t.segments = {{0, 0.3, "sil", ""}, {0.3, 0.7, "AA", ""}, {0.7, 1.0, "sil", ""}};
  const Timeline out = with_closures(t, {-0.2, 0.5, 0.99, 1.2});
  const std::vector<PhoneSegment> expected = {{0, 0.3, "sil", ""},   {0.3, 0.47, "AA", ""},  {0.47, 0.53, "M", ""},
                                              {0.53, 0.7, "AA", ""}, {0.7, 0.96, "sil", ""}, {0.96, 1.0, "M", ""}};
  ASSERT_EQ(out.segments.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(out.segments[i].phone, expected[i].phone) << i;
    EXPECT_NEAR(out.segments[i].start, expected[i].start, 1e-9) << i;
    EXPECT_NEAR(out.segments[i].end, expected[i].end, 1e-9) << i;
  }
}

// The p/b/m of GRID s26's speech (their forced alignment with the transcript) at which the stream without a transcript
// shuts the rig's mouth: the height its weights show reaches 0.05 within 40 ms of the phone, as bench/synthesis_accuracy
// counts it (at 100 fps, read at the 25 fps of GRID's measured lips). s26 is the speaker whose closures the stream
// missed most when left out of the regression (the benchmark's fold); the embedded regression has learnt from s26 too,
// and shuts 15 of its 16 with the closures kept as without.
TEST(KeptClosures, WithoutTextTheStreamShutsTheMouthAtTheBilabialsOfSpeech) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/manifest.tsv");
  const auto grid = testing::shared_data() / "grid";
  Aligner aligner;
  int bilabials = 0, shut = 0;
  for (const GridUtteranceId& id : grid_utterances(grid, GridSplit::Training)) {
    if (id.speaker != "s26") continue;
    const Audio audio = load_audio(grid / id.speaker / "audio" / (id.id + ".flac"));
    const Timeline aligned = aligner.align(audio, grid_transcript(id.transcript));
    std::vector<std::int16_t> pcm = to_pcm16(audio.samples);
    StreamOptions options;
    options.synthesis.fps = 100;
    StreamingLipSync sync(default_model(), options);
    WeightTrack track{options.synthesis.fps, sync.targets(), std::vector<std::vector<double>>(sync.targets().size())};
    auto add = [&](const std::vector<StreamFrame>& frames) {
      for (const StreamFrame& f : frames)
        for (size_t n = 0; n < f.weights.size(); ++n) track.weights[n].push_back(f.weights[n]);
    };
    for (size_t i = 0; i < pcm.size(); i += 1600)
      add(sync.push(std::span(pcm).subspan(i, std::min<size_t>(1600, pcm.size() - i))));
    add(sync.finish());
    const LipTrajectory shown = reproduce_lips(track, vowel_blend_targets(default_model()));
    for (size_t i = 0; i < aligned.segments.size(); ++i) {
      if (lip_group(aligned, i) != "bilabial") continue;
      ++bilabials;
      double lowest = 1e9;
      for (double k = std::ceil((aligned.segments[i].start - 0.04) / 0.04); k * 0.04 <= aligned.segments[i].end + 0.04; ++k)
        lowest = std::min(lowest, shown.at(k * 0.04).height);
      shut += lowest <= 0.05;
    }
  }
  std::printf("shut at %d of %d p/b/m\n", shut, bilabials);
  ASSERT_GT(bilabials, 10);
  EXPECT_GE(shut, 0.9 * bilabials);
}

}  // namespace
}  // namespace vocalip
