// The default model built into the library (data/model/default.vocalip): trained from the GRID training
// speakers with phone timelines from the forced aligner (training/grid_training.h, scripts/train_default_model.sh).
#include "model/default_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <set>

#include "core/embedded_data.h"
#include "core/error.h"
#include "model/model_file.h"
#include "model/vocalic_units.h"
#include "synth/synthesize.h"
#include "test_support.h"
#include "training/grid_training.h"
#include "training/train.h"

namespace vocalip {
namespace {

std::filesystem::path grid_dir() { return testing::shared_data() / "grid"; }

// Each utterance aligned by a fresh aligner, as align_grid_corpus does (an Aligner's results depend slightly on
// what it aligned before).
TrainingUtterance load_aligned(const GridUtteranceId& utterance) {
  Aligner aligner;
  return load_grid_utterance(grid_dir(), utterance, &aligner);
}

const TargetShape& target(const UnitModel& model, const std::string& name) {
  for (const TargetShape& t : model.targets)
    if (t.name == name) return t;
  throw std::runtime_error("no target " + name);
}

const VowelTarget& vowel_entry(const UnitModel& model, const std::string& phone) {
  for (const VowelTarget& v : model.vowel_targets)
    if (v.phone == phone) return v;
  throw std::runtime_error("no vowel " + phone);
}

GridUtteranceId training_id(const std::string& id) {
  for (const GridUtteranceId& u : grid_utterances(grid_dir(), GridSplit::Training))
    if (u.id == id) return u;
  throw std::runtime_error("no training utterance " + id);
}

// ---- the built-in model ----

TEST(DefaultModel, IsBuiltInAsCommittedAndParsedOnce) {
  auto embedded = embedded_file(kDefaultModelName);
  ASSERT_TRUE(embedded) << "data/model/default.vocalip was not embedded: reconfigure and rebuild";
  // A stale build (the model retrained but not re-embedded) fails here.
  EXPECT_EQ(*embedded, testing::read_file(std::filesystem::path(VOCALIP_SOURCE_DIR) / "data" / kDefaultModelName));
  EXPECT_LE(embedded->size(), 4u << 20);
  const UnitModel& model = default_model();
  EXPECT_EQ(&model, &default_model());
  EXPECT_EQ(serialize_model(model), *embedded);
}

TEST(DefaultModel, SpeakersAndUnitsAreTheTrainingSplits) {
  const UnitModel& model = default_model();
  ASSERT_GE(model.speakers.size(), 2u);  // every GRID training speaker (the corpus README lists them)
  const SpeakerModel* s1 = nullptr;
  for (const SpeakerModel& speaker : model.speakers) {
    if (speaker.name == kGridMainSpeaker) s1 = &speaker;
    uint32_t dropped = 0;
    for (const auto& [reason, count] : speaker.dropped) dropped += count;
    EXPECT_EQ(speaker.units_accepted + dropped, speaker.units_found) << speaker.name;
    EXPECT_LT(dropped, speaker.units_found / 5) << speaker.name;
    EXPECT_GT(speaker.units_accepted, 5 * speaker.utterances) << speaker.name;  // about 8 vowel segments a sentence
    // The neutral is the closed mouth, found at the bilabials: below 0.07 interocular units for every speaker,
    // also those who rest with their lips apart (README of the corpus: s2 0.21, s5 0.18 at rest).
    EXPECT_GT(speaker.neutral_height, 0.0) << speaker.name;
    EXPECT_LT(speaker.neutral_height, 0.07) << speaker.name;
    EXPECT_GT(speaker.height_scale, 0.08) << speaker.name;  // open vowels reach 0.14-0.31 above it
  }
  ASSERT_NE(s1, nullptr);
  EXPECT_GE(s1->utterances, 850u);  // 873 in the split, minus any low-confidence alignment
  EXPECT_LE(s1->utterances, 873u);
  EXPECT_LT(s1->units_found - s1->units_accepted, s1->units_found / 20);  // aligned phones: few units are unusable
  // Representatives only: every key keeps at most max_instances_per_key of its pool, and no unit is kept twice.
  for (const auto& [key, inst] : model.instances) {
    EXPECT_LE(inst.units.size(), static_cast<size_t>(TrainingOptions{}.max_instances_per_key)) << key.text();
    EXPECT_GE(inst.pool, inst.units.size()) << key.text();
  }
}

// The trained speakers are the manifest's: none missing, none from elsewhere (the corpus grows; the model is
// retrained with it).
TEST(DefaultModel, HoldsEveryTrainingSpeakerOfTheCorpus) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/manifest.tsv");
  std::set<std::string> in_model, in_corpus;
  for (const SpeakerModel& s : default_model().speakers) in_model.insert(s.name);
  for (const GridUtteranceId& u : grid_utterances(grid_dir(), GridSplit::Training)) in_corpus.insert(u.speaker);
  EXPECT_EQ(in_model, in_corpus) << "retrain with scripts/train_default_model.sh";
}

TEST(DefaultModel, TargetShapesAreWhatTheSpeakersLipsDo) {
  const UnitModel& model = default_model();
  const auto a = target(model, "a").shape, i = target(model, "i").shape, u = target(model, "u").shape,
             e = target(model, "e").shape, o = target(model, "o").shape;
  for (const TargetShape& t : model.targets) EXPECT_GT(t.peaks, 50u) << t.name;
  // Open and spread vowels open more and are wider than the rounded ones; rounding narrows the mouth below
  // neutral. (a, i and e open alike at their peaks in GRID's stressed words, so they are not ordered.)
  for (const LipPoint& open : {a, i, e})
    for (const LipPoint& rounded : {u, o}) {
      EXPECT_GT(open.height, rounded.height + 0.15);
      EXPECT_GT(open.width, rounded.width + 0.5);
    }
  EXPECT_LT(u.width, -0.3);
  EXPECT_LT(o.width, -0.3);
  for (const LipPoint& t : {a, i, e, u, o}) {
    EXPECT_GT(t.height, 0.2);  // every vowel opens beyond the closed mouth, within the speaker's range
    EXPECT_LT(t.height, 1.2);
  }
  // The monophthongs with many peaks keep their phonetic targets. (AE, in GRID's "at", peaks between a and i,
  // which GRID's lips open alike: it goes to whichever its peak is nearer.)
  for (const auto& [phone, expected] : std::map<std::string, std::string>{{"IH", "i"}, {"IY", "i"}, {"UW", "u"}, {"EH", "e"}, {"AO", "o"}}) {
    const VowelTarget& v = vowel_entry(model, phone);
    EXPECT_TRUE(v.learned[0]) << phone;
    EXPECT_EQ(v.targets[0], expected) << phone;
  }
}

// English r rounds the lips (data/phones/en.tsv puts it with w): the units learnt at r narrow the mouth where
// those at d, between the same vowels, do not. With r coronal it drew on the units of every coronal, and "r" looked
// like "d".
TEST(DefaultModel, EnglishRRoundsTheLipsWhereDDoesNot) {
  auto width_at_consonant = [](const std::string& consonant) {
    Timeline t;
    t.segments = {
        {0, 0.3, "sil", ""}, {0.3, 0.5, "AA", "w"}, {0.5, 0.58, consonant, "w"}, {0.58, 0.78, "AA", "w"}, {0.78, 1.2, "sil", ""}};
    return synthesize(t, default_model()).motion.trajectory.at(0.54).width;
  };
  const double r = width_at_consonant("R"), d = width_at_consonant("D");
  EXPECT_LT(r, d - 0.2) << "r " << r << ", d " << d;
}

// ---- GRID alignment ----

TEST(GridAlignment, TranscriptsUseGridPronunciations) {
  Transcript t = grid_transcript("place red at a one soon");
  ASSERT_EQ(t.words.size(), 6u);
  EXPECT_EQ(t.words[3].phones, (std::vector<std::string>{"EY"}));  // the letter, not the article
  EXPECT_EQ(t.words[0].phones, (std::vector<std::string>{"P", "L", "EY", "S"}));
}

TEST(GridAlignment, WordBoundaryDifferencesFollowThePhones) {
  Timeline aligned;
  aligned.segments = {{0, 0.4, "sil", ""}, {0.4, 0.5, "B", "bin"}, {0.5, 0.6, "IH", "bin"}, {0.6, 0.7, "N", "bin"},
                      {0.7, 0.8, "sil", ""}, {0.8, 0.9, "EY", "a"}, {0.9, 1.0, "EY", "a"}};
  const std::vector<TimedWord> reference = {{0, 0.42, "sil", {}}, {0.42, 0.7, "bin", {"B", "IH", "N"}},
                                            {0.7, 0.85, "a", {"EY"}}, {0.85, 1.0, "a", {"EY"}}};
  const std::vector<double> d = word_boundary_differences(aligned, reference);
  ASSERT_EQ(d.size(), 6u);  // "a a" stays two words
  EXPECT_NEAR(d[0], -0.02, 1e-12);
  EXPECT_NEAR(d[1], 0, 1e-12);
  EXPECT_NEAR(d[2], 0.1, 1e-12);
  EXPECT_NEAR(d[3], 0.05, 1e-12);
  EXPECT_THROW(word_boundary_differences(aligned, {{0.42, 0.7, "bin", {"B", "IH", "N"}}}), Error);  // phones left over
  EXPECT_THROW(word_boundary_differences(aligned, {{0.42, 0.7, "ben", {"B", "EH", "N"}}}), Error);
}

TEST(GridAlignment, AlignedWordsAgreeWithGridsWordAlignment) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/audio/bbaf2n.flac");
  double sum = 0;
  size_t count = 0;
  for (const char* id : {"bbaf2n", "lgaz8p", "praj1s", "sbit3s"}) {
    const GridUtteranceId utterance = training_id(id);
    const TrainingUtterance u = load_aligned(utterance);
    EXPECT_FALSE(u.timeline.low_confidence) << id;
    EXPECT_EQ(u.lips.frames.size(), 75u) << id;
    const std::vector<double> d = word_boundary_differences(u.timeline, read_grid_alignment(grid_dir(), utterance));
    ASSERT_EQ(d.size(), 12u) << id;
    // The utterance's edges (first start, last end) are left out: there the two alignments disagree on how much
    // of the surrounding silence belongs to the first and last phones (train_default_model reports them apart).
    for (size_t k = 1; k + 1 < d.size(); ++k) {
      EXPECT_LT(std::abs(d[k]), 0.08) << id << " boundary " << k;  // within a few 10 ms frames
      sum += std::abs(d[k]);
      ++count;
    }
  }
  EXPECT_LT(sum / static_cast<double>(count), 0.03);
}

TEST(GridAlignment, AnotherSentencesTranscriptIsFlaggedOrRejected) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/audio/bbaf2n.flac");
  GridUtteranceId wrong = training_id("bbaf2n");
  wrong.transcript = "what time is it now please tell me";
  try {
    EXPECT_TRUE(load_aligned(wrong).timeline.low_confidence);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("s1/bbaf2n"), std::string::npos) << e.what();
  }
}

// ---- training from aligned phones ----

// The committed model was trained from this aligner's timelines: a unit's source times are a vocalic span of
// its utterance as aligned now (the word-alignment fallback would cut elsewhere).
TEST(DefaultModel, UnitsComeFromTheAlignedTimelines) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/audio");
  const UnitModel& model = default_model();
  std::map<std::string, std::vector<const Unit*>> by_utterance;
  for (const Unit& unit : model.units) by_utterance[unit.utterance].push_back(&unit);
  size_t checked = 0;
  for (auto it = by_utterance.begin(); it != by_utterance.end() && checked < 20; ++it) {
    const TrainingUtterance u = load_aligned(training_id(it->first));
    const std::vector<VocalicSpan> spans = vocalic_spans(u.timeline);
    for (const Unit* unit : it->second) {
      bool found = false;
      for (const VocalicSpan& span : spans)
        found |= span.phone == unit->phone && span.part == unit->phone_part &&
                 static_cast<float>(span.bounds[0]) == unit->start &&
                 static_cast<float>(span.duration(kVowelPart)) == unit->durations[kVowelPart];
      EXPECT_TRUE(found) << it->first << " " << unit->phone << " at " << unit->start;
      ++checked;
    }
  }
  EXPECT_GE(checked, 20u);
}

// The full retrain (about 1-2 minutes of alignment) is `scripts/train_default_model.sh --check`, which compares
// bytes with the committed model; here a deterministic subset shows the same property in seconds.
TEST(DefaultModel, RetrainingASubsetGivesIdenticalBytes) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/audio");
  std::vector<GridUtteranceId> subset;
  const auto ids = grid_utterances(grid_dir(), GridSplit::Training);
  for (size_t i = 0; i < ids.size(); i += 20) subset.push_back(ids[i]);
  std::vector<TrainingUtterance> a, b;
  for (const GridUtteranceId& id : subset) a.push_back(load_aligned(id));
  // The second time in the opposite order: no utterance's timeline may depend on what was aligned before.
  for (auto id = subset.rbegin(); id != subset.rend(); ++id) b.insert(b.begin(), load_aligned(*id));
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].timeline.segments, b[i].timeline.segments) << a[i].id;
    EXPECT_EQ(a[i].timeline.confidence, b[i].timeline.confidence) << a[i].id;
  }
  const std::string bytes = serialize_model(train_model(a));
  EXPECT_EQ(serialize_model(train_model(b)), bytes);
  EXPECT_NE(bytes, serialize_model(default_model()));  // a subset is not the whole split
}

// Every (group, vowel, group) key of the held-out sentences, as aligned, finds units: its own, or
// an explicit back-off (one side generalised, or the vowel alone).
TEST(DefaultModel, CoversTheValidationKeysOrBacksOffExplicitly) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/audio");
  const UnitModel& model = default_model();
  {
    const AlignedGridCorpus corpus = align_grid_corpus(grid_dir(), GridSplit::ValidationSentences);
    std::set<UnitKey> keys;
    std::map<int, size_t> spans_by_backoff, keys_by_backoff;
    std::string backed_off;
    for (const TrainingUtterance& u : corpus.utterances)
      for (const VocalicSpan& span : vocalic_spans(u.timeline)) {
        const UnitKey key{span.left, vowel_target(model, Language::English, span.phone, span.part), span.right};
        const UnitLookup found = find_units(model, key);
        ASSERT_NE(found.instances, nullptr) << key.text();
        EXPECT_FALSE(found.instances->units.empty()) << key.text();
        EXPECT_EQ(found.key.vowel, key.vowel);
        // The level says which sides were generalised.
        EXPECT_EQ(found.backoff, (found.key.left == kAnyContext) + (found.key.right == kAnyContext)) << key.text();
        ++spans_by_backoff[found.backoff];
        if (!keys.insert(key).second) continue;
        ++keys_by_backoff[found.backoff];
        if (found.backoff > 0) backed_off += " " + key.text() + " -> " + found.key.text();
      }
    const char* name = "validation sentences (s1)";
    std::cout << name << ": " << corpus.utterances.size() << " utterances, " << corpus.low_confidence.size()
              << " low-confidence; " << keys.size() << " distinct keys: " << keys_by_backoff[0] << " exact, "
              << keys_by_backoff[1] << " one side backed off, " << keys_by_backoff[2] << " vowel only; vowel spans: "
              << spans_by_backoff[0] << " exact, " << spans_by_backoff[1] << " one side, " << spans_by_backoff[2]
              << " vowel only\n  backed off:" << backed_off << "\n";
    // Same grammar, same words: nearly every vowel finds its own key.
    EXPECT_GT(spans_by_backoff[0], 9 * (spans_by_backoff[1] + spans_by_backoff[2]));
  }
}

}  // namespace
}  // namespace vocalip
