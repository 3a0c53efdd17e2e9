// Lips from the voice alone by regression on frame-level phone posteriors (align/phone_posteriors.h,
// synth/lip_regression.h, training/lip_regression_training.h, data/recognition/en_lip_regression.tsv).
#include "synth/lip_regression.h"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <sstream>

#include "align/aligner.h"
#include "align/phone_loop.h"
#include "align/phone_posteriors.h"
#include "audio/audio.h"
#include "core/embedded_data.h"
#include "core/error.h"
#include "model/default_model.h"
#include "phones/phone_set.h"
#include "synth/synthesize.h"
#include "test_support.h"
#include "text/english.h"
#include "training/grid_corpus.h"
#include "training/lip_regression_training.h"

namespace vocalip {
namespace {

using testing::error_of;

FramePosteriors two_class_posteriors(const std::vector<float>& first_class) {
  FramePosteriors p;
  p.classes = {"A", "B"};
  for (float v : first_class) p.values.push_back(v), p.values.push_back(1 - v);
  return p;
}

TEST(PhonePosteriors, AreADistributionOverTheModelsPhonesOnEveryFrame) {
  const Audio audio = load_audio(std::filesystem::path(VOCALIP_BUILD_DIR) / "examples/hello.wav");
  const FramePosteriors p = PhonePosteriorScorer().score(audio);
  ASSERT_GT(p.classes.size(), 39u);  // the 39 ARPAbet phones, silence and the noise models
  EXPECT_NEAR(double(p.frames()), audio.duration() / 0.01, 3);
  for (size_t f = 0; f < p.frames(); ++f) {
    double sum = 0;
    for (size_t c = 0; c < p.classes.size(); ++c) sum += p.frame(f)[c];
    ASSERT_NEAR(sum, 1, 1e-4) << "frame " << f;
  }
}

TEST(LipRegression, FeaturesAreTapMeansWithTheEdgesRepeated) {
  LipRegression layout = lip_regression_layout({"B", "A"}, 2, 2);  // taps -2, 0, 2, each the mean of 2 frames
  ASSERT_EQ(layout.taps, (std::vector<int>{-2, 0, 2}));
  const FramePosteriors p = two_class_posteriors({1, 0, 0, 0.5f, 1});
  const std::vector<double> x = regression_features(p, layout);
  ASSERT_EQ(x.size(), 5 * layout.features());
  // Frame 2: tap -2 covers frames -1 and 0 (frame 0 repeated), tap 0 frames 1, 2, tap 2 frames 3, 4; class B first.
  const double* f2 = &x[2 * layout.features()];
  EXPECT_DOUBLE_EQ(f2[0], 1);
  const std::vector<double> taps(f2 + 1, f2 + 7);  // B, A over frames 0, 0; over 1, 2; over 3, 4
  EXPECT_EQ(taps, (std::vector<double>{0, 1, 1, 0, 0.25, 0.75}));
  layout.classes = {"A", "C"};
  EXPECT_NE(error_of([&] { regression_features(p, layout); }).find("no class 'C'"), std::string::npos);
}

TEST(LipRegression, LearntCoefficientsReproduceALinearRule) {
  // Height = 0.8 x P(A) one tap later (the lips lead the sound), width = 0.2: learnt from frames of that rule.
  const LipRegression layout = lip_regression_layout({"A", "B"}, 1, 1);
  std::vector<float> a;
  for (int f = 0; f < 400; ++f) a.push_back(float(0.5 + 0.5 * std::sin(f * 0.37) * std::cos(f * 0.05)));
  const FramePosteriors p = two_class_posteriors(a);
  TrainingUtterance u;
  u.timeline.segments = {{0, 4.1, "AA", ""}};
  for (int f = 1; f + 1 < 400; ++f)
    u.lips.frames.push_back({p.first_frame_time + f * 0.01, 0.2, 0.8 * a[size_t(f + 1)], 0, 1, true, false});
  u.lips.frames.push_back({2.0, 5, 5, 0, 1, false, false});  // not tracked: no target
  LipRegressionSums sums(layout);
  sums.add(u, SpeakerModel{}, p);
  EXPECT_EQ(sums.frames(), 398);
  const LipRegression r = sums.solve(1e-9);
  const LipTrajectory lips = regress_lips(p, r, 3.0).lips;
  for (int f = 10; f < 290; f += 37) {
    EXPECT_NEAR(lips.at(f * 0.01 + p.first_frame_time).height, 0.8 * a[size_t(f + 1)], 1e-3) << f;
    EXPECT_NEAR(lips.at(f * 0.01 + p.first_frame_time).width, 0.2, 1e-3) << f;
  }
  EXPECT_THROW(LipRegressionSums(layout).solve(1e-3), Error);
}

TEST(LipRegression, TheFileFormatRoundTripsAndDamagedFilesAreOneLineErrors) {
  const auto text = embedded_file("recognition/en_lip_regression.tsv");
  ASSERT_TRUE(text);
  const LipRegression r = parse_lip_regression(*text, "en_lip_regression.tsv");
  EXPECT_EQ(r, default_lip_regression());
  EXPECT_EQ(r.classes, PhonePosteriorScorer().score(Audio{{0.0f}, kAlignSampleRate}).classes);
  const std::string comment(text->substr(0, text->find("\nclasses") + 1));
  EXPECT_EQ(lip_regression_tsv(r, ""), text->substr(comment.size()));
  const std::string good =
      "classes\tA\tB\ntaps\t-1\t1\ntap_frames\t1\nwidth\t0\t1\t2\t3\t4\nheight\t1\t0\t0\t0\t0\nclosed\t0\t0\t0\t0\t1\n";
  EXPECT_EQ(parse_lip_regression(good, "x").coefficients[0], (std::vector<double>{0, 1, 2, 3, 4}));
  auto damaged = [&](const std::string& from, const std::string& to) {
    std::string bad = good;
    bad.replace(bad.find(from), from.size(), to);
    const std::string message = error_of([&] { parse_lip_regression(bad, "x.tsv"); });
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    return message;
  };
  EXPECT_EQ(damaged("\t4\nheight", "\nheight"),
            "x.tsv line 6: width, height and closed need 5 coefficients each (1 + taps x classes)");
  EXPECT_EQ(damaged("\t3\t4", "\t3\tfour"), "x.tsv line 4: 'four' is not a number");
  EXPECT_EQ(damaged("height", "heigth"),
            "x.tsv line 5: unknown row 'heigth' (expected classes, taps, tap_frames, width, height, closed)");
  EXPECT_EQ(damaged("tap_frames\t1", "tap_frames\t0.5"),
            "x.tsv line 3: tap_frames must be whole numbers of frames, at most 1000");
  EXPECT_EQ(damaged("classes\tA\tB\n", ""), "x.tsv: no 'classes' row");
  EXPECT_EQ(damaged("\tB\n", "\tA\n"), "x.tsv line 1: classes must be named, each once");
}

TEST(LipRegression, ClearPeaksOfClosedBecomeBilabialsWhereTheTimelineHasNone) {
  Timeline t;
  t.recognised = true;
  t.segments = {{0, 0.3, "sil", ""}, {0.3, 0.7, "AA", ""}, {0.7, 0.8, "M", ""}, {0.8, 1.2, "IY", ""}, {1.2, 1.5, "sil", ""}};
  RegressedLips r;
  r.lips = {0, 100, std::vector<LipSample>(151)};
  r.closed.assign(151, 0.0);
  auto bump = [&](int centre, double height) {
    for (int i = centre - 4; i <= centre + 4; ++i) r.closed[size_t(i)] = height * (1 - std::abs(i - centre) / 5.0);
  };
  bump(50, 0.9);   // in the vowel: a closure the recogniser missed
  bump(77, 0.9);   // on the recognised M: already one
  bump(100, 0.2);  // too faint
  const Timeline out = with_closures(t, regressed_closures(t, r, 0.3));
  const std::vector<PhoneSegment> expected = {{0, 0.3, "sil", ""},   {0.3, 0.47, "AA", ""}, {0.47, 0.53, "M", ""},
                                              {0.53, 0.7, "AA", ""}, {0.7, 0.8, "M", ""},   {0.8, 1.2, "IY", ""},
                                              {1.2, 1.5, "sil", ""}};
  ASSERT_EQ(out.segments.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(out.segments[i].phone, expected[i].phone) << i;
    EXPECT_NEAR(out.segments[i].start, expected[i].start, 1e-9) << i;
    EXPECT_NEAR(out.segments[i].end, expected[i].end, 1e-9) << i;
  }
  EXPECT_EQ(with_closures(t, regressed_closures(t, r, 2)).segments, t.segments);
}

// With the regressed height weighed in, a peak of "closed" where the regressed lips are open is no closure, and an
// equal one where they are near shut still is.
TEST(LipRegression, ClosuresWhereTheRegressedLipsAreOpenNeedMoreEvidence) {
  Timeline t;
  t.recognised = true;
  t.segments = {{0, 0.3, "sil", ""}, {0.3, 0.7, "AA", ""}, {0.7, 1.2, "IY", ""}, {1.2, 1.5, "sil", ""}};
  RegressedLips r;
  r.lips = {0, 100, std::vector<LipSample>(151)};
  r.closed.assign(151, 0.0);
  for (int centre : {50, 100})
    for (int i = centre - 4; i <= centre + 4; ++i) r.closed[size_t(i)] = 0.5 * (1 - std::abs(i - centre) / 5.0);
  for (int i = 30; i < 70; ++i) r.lips.samples[size_t(i)].height = 0.8;    // open around the first peak
  for (int i = 70; i < 120; ++i) r.lips.samples[size_t(i)].height = 0.05;  // near shut around the second
  auto closures = [&](double height_weight) {
    std::vector<double> at;
    for (const PhoneSegment& s : with_closures(t, regressed_closures(t, r, 0.3, height_weight)).segments)
      if (s.phone == "M") at.push_back((s.start + s.end) / 2);
    return at;
  };
  EXPECT_EQ(closures(0).size(), 2u);
  const std::vector<double> weighed = closures(0.5);
  ASSERT_EQ(weighed.size(), 1u);
  EXPECT_NEAR(weighed[0], 1.0, 1e-9);
}

// A closure across a phone boundary cuts both phones; one too near the last added is dropped; one at the end is cut
// at the end of the timeline.
TEST(LipRegression, RegressedClosuresAcrossBoundariesAndAtTheEnd) {
  Timeline t;
  t.recognised = true;
  t.segments = {{0, 0.3, "sil", ""}, {0.3, 0.7, "AA", ""}, {0.7, 1.0, "sil", ""}};
  RegressedLips r;
  r.lips = {0, 100, std::vector<LipSample>(104)};
  r.closed.assign(104, 0.0);
  for (int centre : {29, 37, 60, 99})
    for (int i = centre - 3; i <= centre + 3; ++i) r.closed[size_t(i)] = 0.9 * (1 - std::abs(i - centre) / 4.0);
  const std::vector<PhoneSegment> expected = {{0, 0.26, "sil", ""},  {0.26, 0.32, "M", ""}, {0.32, 0.57, "AA", ""},
                                              {0.57, 0.63, "M", ""}, {0.63, 0.7, "AA", ""}, {0.7, 0.96, "sil", ""},
                                              {0.96, 1.0, "M", ""}};
  const Timeline out = with_closures(t, regressed_closures(t, r, 0.3));
  ASSERT_EQ(out.segments.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(out.segments[i].phone, expected[i].phone) << i;
    EXPECT_NEAR(out.segments[i].start, expected[i].start, 1e-9) << i;
    EXPECT_NEAR(out.segments[i].end, expected[i].end, 1e-9) << i;
  }
}

// On real speech the embedded regression opens the mouth for the vowels and keeps it near rest in the silence
// before the first word (GRID's own word timings say where).
TEST(LipRegression, OnRealSpeechTheLipsOpenInTheVowelsAndRestInSilence) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/manifest.tsv");
  const auto grid = testing::shared_data() / "grid";
  PhonePosteriorScorer scorer;
  int checked = 0;
  for (const GridUtteranceId& id : grid_utterances(grid, GridSplit::ValidationSentences)) {
    if (++checked > 6) break;
    const Audio audio = load_audio(grid / id.speaker / "audio" / (id.id + ".flac"));
    const LipTrajectory lips = regress_lips(scorer.score(audio), default_lip_regression(), audio.duration()).lips;
    const std::vector<TimedWord> words = read_grid_alignment(grid, id);
    double silence = 0, vowels = 0;
    int silence_n = 0, vowels_n = 0;
    for (const TimedWord& w : words) {
      if (w.phones.empty() && w.start < 0.1) {
        for (double t = w.start + 0.05; t < w.end - 0.15; t += 0.01) silence += lips.at(t).height, ++silence_n;
        continue;
      }
      // The middle of each word: most of GRID's words are one syllable, their vowel in the middle.
      if (!w.phones.empty()) vowels += lips.at((w.start + w.end) / 2).height, ++vowels_n;
    }
    ASSERT_GT(silence_n, 5) << id.id;
    ASSERT_GT(vowels_n, 4) << id.id;
    // (On these six: silence -0.05 .. 0.18, the words' middles 0.43 .. 0.69; 1 is a wide-open vowel.)
    EXPECT_LT(silence / silence_n, 0.25) << id.id;
    EXPECT_GT(vowels / vowels_n, silence / silence_n + 0.25) << id.id;
  }
}

// Learning from the same utterances gives the same bytes (what makes scripts/train_lip_regression.sh --check possible;
// that is the full relearn, some minutes), and the same coefficients from sums added in parts (the bench's folds).
TEST(LipRegression, LearningIsDeterministic) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/manifest.tsv");
  const auto grid = testing::shared_data() / "grid";
  PhonePosteriorScorer scorer;
  Aligner aligner;
  std::vector<std::pair<TrainingUtterance, FramePosteriors>> data;
  const auto ids = grid_utterances(grid, GridSplit::Training);
  for (size_t i = 0; i < ids.size(); i += 97) {
    TrainingUtterance u = load_grid_utterance(grid, ids[i], &aligner);
    FramePosteriors p = scorer.score(load_audio(grid / u.speaker / "audio" / (u.id + ".flac")));
    data.emplace_back(std::move(u), std::move(p));
  }
  const SpeakerModel& speaker = default_model().speakers.front();
  const LipRegression layout = lip_regression_layout(data.front().second.classes);
  LipRegressionSums forward(layout), first(layout), second(layout);
  for (size_t i = 0; i < data.size(); ++i) {
    forward.add(data[i].first, speaker, data[i].second);
    (i % 2 ? second : first).add(data[i].first, speaker, data[i].second);
  }
  second += first;
  const LipRegression once = forward.solve(kRegressionRidge), split = second.solve(kRegressionRidge);
  EXPECT_EQ(lip_regression_tsv(once, ""), lip_regression_tsv(forward.solve(kRegressionRidge), ""));
  for (int k = 0; k < 2; ++k)
    for (size_t j = 0; j < once.features(); ++j)
      ASSERT_NEAR(once.coefficients[size_t(k)][j], split.coefficients[size_t(k)][j], 1e-6) << k << " " << j;
}

}  // namespace
}  // namespace vocalip

namespace vocalip {
namespace {

// Without a transcript, `animate` fits the weights on the phones of a loop over the posteriors (align/phone_loop.h):
// noise and room tone are one pause (the mouth at rest), real speech has its vowels where the alignment has them.
TEST(PhoneLoop, NoiseIsOnePause) {
  testing::TempDir dir;
  for (const char* volume : {"0.002", "0.3"}) {
    const std::filesystem::path noise = dir / (std::string("noise") + volume + ".wav");
    ASSERT_EQ(std::system(("sox -R -n -r 16000 -c 1 '" + noise.string() + "' synth 2 whitenoise vol " + volume).c_str()), 0);
    const Audio audio = load_audio(noise);
    const Timeline t = phone_loop_timeline(PhonePosteriorScorer().score(audio), audio.duration());
    ASSERT_EQ(t.segments.size(), 1u) << volume;
    EXPECT_EQ(t.segments[0].phone, kPause);
    EXPECT_EQ(t.segments[0].end, audio.duration());
    EXPECT_TRUE(t.recognised);
  }
}

TEST(PhoneLoop, OnRealSpeechTheVowelsAreWhereTheAlignmentHasThem) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/manifest.tsv");
  const auto grid = testing::shared_data() / "grid";
  const PhoneSet& english = phone_set(Language::English);
  auto is_vowel = [&](const Timeline& t, double time) {
    for (const PhoneSegment& s : t.segments)
      if (time >= s.start && time < s.end) {
        const PhoneInfo* p = english.find(s.phone);
        return p && p->kind == PhoneKind::Vowel;
      }
    return false;
  };
  PhonePosteriorScorer scorer;
  Aligner aligner;
  int vowel_frames = 0, found = 0, other_frames = 0, false_vowels = 0, checked = 0;
  for (const GridUtteranceId& id : grid_utterances(grid, GridSplit::ValidationSentences)) {
    if (++checked > 12) break;
    const TrainingUtterance u = load_grid_utterance(grid, id, &aligner);
    const Audio audio = load_audio(grid / id.speaker / "audio" / (id.id + ".flac"));
    const Timeline loop = phone_loop_timeline(scorer.score(audio), audio.duration());
    EXPECT_EQ(loop.segments.front().start, 0);
    EXPECT_EQ(loop.segments.back().end, audio.duration());
    for (double t = 0.005; t < audio.duration(); t += 0.01) {
      const bool aligned = is_vowel(u.timeline, t), recognised = is_vowel(loop, t);
      if (aligned)
        ++vowel_frames, found += recognised;
      else
        ++other_frames, false_vowels += recognised;
    }
  }
  // On these 12: 77.5 % of the aligned vowel frames are vowels, 5.5 % of the others (PocketSphinx's: 81.8 % found).
  EXPECT_GT(double(found) / vowel_frames, 0.7);
  EXPECT_LT(double(false_vowels) / other_frames, 0.15);
}

// With a transcript, the regressed lips mixed into the units' (SynthesisOptions::transcript_regression_weight) follow
// measured lips of speech unlike GRID's more closely than the units alone: MOCHA-TIMIT fsew0_001, a British woman's
// "This was easy for us." with EMA-measured lip aperture (r on the speech frames: units alone 0.69, mixed 0.76; with
// 16 instances a key and r coronal, 0.24 and 0.53; bench/mocha_lips.py, and bench/synthesis_accuracy --voice-only per
// held-out GRID speaker). A Japanese timeline ignores the posteriors.
TEST(LipRegression, WithATranscriptTheVoicesShareBringsTheLipsCloserToMeasuredOnes) {
  VOCALIP_REQUIRE_SHARED_DATA("mocha-timit-fsew0_001/fsew0_001_lips_DERIVED.csv");
  const auto mocha = testing::shared_data() / "mocha-timit-fsew0_001";
  const Audio audio = load_audio(mocha / "fsew0_001.wav");
  const Timeline timeline = Aligner().align(audio, EnglishFrontEnd().read("This was easy for us."));
  const FramePosteriors posteriors = PhonePosteriorScorer().score(audio);
  SynthesisOptions alone;
  alone.transcript_regression_weight = 0;
  alone.posteriors = &posteriors;
  SynthesisOptions with = alone;
  with.transcript_regression_weight = kTranscriptRegressionWeight;
  const LipTrajectory units = synthesize(timeline, default_model(), alone).motion.trajectory,
                      mixed = synthesize(timeline, default_model(), with).motion.trajectory;
  std::vector<double> measured, from_units, from_mixed;
  std::istringstream csv(testing::read_file(mocha / "fsew0_001_lips_DERIVED.csv"));
  for (std::string line; std::getline(csv, line);) {
    if (line.empty() || !std::isdigit(static_cast<unsigned char>(line[0]))) continue;  // the comment and the header
    std::vector<double> fields;
    std::istringstream row(line);
    for (std::string field; std::getline(row, field, ',');) fields.push_back(std::stod(field));
    ASSERT_EQ(fields.size(), 8u) << line;
    const double t = fields[0];
    if (t < 0.25 || t > 1.77) continue;  // the labels' speech (fsew0_001.lab)
    measured.push_back(fields[7]);       // aperture_mm
    from_units.push_back(units.at(t).height);
    from_mixed.push_back(mixed.at(t).height);
  }
  ASSERT_GT(measured.size(), 500u);
  const double r_units = testing::correlation(measured, from_units), r_mixed = testing::correlation(measured, from_mixed);
  EXPECT_GT(r_mixed, r_units + 0.03) << r_units << " " << r_mixed;

  Timeline japanese;
  japanese.language = Language::Japanese;
  japanese.segments = {{0, 0.2, "sil", ""}, {0.2, 0.5, "a", ""}, {0.5, 0.7, "sil", ""}};
  SynthesisOptions with_posteriors;
  with_posteriors.posteriors = &posteriors;
  EXPECT_EQ(synthesize(japanese, default_model(), with_posteriors).weights.weights,
            synthesize(japanese, default_model()).weights.weights);
}

}  // namespace
}  // namespace vocalip
