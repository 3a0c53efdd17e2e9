// Synthesis of recognised timelines (synth/expected_lip_motion.h): the lips expected under the recogniser's
// confusions (synth/phone_confusion.h, data/recognition/en_confusion.tsv and ja_confusion.tsv).
#include "synth/expected_lip_motion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "align/aligner.h"
#include "align/japanese_phone_classes.h"
#include "align/voice_only_phones.h"
#include "audio/audio.h"
#include "core/error.h"
#include "model/default_model.h"
#include "phones/phone_set.h"
#include "synth/synthesize.h"
#include "test_support.h"
#include "training/grid_corpus.h"
#include "training/phone_confusion_counts.h"

namespace vocalip {
namespace {

Timeline recognised_timeline_of(const std::vector<std::tuple<double, double, std::string>>& phones) {
  Timeline t;
  t.recognised = true;
  for (const auto& [start, end, phone] : phones) t.segments.push_back({start, end, phone, ""});
  return t;
}

// "sil B IH N AA M sil": a bilabial, two vowels.
Timeline short_line() {
  return recognised_timeline_of({{0, 0.3, "sil"},
                                 {0.3, 0.38, "B"},
                                 {0.38, 0.5, "IH"},
                                 {0.5, 0.58, "N"},
                                 {0.58, 0.8, "AA"},
                                 {0.8, 0.88, "M"},
                                 {0.88, 1.3, "sil"}});
}

double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (size_t i = 0; i < x.size(); ++i) mx += x[i] / x.size(), my += y[i] / y.size();
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t i = 0; i < x.size(); ++i)
    sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx), syy += (y[i] - my) * (y[i] - my);
  return sxy / std::sqrt(sxx * syy);
}

TEST(PhoneConfusion, CountsBecomeProbabilitiesOfEachRecognisedPhone) {
  const PhoneConfusion c = parse_phone_confusion("# comment\nAA\tAA\t3\nAA\tAO\t1\nB\tB\t2\n", "test");
  ASSERT_EQ(c.given.size(), 2u);
  ASSERT_EQ(c.given.at("AA").size(), 2u);
  EXPECT_EQ(c.given.at("AA")[0].phone, "AA");
  EXPECT_DOUBLE_EQ(c.given.at("AA")[0].probability, 0.75);
  EXPECT_DOUBLE_EQ(c.given.at("AA")[1].probability, 0.25);
  EXPECT_DOUBLE_EQ(c.given.at("B")[0].probability, 1.0);
}

TEST(PhoneConfusion, MalformedRowsAreErrorsNamingTheLine) {
  for (const char* bad : {"AA\tAA\n", "AA\tAA\tmany\n", "AA\tAA\t0\n", "AA\tAA\t-2\n", "AA\tAA\t1\nAA\tAA\t2\n", "\tAA\t1\n"}) {
    try {
      parse_phone_confusion(bad, "table.tsv");
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("table.tsv line "), std::string::npos) << e.what();
    }
  }
}

TEST(PhoneConfusion, CountingTakesTheAlignedPhoneAtEachRecognisedSegmentsMiddle) {
  Timeline aligned = recognised_timeline_of({{0, 0.3, "sil"}, {0.3, 0.4, "B"}, {0.4, 0.6, "IY"}, {0.6, 0.9, "sil"}});
  aligned.recognised = false;
  const Timeline recognised =
      recognised_timeline_of({{0, 0.32, "sil"}, {0.32, 0.36, "M"}, {0.36, 0.5, "EY"}, {0.5, 0.62, "IH"}, {0.62, 1.0, "sil"}});
  PhoneConfusionCounts counts;
  count_phone_confusion(recognised, aligned, counts);
  count_phone_confusion(recognised, aligned, counts);
  EXPECT_EQ(counts["M"]["B"], 2);
  EXPECT_EQ(counts["EY"]["IY"], 2);
  EXPECT_EQ(counts["IH"]["IY"], 2);
  EXPECT_EQ(counts["sil"]["sil"], 4);  // the last one's middle is past the alignment's end: its last phone
  EXPECT_EQ(
      parse_phone_confusion(phone_confusion_tsv(counts, "two lines\nof comment"), "round trip").given.at("M")[0].probability,
      1.0);
}

TEST(PhoneConfusion, TheEmbeddedTableCoversTheRecognisersPhonesWithEnglishPhones) {
  const PhoneConfusion& c = default_phone_confusion();
  const PhoneSet& english = phone_set(Language::English);
  for (const char* phone : {"AA", "IY", "UW", "EH", "OW", "B", "M", "P", "S", "T", kPause})
    EXPECT_TRUE(c.given.count(phone)) << phone;
  for (const auto& [recognised, outcomes] : c.given) {
    EXPECT_NE(english.find(recognised), nullptr) << recognised;
    double sum = 0;
    for (const PhoneConfusion::Outcome& o : outcomes) {
      EXPECT_NE(english.find(o.phone), nullptr) << recognised << " -> " << o.phone;
      sum += o.probability;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12) << recognised;
  }
  // A recognised p/b/m is often no bilabial at all; a recognised silence is mostly silence.
  double bilabial = 0, silence = 0;
  for (const PhoneConfusion::Outcome& o : c.given.at("M"))
    bilabial += english.at(o.phone).group == "bilabial" ? o.probability : 0;
  for (const PhoneConfusion::Outcome& o : c.given.at(kPause)) silence += o.phone == kPause ? o.probability : 0;
  EXPECT_LT(bilabial, 0.9);
  EXPECT_GT(silence, 0.7);
}

TEST(PhoneConfusion, TheEmbeddedJapaneseTableCoversTheDecodersPhonesWithJapanesePhones) {
  const PhoneConfusion& c = default_phone_confusion(Language::Japanese);
  const PhoneSet& japanese = phone_set(Language::Japanese);
  for (const std::string& phone : default_japanese_phone_classes().phones) EXPECT_TRUE(c.given.count(phone)) << phone;
  for (const auto& [recognised, outcomes] : c.given) {
    EXPECT_TRUE(recognised == kPause || japanese.find(recognised)) << recognised;
    double sum = 0;
    for (const PhoneConfusion::Outcome& o : outcomes) {
      EXPECT_TRUE(o.phone == kPause || japanese.find(o.phone)) << recognised << " -> " << o.phone;
      sum += o.probability;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12) << recognised;
  }
  // Each recognised vowel is most often that vowel, but not always.
  for (const char* vowel : {"a", "i", "u", "e", "o"}) {
    double same = 0, most = 0;
    for (const PhoneConfusion::Outcome& o : c.given.at(vowel)) {
      if (o.phone == vowel) same = o.probability;
      most = std::max(most, o.probability);
    }
    EXPECT_EQ(same, most) << vowel;
    EXPECT_LT(same, 0.95) << vowel;
  }
}

TEST(ExpectedLipMotion, DrawsReplacePhonesByTheirRowAndMergeEqualNeighbours) {
  // Outcomes in phone-name order: IH is AA below 0.25, IH above.
  const PhoneConfusion c = parse_phone_confusion("IH\tIH\t3\nIH\tAA\t1\nN\tAA\t1\n", "test");
  const Timeline t = short_line();
  // Per segment: sil B IH N AA M sil.
  const Timeline kept = draw_spoken_phones(t, c, {0.5, 0.5, 0.9, 0.0, 0.5, 0.5, 0.5});
  ASSERT_EQ(kept.segments.size(), 6u);  // N became AA and merged with the AA after it
  EXPECT_EQ(kept.segments[2].phone, "IH");
  EXPECT_EQ(kept.segments[3].phone, "AA");
  EXPECT_DOUBLE_EQ(kept.segments[3].start, 0.5);
  EXPECT_DOUBLE_EQ(kept.segments[3].end, 0.8);
  const Timeline swapped = draw_spoken_phones(t, c, {0.5, 0.5, 0.1, 0.0, 0.5, 0.5, 0.5});
  ASSERT_EQ(swapped.segments.size(), 5u);  // IH became AA too: B AA M
  EXPECT_EQ(swapped.segments[1].phone, "B");
  EXPECT_EQ(swapped.segments[2].phone, "AA");
  EXPECT_DOUBLE_EQ(swapped.segments[2].start, 0.38);
  EXPECT_TRUE(swapped.recognised);
  EXPECT_THROW(draw_spoken_phones(t, c, {0.5}), Error);
}

TEST(ExpectedLipMotion, IsThePlainMotionWhenEveryPhoneIsCertain) {
  const Timeline t = short_line();
  const PhoneConfusion certain = parse_phone_confusion("IH\tIH\t5\nAA\tAA\t2\nB\tB\t1\n", "certain");
  const LipMotion plain = estimate_lip_motion(t, default_model());
  const LipMotion expected = expected_lip_motion(t, default_model(), {}, certain, 8);
  ASSERT_EQ(expected.trajectory.samples.size(), static_cast<size_t>(1.3 * kLipMotionRate) + 1);
  for (size_t i = 0; i < expected.trajectory.samples.size(); ++i) {
    const LipSample p = plain.trajectory.at(expected.trajectory.time(i));
    ASSERT_NEAR(expected.trajectory.samples[i].height, p.height, 1e-9) << i;
    ASSERT_NEAR(expected.trajectory.samples[i].width, p.width, 1e-9) << i;
  }
  EXPECT_NEAR(expected.cost, plain.cost, 1e-9);
  EXPECT_THROW(expected_lip_motion(t, default_model(), {}, certain, 0), Error);
}

// With one uncertain phone there are two timelines to draw: the mean lies between their motions everywhere and
// differs from each where they differ.
TEST(ExpectedLipMotion, IsAMixOfTheTimelinesItCanDraw) {
  const Timeline t = short_line();
  Timeline other = t;
  other.segments[4].phone = "IY";
  const PhoneConfusion half = parse_phone_confusion("AA\tAA\t1\nAA\tIY\t1\n", "half");
  const LipMotion aa = estimate_lip_motion(t, default_model()), iy = estimate_lip_motion(other, default_model());
  const LipMotion mean = expected_lip_motion(t, default_model(), {}, half, 32);
  double from_aa = 0, from_iy = 0;
  for (size_t i = 0; i < mean.trajectory.samples.size(); ++i) {
    const double time = mean.trajectory.time(i), h = mean.trajectory.samples[i].height;
    const double a = aa.trajectory.at(time).height, b = iy.trajectory.at(time).height;
    ASSERT_GE(h, std::min(a, b) - 1e-9) << time;
    ASSERT_LE(h, std::max(a, b) + 1e-9) << time;
    from_aa = std::max(from_aa, std::abs(h - a)), from_iy = std::max(from_iy, std::abs(h - b));
  }
  EXPECT_GT(from_aa, 0.01);
  EXPECT_GT(from_iy, 0.01);
}

TEST(ExpectedLipMotion, SynthesisOfARecognisedTimelineUsesItDeterministically) {
  const Timeline recognised = short_line();
  Timeline aligned = recognised;
  aligned.recognised = false;
  const SynthesisResult a = synthesize(recognised, default_model()), b = synthesize(recognised, default_model());
  EXPECT_EQ(a.weights.weights, b.weights.weights);
  const SynthesisResult transcript = synthesize(aligned, default_model());
  EXPECT_NE(a.weights.weights, transcript.weights.weights);
  SynthesisOptions as_recognised;
  as_recognised.recognition_samples = 0;
  EXPECT_EQ(synthesize(recognised, default_model(), as_recognised).weights.weights, transcript.weights.weights);
  as_recognised.recognition_samples = -1;
  EXPECT_THROW(synthesize(recognised, default_model(), as_recognised), Error);
}

TEST(ExpectedLipMotion, ARecognisedJapaneseTimelineTakesTheJapaneseConfusions) {
  Timeline recognised = recognised_timeline_of(
      {{0, 0.3, "sil"}, {0.3, 0.38, "k"}, {0.38, 0.5, "o"}, {0.5, 0.58, "m"}, {0.58, 0.8, "a"}, {0.8, 1.2, "sil"}});
  recognised.language = Language::Japanese;
  SynthesisOptions japanese, as_decoded;
  japanese.confusion = &default_phone_confusion(Language::Japanese);
  as_decoded.recognition_samples = 0;
  const SynthesisResult plain = synthesize(recognised, default_model());
  EXPECT_EQ(plain.weights.weights, synthesize(recognised, default_model(), japanese).weights.weights);
  EXPECT_NE(plain.weights.weights, synthesize(recognised, default_model(), as_decoded).weights.weights);
}

// On real speech without its text, the expected lips follow the lips synthesised from the transcript more closely
// than synthesis from the recognised phones as they are (GRID s31, a speaker of the training split: this checks the
// mechanism; bench/synthesis_accuracy --voice-only measures it on held-out speakers and measured lips).
TEST(ExpectedLipMotion, OnRealSpeechItIsCloserToTheTranscriptsLips) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/manifest.tsv");
  const auto grid = testing::shared_data() / "grid";
  std::vector<double> transcript, expected, plain;
  SynthesisOptions as_recognised;
  as_recognised.recognition_samples = 0;
  int used = 0;
  Aligner aligner;
  for (const GridUtteranceId& id : grid_utterances(grid, GridSplit::Training)) {
    if (id.speaker != "s31" || ++used > 8) continue;
    const TrainingUtterance u = load_grid_utterance(grid, id, &aligner);
    const Timeline recognised =  // as `vocalip align AUDIO` gives them, the phones the confusions are counted on
        voice_only_phones(load_audio(grid / id.speaker / "audio" / (id.id + ".flac")), Language::English, false).timeline;
    const SynthesisResult t = synthesize(u.timeline, default_model()), e = synthesize(recognised, default_model()),
                          p = synthesize(recognised, default_model(), as_recognised);
    for (size_t k = 0; k < std::min({t.lip.samples.size(), e.lip.samples.size(), p.lip.samples.size()}); ++k) {
      transcript.push_back(t.lip.samples[k].height);
      expected.push_back(e.lip.samples[k].height);
      plain.push_back(p.lip.samples[k].height);
    }
  }
  ASSERT_GT(transcript.size(), 300u);
  const double r_expected = pearson(expected, transcript), r_plain = pearson(plain, transcript);
  EXPECT_GT(r_expected, r_plain + 0.05) << "expected " << r_expected << ", as recognised " << r_plain;
}

}  // namespace
}  // namespace vocalip
