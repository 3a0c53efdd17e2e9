#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <set>

#include "core/error.h"
#include "core/tsv.h"
#include "training/adapt.h"
#include "training/grid_corpus.h"
#include "model/model_file.h"
#include "model/model_info.h"
#include "training/train.h"
#include "model/vocalic_units.h"
#include "training/word_timeline.h"
#include "test_support.h"

namespace vocalip {
namespace {

using ::vocalip::testing::error_of;

const TargetShape& target(const UnitModel& model, const std::string& name) {
  for (const TargetShape& t : model.targets)
    if (t.name == name) return t;
  throw std::runtime_error("no target " + name);
}

// ---- timelines from word timings ----

TEST(WordTimeline, PhonesShareTheWordSpanByTypicalDuration) {
  Timeline t = timeline_from_word_alignment({{0.5, 0.8, "bin", {"B", "IH", "N"}}, {0.8, 1.0, "sp", {}}, {1.1, 1.4, "two", {"T", "UW"}}});
  ASSERT_EQ(t.segments.size(), 7u);  // sil b ih n sil(sp + gap merged) t uw
  EXPECT_EQ(t.segments.front().phone, kPause);
  EXPECT_DOUBLE_EQ(t.segments.front().end, 0.5);
  EXPECT_DOUBLE_EQ(t.segments[3].end, 0.8);
  EXPECT_EQ(t.segments[4].phone, kPause);
  EXPECT_DOUBLE_EQ(t.segments[4].end, 1.1);
  // /uw/ is typically longer than /t/, /ih/ longer than /n/.
  EXPECT_GT(t.segments[6].end - t.segments[6].start, t.segments[5].end - t.segments[5].start);
  EXPECT_GT(t.segments[2].end - t.segments[2].start, t.segments[3].end - t.segments[3].start);
  for (size_t i = 1; i < t.segments.size(); ++i) EXPECT_DOUBLE_EQ(t.segments[i].start, t.segments[i - 1].end);
}

TEST(WordTimeline, BadWordTimingsAreRejected) {
  EXPECT_NE(error_of([] { timeline_from_word_alignment({{0.5, 0.8, "a", {"EY"}}, {0.7, 0.9, "b", {"B", "IY"}}}); }).find("overlaps"),
            std::string::npos);
  EXPECT_NE(error_of([] { timeline_from_word_alignment({{0.5, 0.5, "a", {"EY"}}}); }).find("empty"), std::string::npos);
  EXPECT_NE(error_of([] { timeline_from_word_alignment({{0.5, 0.8, "a", {"QQ"}}}); }).find("QQ"), std::string::npos);
}

// ---- cutting timelines into vocalic units ----

Timeline english(std::vector<std::pair<std::string, double>> phones) {
  Timeline t;
  double time = 0;
  for (auto& [phone, duration] : phones) {
    t.segments.push_back({time, time + duration, phone, ""});
    time += duration;
  }
  return t;
}

TEST(VocalicSpans, ClustersTakeTheirMostVisibleGroup) {
  // sil b ih n b l uw sil: "bin blue"
  auto spans = vocalic_spans(english({{"sil", 0.5}, {"B", 0.1}, {"IH", 0.1}, {"N", 0.05}, {"B", 0.05}, {"L", 0.05}, {"UW", 0.1}, {"sil", 0.5}}));
  ASSERT_EQ(spans.size(), 2u);
  EXPECT_EQ(spans[0].left, "bilabial");
  EXPECT_EQ(spans[0].right, "bilabial");  // N B L: the closure of B dominates
  EXPECT_EQ(spans[1].left, "bilabial");
  EXPECT_EQ(spans[1].right, kPause);
  EXPECT_DOUBLE_EQ(spans[0].bounds[0], 0.5);
  EXPECT_DOUBLE_EQ(spans[0].bounds[3], 0.85);  // the whole cluster is the right context
  EXPECT_DOUBLE_EQ(spans[1].bounds[0], 0.7);   // and the next unit's left context: they overlap on it
  EXPECT_NEAR(spans[1].bounds[3], 0.95 + kPauseContextSeconds, 1e-9);
  EXPECT_EQ(spans[1].target, "u");
}

TEST(VocalicSpans, DiphthongsSplitIntoTwoVowelsWithAVowelContext) {
  auto spans = vocalic_spans(english({{"sil", 0.3}, {"F", 0.1}, {"AY", 0.2}, {"V", 0.1}, {"sil", 0.3}}));
  ASSERT_EQ(spans.size(), 2u);
  EXPECT_EQ(spans[0].target, "a");
  EXPECT_EQ(spans[1].target, "i");
  EXPECT_EQ(spans[0].right, kVowelContext);
  EXPECT_EQ(spans[1].left, kVowelContext);
  EXPECT_DOUBLE_EQ(spans[0].bounds[2], 0.5);  // the split point
  EXPECT_DOUBLE_EQ(spans[0].bounds[3], 0.55);  // into the middle of the second half
  EXPECT_DOUBLE_EQ(spans[1].bounds[0], 0.45);
  EXPECT_EQ(spans[1].part, 1);
  EXPECT_EQ(spans[0].left, "labiodental");
}

TEST(VocalicSpans, TimelineEdgesActAsPauses) {
  auto spans = vocalic_spans(english({{"AA", 0.2}}));
  ASSERT_EQ(spans.size(), 1u);
  EXPECT_EQ(spans[0].left, kPause);
  EXPECT_EQ(spans[0].right, kPause);
  EXPECT_DOUBLE_EQ(spans[0].duration(kLeftPart), 0);
}

// ---- training on synthetic lips ----

// Lips that follow the phones: each vowel opens towards a shape of its own (scaled by `amplitude`), consonants
// rest closed, pauses rest at `pause_height` (many people rest with their lips apart).
TrainingUtterance synthetic_utterance(const std::string& speaker, const std::string& id, const Timeline& timeline,
                                      double pixels_per_unit, double pause_height = 0.04, double amplitude = 1.0) {
  auto shape = [](const std::string& phone) -> std::pair<double, double> {
    if (phone == "AA") return {0.05, 0.20};
    if (phone == "IY") return {0.08, 0.05};
    if (phone == "UW") return {-0.10, 0.06};
    return {0, 0};
  };
  TrainingUtterance u{speaker, id, {}, timeline};
  const double end = timeline.segments.back().end;
  for (int k = 0; k * 0.04 < end; ++k) {
    double t = k * 0.04, w = 0.9, h = 0.04;
    for (const PhoneSegment& s : timeline.segments)
      if (t >= s.start && t < s.end) {
        double bump = std::sin(M_PI * (t - s.start) / (s.end - s.start));
        w += amplitude * shape(s.phone).first * bump;
        h += amplitude * shape(s.phone).second * bump;
        if (s.phone == kPause) h = pause_height;
      }
    const double face = 46 * pixels_per_unit;
    u.lips.frames.push_back({t, w * face, h * face, 0, face, true, false});
  }
  return u;
}

std::vector<TrainingUtterance> synthetic_speaker(const std::string& name, int utterances, double pixels_per_unit,
                                                 double pause_height, double amplitude, int offset = 0) {
  std::vector<TrainingUtterance> corpus;
  const std::vector<std::string> vowels = {"AA", "IY", "UW"};
  for (int i = offset; i < offset + utterances; ++i) {
    const std::string& v = vowels[i % 3];
    double d = 0.12 + 0.01 * (i % 5);
    Timeline t = english({{"sil", 0.6}, {"B", 0.08}, {v, d}, {"T", 0.07}, {vowels[(i + 1) % 3], d}, {"sil", 0.6}});
    corpus.push_back(synthetic_utterance(name, "u" + std::to_string(i), t, pixels_per_unit, pause_height, amplitude));
  }
  return corpus;
}

std::vector<TrainingUtterance> synthetic_corpus() {
  std::vector<TrainingUtterance> corpus;
  for (int i = 0; i < 30; ++i) {
    auto one = synthetic_speaker(i % 2 ? "alice" : "bob", 1, i % 2 ? 1.0 : 1.3, 0.04, 1.0, i);
    corpus.push_back(std::move(one.front()));
  }
  return corpus;
}

TEST(Training, LearnsUnitsTargetsAndNeutralFromLips) {
  TrainingOptions options;
  options.min_peaks_to_decide_target = 5;
  UnitModel model = train_model(synthetic_corpus(), options);
  ASSERT_EQ(model.speakers.size(), 2u);
  EXPECT_EQ(model.speakers[0].name, "alice");
  for (const SpeakerModel& s : model.speakers) {
    EXPECT_NEAR(s.neutral_height, 0.04, 1e-3) << s.name;  // interocular units: independent of video size
    EXPECT_NEAR(s.neutral_width, 0.9, 1e-3) << s.name;
    EXPECT_EQ(s.units_found, 30u);
    EXPECT_EQ(s.units_accepted, 30u);
  }
  const auto a = target(model, "a").shape, i = target(model, "i").shape, u = target(model, "u").shape;
  EXPECT_GT(a.height, i.height);
  EXPECT_GT(i.width, u.width);
  EXPECT_LT(u.width, 0);
  EXPECT_EQ(target(model, "e").peaks, 0u);  // no e in the data
  ASSERT_TRUE(model.instances.count({"bilabial", "a", "coronal"}));
  const KeyInstances& inst = model.instances.at({"bilabial", "a", "coronal"});
  EXPECT_EQ(inst.pool, 10u);
  const Unit& unit = model.units[inst.units.front()];
  EXPECT_EQ(unit.phone, "AA");
  EXPECT_NEAR(unit.durations[kLeftPart], 0.08, 1e-6);
  // The vowel opens and closes again: the middle is higher than either end of the vowel part.
  const auto& vowel = unit.parts[kVowelPart];
  EXPECT_GT(vowel[vowel.size() / 2].height, vowel.front().height + 0.3f);
  EXPECT_GT(vowel[vowel.size() / 2].height, vowel.back().height + 0.3f);
  for (const auto& [key, instances] : model.instances)
    for (uint32_t index : instances.units) {
      const Unit& member = model.units.at(index);
      EXPECT_EQ(member.key.vowel, key.vowel);
      if (key.left != kAnyContext) {
        EXPECT_EQ(member.key.left, key.left);
      }
      if (key.right != kAnyContext) {
        EXPECT_EQ(member.key.right, key.right);
      }
    }
}

TEST(Training, KeepsABoundedSetOfRepresentatives) {
  TrainingOptions options;
  options.max_instances_per_key = 3;
  UnitModel model = train_model(synthetic_corpus(), options);
  for (const auto& [key, inst] : model.instances) {
    EXPECT_LE(inst.units.size(), 3u) << key.text();
    EXPECT_GE(inst.pool, inst.units.size());
  }
  EXPECT_EQ(model.instances.at({"bilabial", "a", "coronal"}).pool, 10u);
}

TEST(Training, DoesNotDependOnInputOrder) {
  auto corpus = synthetic_corpus();
  std::string forward = serialize_model(train_model(corpus));
  std::reverse(corpus.begin(), corpus.end());
  EXPECT_EQ(serialize_model(train_model(corpus)), forward);
}

TEST(Training, DropsUnitsOverUntrackedFramesAndSaysWhy) {
  auto corpus = synthetic_corpus();
  // Lose the face for the whole first vowel of one utterance (too long to bridge).
  for (LipFrame& f : corpus[0].lips.frames)
    if (f.time > 0.6 && f.time < 0.9) f.valid = false;
  UnitModel model = train_model(corpus);
  const SpeakerModel& bob = model.speakers[1];
  EXPECT_EQ(bob.name, "bob");
  EXPECT_GE(bob.dropped.at("invalid_frames"), 1u);
  EXPECT_EQ(bob.units_accepted + bob.dropped.at("invalid_frames"), bob.units_found);
}

TEST(Training, UnusableInputIsAnError) {
  EXPECT_NE(error_of([] { train_model({}); }).find("no training utterances"), std::string::npos);
  auto corpus = synthetic_corpus();
  corpus.push_back(corpus.front());
  EXPECT_NE(error_of([&] { train_model(corpus); }).find("twice"), std::string::npos);
  TrainingUtterance untracked = synthetic_corpus().front();
  for (LipFrame& f : untracked.lips.frames) f.valid = f.time < 0.6;  // the face is lost when the speech starts
  EXPECT_NE(error_of([&] { train_model({untracked}); }).find("no validly tracked frame during speech"), std::string::npos);
}

// Two speakers, one who rests with the lips apart and moves them less: each keeps their own neutral (the
// closed mouth at the bilabials, not the open rest of the pauses) and range, so their units agree.
TEST(Training, EachSpeakerKeepsTheirOwnNeutralAndRange) {
  auto corpus = synthetic_speaker("closed", 12, 1.0, 0.04, 1.0);
  for (TrainingUtterance& u : synthetic_speaker("apart", 12, 1.2, 0.20, 0.6)) corpus.push_back(std::move(u));
  const UnitModel model = train_model(corpus);
  ASSERT_EQ(model.speakers.size(), 2u);
  const SpeakerModel& apart = model.speakers[0];
  const SpeakerModel& closed = model.speakers[1];
  EXPECT_EQ(apart.name, "apart");
  EXPECT_NEAR(apart.neutral_height, 0.04, 0.01);  // at the B, not the 0.20 of its pauses
  EXPECT_NEAR(closed.neutral_height, 0.04, 0.01);
  EXPECT_NEAR(apart.height_scale / closed.height_scale, 0.6, 0.05);
  EXPECT_NEAR(apart.width_scale / closed.width_scale, 0.6, 0.05);
  // Normalised, the same vowel of either speaker opens alike (the middle of the vowel: its ends may touch the
  // open pause of the speaker who rests apart).
  std::map<uint32_t, float> middle;
  for (const Unit& u : model.units)
    if (u.phone == "AA") middle[u.speaker] = std::max(middle[u.speaker], u.parts[kVowelPart][u.parts[kVowelPart].size() / 2].height);
  ASSERT_EQ(middle.size(), 2u);
  EXPECT_NEAR(middle[0], middle[1], 0.1);
  EXPECT_GT(middle[0], 0.5);
}

TEST(Training, SpeakerBalanceWeighsSmallSpeakersInTheTargets) {
  // One speaker with much data, two with little whose lips move the other way across (mirrored width).
  auto corpus = synthetic_speaker("big", 30, 1.0, 0.04, 1.0);
  for (const char* name : {"small1", "small2"})
    for (TrainingUtterance& u : synthetic_speaker(name, 6, 1.0, 0.04, 1.0)) {
      for (LipFrame& f : u.lips.frames) f.width = 1.8 * f.face_scale - f.width;
      corpus.push_back(std::move(u));
    }
  TrainingOptions unbalanced, balanced;
  unbalanced.speaker_balance = 0, balanced.speaker_balance = 1;
  const float big_i = target(train_model(synthetic_speaker("big", 30, 1.0, 0.04, 1.0)), "i").shape.width;
  ASSERT_GT(big_i, 0.5f);
  EXPECT_NEAR(target(train_model(corpus, unbalanced), "i").shape.width, big_i, 0.05);  // the majority's median
  EXPECT_LT(target(train_model(corpus, balanced), "i").shape.width, 0);  // every speaker alike: two of three mirror it
}

// ---- adaptation to one person ----

TEST(Adaptation, AddsThePersonKeepsTheBaseAndMovesTargetsTowardTheirs) {
  const UnitModel base = train_model(synthetic_speaker("base", 30, 1.0, 0.04, 1.0));
  // The person rests with the lips apart and rounds where the base spreads (mirrored width).
  auto person = synthetic_speaker("anna", 9, 1.4, 0.18, 1.0);
  for (TrainingUtterance& u : person)
    for (LipFrame& f : u.lips.frames) f.width = 1.8 * f.face_scale - f.width;
  const UnitModel own = train_model(person);
  const UnitModel adapted = adapt_model(base, person);
  ASSERT_EQ(adapted.speakers.size(), 2u);
  EXPECT_EQ(adapted.speakers[0], base.speakers[0]);
  const SpeakerModel& anna = adapted.speakers[1];
  EXPECT_EQ(anna.name, "anna");
  EXPECT_NEAR(anna.neutral_height, 0.04, 0.01);  // her closed mouth, not her open rest
  EXPECT_EQ(anna.neutral_height, own.speakers[0].neutral_height);
  EXPECT_EQ(anna.height_scale, own.speakers[0].height_scale);
  // Every base unit is kept as it was; hers come after.
  ASSERT_GT(adapted.units.size(), base.units.size());
  for (size_t i = 0; i < base.units.size(); ++i) EXPECT_EQ(adapted.units[i], base.units[i]);
  for (size_t i = base.units.size(); i < adapted.units.size(); ++i) EXPECT_EQ(adapted.units[i].speaker, 1u);
  // Where she has units, the key offers hers first, then a few of the base's.
  const KeyInstances& key = adapted.instances.at({"bilabial", "i", "coronal"});
  EXPECT_EQ(adapted.units[key.units.front()].speaker, 1u);
  EXPECT_EQ(adapted.units[key.units.back()].speaker, 0u);
  // Each target she has peaks of lies between the base's and her own.
  for (const char* name : {"a", "i", "u"}) {
    const LipPoint b = target(base, name).shape, o = target(own, name).shape, a = target(adapted, name).shape;
    EXPECT_LT(std::hypot(a.width - o.width, a.height - o.height), std::hypot(b.width - o.width, b.height - o.height)) << name;
    EXPECT_LT(std::hypot(a.width - b.width, a.height - b.height), std::hypot(b.width - o.width, b.height - o.height)) << name;
  }
  EXPECT_LT(target(adapted, "i").shape.width, target(base, "i").shape.width);
  // The adapted model is a model like any other: it saves and loads, and synthesis can use it.
  EXPECT_EQ(parse_model(serialize_model(adapted), "adapted"), adapted);
}

TEST(Adaptation, UnusableTracksAreAClearError) {
  const UnitModel base = train_model(synthetic_corpus());
  EXPECT_NE(error_of([&] { adapt_model(base, {}); }).find("no lip tracks"), std::string::npos);
  auto untracked = synthetic_speaker("anna", 4, 1.0, 0.04, 1.0);
  for (TrainingUtterance& u : untracked)
    for (LipFrame& f : u.lips.frames) f.valid = false;
  EXPECT_NE(error_of([&] { adapt_model(base, untracked); }).find("no validly tracked frame"), std::string::npos);
  EXPECT_NE(error_of([&] { adapt_model(base, synthetic_speaker("anna", 1, 1.0, 0.04, 1.0)); }).find("at least 2"), std::string::npos);
  auto two_people = synthetic_speaker("anna", 2, 1.0, 0.04, 1.0);
  two_people.push_back(synthetic_speaker("ben", 1, 1.0, 0.04, 1.0, 5).front());
  EXPECT_NE(error_of([&] { adapt_model(base, two_people); }).find("one person"), std::string::npos);
  EXPECT_NE(error_of([&] { adapt_model(base, synthetic_speaker("alice", 3, 1.0, 0.04, 1.0)); }).find("already in the base model"),
            std::string::npos);
}

TEST(UnitLookup, BacksOffToTheMoreConstrainingContextThenTheVowel) {
  UnitModel model = train_model(synthetic_corpus());
  UnitLookup exact = find_units(model, {"bilabial", "a", "coronal"});
  EXPECT_EQ(exact.backoff, 0);
  UnitLookup one_side = find_units(model, {"velar", "a", "coronal"});  // never seen on the left
  EXPECT_EQ(one_side.backoff, 1);
  EXPECT_EQ(one_side.key, (UnitKey{kAnyContext, "a", "coronal"}));
  UnitLookup keeps_closure = find_units(model, {"bilabial", "a", "velar"});
  EXPECT_EQ(keeps_closure.key, (UnitKey{"bilabial", "a", kAnyContext}));
  UnitLookup vowel_only = find_units(model, {"velar", "a", "velar"});
  EXPECT_EQ(vowel_only.backoff, 2);
  EXPECT_FALSE(vowel_only.instances->units.empty());
  EXPECT_NE(error_of([&] { find_units(model, {"velar", "e", "velar"}); }).find("'e'"), std::string::npos);
}

// ---- the model file ----

TEST(ModelFile, RoundTripsExactlyAndDeterministically) {
  UnitModel model = train_model(synthetic_corpus());
  testing::TempDir dir;
  save_model(model, dir / "m.vlm");
  UnitModel loaded = load_model(dir / "m.vlm");
  EXPECT_EQ(loaded, model);
  EXPECT_EQ(serialize_model(loaded), testing::read_file(dir / "m.vlm"));
  EXPECT_FALSE(std::filesystem::exists(dir / "m.vlm.tmp"));
}

TEST(ModelFile, FramingAPayloadGivesTheFileBack) {
  const std::string file = serialize_model(train_model(synthetic_corpus()));
  EXPECT_EQ(frame_model_payload(std::string_view(file).substr(20)), file);  // after the 20-byte header
}

TEST(ModelFile, DamagedFilesAreRejectedWithTheReason) {
  const std::string bytes = serialize_model(train_model(synthetic_corpus()));
  auto message = [](const std::string& b) { return error_of([&] { parse_model(b, "m.vlm"); }); };
  EXPECT_NE(message("hello world, not a model").find("not a vocalip model"), std::string::npos);
  EXPECT_NE(message(bytes.substr(0, bytes.size() / 2)).find("truncated"), std::string::npos);
  EXPECT_NE(message(bytes.substr(0, 12)).find("truncated"), std::string::npos);
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  EXPECT_NE(message(flipped).find("checksum"), std::string::npos);
  std::string future = bytes;
  future[8] = 2;
  std::string wrong_version = message(future);
  EXPECT_NE(wrong_version.find("version 2 is not supported"), std::string::npos) << wrong_version;
  EXPECT_NE(message(bytes + "x").find("corrupt"), std::string::npos);
  for (const std::string& m : {message(flipped), wrong_version}) {
    EXPECT_EQ(m.rfind("m.vlm", 0), 0u) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
  EXPECT_NE(error_of([] { load_model("/nonexistent/model.vlm"); }).find("cannot read"), std::string::npos);
}

TEST(ModelInfo, ListsSpeakersKeysAndTargets) {
  std::string info = model_info(train_model(synthetic_corpus()));
  for (const char* expected : {"alice", "bob", "bilabial-a-coronal", "key coverage", "target shapes", "AA", "  u "})
    EXPECT_NE(info.find(expected), std::string::npos) << expected << "\n" << info;
}

// ---- GRID ----

TEST(GridCorpus, SplitIsDisjointAndEveryFoldHoldsItsSpeakerOut) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/manifest.tsv");
  const auto grid = testing::shared_data() / "grid";
  // Counted from the manifest, so the test follows the corpus as it grows.
  std::map<std::string, size_t> rows;
  for (const TsvRow& row : parse_tsv(testing::read_file(grid / "manifest.tsv")))
    if (row.fields[0] != "speaker") ++rows[row.fields[0]];
  auto training = grid_utterances(grid, GridSplit::Training);
  auto sentences = grid_utterances(grid, GridSplit::ValidationSentences);
  size_t all = 0;
  for (const auto& [speaker, count] : rows) all += count;
  EXPECT_EQ(training.size() + sentences.size(), all);
  EXPECT_EQ(sentences.size(), rows.at(kGridMainSpeaker) / kGridHeldOutEvery);
  std::set<std::string> train_ids, train_speakers;
  for (const auto& u : training) {
    EXPECT_TRUE(train_ids.insert(u.speaker + "/" + u.id).second) << u.id;
    train_speakers.insert(u.speaker);
  }
  EXPECT_EQ(train_speakers.size(), rows.size());  // every speaker trains the default model
  for (const auto& u : sentences) {
    EXPECT_EQ(u.speaker, kGridMainSpeaker);
    EXPECT_FALSE(train_ids.count(u.speaker + "/" + u.id)) << u.id;
  }
  const auto folds = grid_fold_speakers(grid);
  EXPECT_EQ(folds.size() + 1, rows.size());
  for (const std::string& held_out : folds) {
    EXPECT_NE(held_out, kGridMainSpeaker);
    const auto rest = grid_training_without(grid, held_out);
    const auto validation = grid_speaker_utterances(grid, held_out);
    EXPECT_EQ(validation.size(), rows.at(held_out));
    EXPECT_EQ(rest.size() + validation.size(), training.size()) << held_out;
    for (const auto& u : rest) EXPECT_NE(u.speaker, held_out);
    for (const auto& u : validation) EXPECT_EQ(u.speaker, held_out);
  }
  EXPECT_NE(error_of([&] { grid_speaker_utterances(grid, "s99"); }).find("no speaker 's99'"), std::string::npos);
}

TEST(GridCorpus, WordAlignmentGivesAPhoneTimeline) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/align/bbaf2n.align");
  TrainingUtterance u = load_grid_utterance(testing::shared_data() / "grid", {"s1", "bbaf2n", "bin blue at f two now"});
  const auto& s = u.timeline.segments;
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(s.front().phone, kPause);
  EXPECT_DOUBLE_EQ(s.front().end, 0.95);  // 23750 / 25000
  EXPECT_EQ(s[1].phone, "B");
  EXPECT_DOUBLE_EQ(s.back().end, 2.98);
  EXPECT_EQ(u.lips.frames.size(), 75u);
  EXPECT_NE(error_of([] { parse_grid_alignment("0 100 sil\n100 x bin\n", "x.align"); }).find("x.align line 2"), std::string::npos);
  EXPECT_NE(error_of([] { parse_grid_alignment("0 100\n", "x.align"); }).find("x.align line 1"), std::string::npos);
  auto words = parse_grid_alignment("0 2500 sil\n2500 5000 a\n5000 7500 zero\n", "x.align");
  ASSERT_EQ(words.size(), 3u);
  EXPECT_TRUE(words[0].phones.empty());
  EXPECT_EQ(words[1].phones, (std::vector<std::string>{"EY"}));  // GRID's "a" is the letter
  EXPECT_EQ(words[2].phones, (std::vector<std::string>{"Z", "IH", "R", "OW"}));
  EXPECT_DOUBLE_EQ(words[2].start, 0.2);
}

// Timelines from GRID's word alignment (the fallback without an aligner); the default model, trained from
// aligned phones, is tested in default_model_test.cpp.
std::vector<TrainingUtterance> grid_training(size_t every) {
  const auto grid = testing::shared_data() / "grid";
  std::vector<TrainingUtterance> out;
  auto ids = grid_utterances(grid, GridSplit::Training);
  std::erase_if(ids, [](const GridUtteranceId& u) { return u.speaker != kGridMainSpeaker; });
  for (size_t i = 0; i < ids.size(); i += every) out.push_back(load_grid_utterance(grid, ids[i]));
  return out;
}

TEST(GridTraining, AFewDozenUtterancesGiveUnitsAndPlausibleTargets) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/lips");
  auto corpus = grid_training(20);  // 44 utterances
  UnitModel model = train_model(corpus);
  ASSERT_EQ(model.speakers.size(), 1u);
  const SpeakerModel& s1 = model.speakers[0];
  EXPECT_EQ(s1.utterances, corpus.size());
  EXPECT_GT(s1.units_accepted, 5 * corpus.size());  // GRID sentences have 6 words, ~8 vowel segments
  // README: the closed mouth reads ~0.04 interocular units for s1, open vowels ~0.19.
  EXPECT_GT(s1.neutral_height, 0.02);
  EXPECT_LT(s1.neutral_height, 0.07);
  EXPECT_GT(s1.neutral_height + s1.height_scale, 0.12);
  // What s1's lips show at the vowel peaks: open vowels open more than rounded ones, rounded vowels narrow
  // the mouth, spread ones do not. (At the peaks a and i open alike in GRID's stressed letter names, so their
  // heights are not compared.)
  const auto a = target(model, "a").shape, i = target(model, "i").shape, u = target(model, "u").shape,
             e = target(model, "e").shape, o = target(model, "o").shape;
  for (const auto& open : {a, i, e}) {
    EXPECT_GT(open.height, u.height + 0.1);
    EXPECT_GT(open.height, o.height + 0.1);
    EXPECT_GT(open.width, u.width + 0.3);
    EXPECT_GT(open.width, o.width + 0.3);
  }
  EXPECT_GT(a.height, 0.4);  // well beyond neutral, but not beyond the speaker's range
  EXPECT_LT(a.height, 1.2);
  EXPECT_LT(u.width, 0);
  EXPECT_LT(o.width, 0);
  // The vowel map starts from the phone set and moves only what the data clearly places elsewhere.
  for (const VowelTarget& v : model.vowel_targets)
    if (v.phone == "IY" || v.phone == "UW" || v.phone == "EH") {
      EXPECT_TRUE(v.learned[0]) << v.phone;
    }
  EXPECT_EQ(vowel_target(model, Language::English, "UW", 0), "u");
  testing::TempDir dir;
  save_model(model, dir / "s1.vlm");
  EXPECT_EQ(load_model(dir / "s1.vlm"), model);
  EXPECT_EQ(serialize_model(train_model(grid_training(20))), testing::read_file(dir / "s1.vlm"));  // byte-identical
}

}  // namespace
}  // namespace vocalip
