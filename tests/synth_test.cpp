#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <thread>

#include "core/error.h"
#include "model/default_model.h"
#include "phones/phone_set.h"
#include "synth/synthesize.h"
#include "synth/unit_scales.h"
#include "test_support.h"
#include "training/grid_corpus.h"
#include "training/train.h"

namespace vocalip {
namespace {

using ::vocalip::testing::error_of;

// ---- a small hand-made model: every vowel target has two instances (a strong and a weak opening) that
// rise from closed to the target and fall back, under the back-off key (*, v, *) ----

const std::vector<std::pair<std::string, LipPoint>> kShapes = {
    {"a", {0.2f, 0.8f}}, {"i", {0.4f, 0.4f}}, {"u", {-0.4f, 0.2f}}, {"e", {0.3f, 0.6f}}, {"o", {-0.3f, 0.5f}}};

Unit made_unit(const std::string& vowel, LipPoint peak, float strength) {
  Unit unit;
  unit.key = {kAnyContext, vowel, kAnyContext};
  unit.phone = vowel == "a" ? "AA" : vowel == "i" ? "IY" : vowel == "u" ? "UW" : vowel == "e" ? "EH" : "AO";
  unit.durations = {0.08f, 0.12f, 0.08f};
  const std::array<int, 3> samples = {4, 6, 4};
  for (int part = 0; part < 3; ++part)
    for (int k = 0; k < samples[part]; ++k) {
      const float u = static_cast<float>(k) / static_cast<float>(samples[part] - 1);
      const float level = part == kLeftPart ? u : part == kVowelPart ? 1.0f : 1.0f - u;
      unit.parts[part].push_back({strength * level * peak.width, strength * level * peak.height});
    }
  return unit;
}

UnitModel made_model() {
  UnitModel model;
  model.samples_per_part = {4, 6, 4};
  model.speakers.push_back({"made", 0.9f, 0.04f, 0.1f, 0.15f, 1, 10, 10, {}});
  for (const auto& [name, shape] : kShapes) {
    model.targets.push_back({name, shape, 10});
    KeyInstances instances;
    for (float strength : {1.0f, 0.6f}) {
      instances.units.push_back(static_cast<uint32_t>(model.units.size()));
      model.units.push_back(made_unit(name, shape, strength));
    }
    instances.pool = 2;
    model.instances[{kAnyContext, name, kAnyContext}] = instances;
  }
  return model;
}

Timeline timeline_of(const std::vector<std::tuple<double, double, std::string>>& phones, Language language = Language::English) {
  Timeline t;
  t.language = language;
  for (const auto& [start, end, phone] : phones) t.segments.push_back({start, end, phone, phone == kPause ? "" : "w"});
  return t;
}

// "sil B IH N sil M AA P sil" with a long middle pause.
Timeline pause_timeline() {
  return timeline_of({{0, 0.5, "sil"}, {0.5, 0.58, "B"}, {0.58, 0.7, "IH"}, {0.7, 0.78, "N"}, {0.78, 2.8, "sil"},
                      {2.8, 2.88, "M"}, {2.88, 3.05, "AA"}, {3.05, 3.12, "P"}, {3.12, 3.6, "sil"}});
}

// ---- GRID: a model from a few dozen s1 training utterances, and held-out sentences to synthesise ----

const UnitModel& grid_model() {
  static const UnitModel model = [] {
    const auto grid = testing::shared_data() / "grid";
    std::vector<TrainingUtterance> corpus;
    const auto ids = grid_utterances(grid, GridSplit::Training);
    for (size_t i = 0; i < ids.size(); i += 20) corpus.push_back(load_grid_utterance(grid, ids[i]));
    return train_model(corpus);
  }();
  return model;
}

std::vector<Timeline> held_out_timelines(size_t count) {
  const auto grid = testing::shared_data() / "grid";
  std::vector<Timeline> out;
  const auto ids = grid_utterances(grid, GridSplit::ValidationSentences);
  for (size_t i = 0; i < ids.size() && out.size() < count; i += ids.size() / count)
    out.push_back(load_grid_utterance(grid, ids[i]).timeline);
  return out;
}

void expect_finite_and_bounded(const SynthesisResult& r) {
  for (const auto& track : r.weights.weights)
    for (double w : track) {
      ASSERT_TRUE(std::isfinite(w));
      ASSERT_GE(w, 0.0);
      ASSERT_LE(w, 1.0);
    }
  for (const LipTrajectory* t : {&r.motion.trajectory, &r.lip, &r.reproduction})
    for (const LipSample& s : t->samples) ASSERT_TRUE(std::isfinite(s.width) && std::isfinite(s.height));
}

// The fastest the lips open or close in the GRID tracks is about 10 model units per second; the bound
// leaves room for the faster enforced closures and the narrowest Gaussians, but not for a jump.
constexpr double kMaxSpeed = 30;

void expect_continuous(const SynthesisResult& r) {
  const double step = 1 / r.weights.fps;
  for (size_t n = 0; n < r.weights.weights.size(); ++n)
    for (size_t k = 1; k < r.weights.frames(); ++k)
      ASSERT_LE(std::abs(r.weights.weights[n][k] - r.weights.weights[n][k - 1]), kMaxSpeed * step)
          << r.weights.targets[n] << " frame " << k;
  const auto& x = r.motion.trajectory.samples;
  for (size_t k = 1; k < x.size(); ++k) {
    ASSERT_LE(std::abs(x[k].height - x[k - 1].height), kMaxSpeed / kLipMotionRate) << "sample " << k;
    ASSERT_LE(std::abs(x[k].width - x[k - 1].width), kMaxSpeed / kLipMotionRate) << "sample " << k;
  }
}

// At every p/b/m the estimated height reaches the closed level of measured lips, and the height the weights
// show reaches the closed level of a rig.
void expect_closures(const Timeline& timeline, const SynthesisResult& r) {
  const double closed_height = LipMotionOptions{}.closed_height;
  const double rig_closed_height = 0.05;  // a rig's mouth reads as closed only where its vowel weights are near 0
  for (size_t s = 0; s < timeline.segments.size(); ++s) {
    if (lip_group(timeline, s) != "bilabial") continue;
    const PhoneSegment& seg = timeline.segments[s];
    double estimated = 1e9, shown = 1e9;
    for (size_t k = 0; k < r.motion.trajectory.samples.size(); ++k)
      if (std::abs(r.motion.trajectory.time(k) - (seg.start + seg.end) / 2) <= (seg.end - seg.start) / 2)
        estimated = std::min(estimated, r.motion.trajectory.samples[k].height);
    const double tolerance = 1 / r.weights.fps;
    for (size_t k = 0; k < r.reproduction.samples.size(); ++k) {
      const double t = r.reproduction.time(k);
      if (t >= seg.start - tolerance && t <= seg.end + tolerance) shown = std::min(shown, r.reproduction.samples[k].height);
    }
    EXPECT_LE(estimated, closed_height) << seg.phone << " at " << seg.start;
    EXPECT_LE(shown, rig_closed_height) << seg.phone << " at " << seg.start;
  }
}

// ---- the scale problem of eq. 1 ----

ScaleProblem chain_problem(size_t units) {
  ScaleProblem p;
  p.prior = 0.05;
  for (size_t i = 0; i + 1 < units; ++i) {
    const double v = static_cast<double>(i);
    p.self_left.push_back(0.02 + 0.01 * std::sin(v));
    p.self_right.push_back(0.03 + 0.01 * std::cos(1.3 * v));
    p.cross.push_back(0.015 + 0.01 * std::sin(2.1 * v));
  }
  return p;
}

TEST(UnitScales, ExactSolveIsTheMinimum) {
  const ScaleProblem p = chain_problem(40);
  const std::vector<double> a = solve_scales_exact(p);
  const double best = scale_cost(p, a);
  for (size_t i = 0; i < a.size(); i += 7)
    for (double delta : {-1e-3, 1e-3}) {
      std::vector<double> moved = a;
      moved[i] += delta;
      EXPECT_GT(scale_cost(p, moved), best);
    }
  // Without overlaps, the prior alone holds every scale at 1.
  ScaleProblem apart = p;
  std::fill(apart.self_left.begin(), apart.self_left.end(), 0.0);
  std::fill(apart.self_right.begin(), apart.self_right.end(), 0.0);
  std::fill(apart.cross.begin(), apart.cross.end(), 0.0);
  for (double s : solve_scales_exact(apart)) EXPECT_DOUBLE_EQ(s, 1.0);
}

TEST(UnitScales, GradientDescentConvergesToTheExactSolve) {
  const ScaleProblem p = chain_problem(60);
  const std::vector<double> exact = solve_scales_exact(p);
  const std::vector<double> descent = solve_scales_gradient_descent(p);
  ASSERT_EQ(exact.size(), descent.size());
  for (size_t i = 0; i < exact.size(); ++i) EXPECT_NEAR(descent[i], exact[i], 1e-6) << i;
  EXPECT_NEAR(scale_cost(p, descent), scale_cost(p, exact), 1e-12);
  // A single unit: only the prior.
  EXPECT_EQ(solve_scales_exact(ScaleProblem{0.1, {}, {}, {}}), std::vector<double>{1.0});
}

// ---- the whole stage on the hand-made model ----

// Unit selection prefers instances typical of their key: three alike and one that hardly opens, the odd one of
// the requested phone (no target cost without typicality), the others of another phone of the same target.
TEST(LipMotion, TypicalityCostPrefersTheInstancesTypicalOfTheKey) {
  UnitModel model = made_model();
  KeyInstances& a = model.instances.at({kAnyContext, "a", kAnyContext});
  a.units.clear();
  for (float strength : {1.0f, 0.95f, 1.05f, 0.2f}) {
    Unit unit = made_unit("a", kShapes[0].second, strength);
    unit.phone = strength == 0.2f ? "AA" : "AH";
    a.units.push_back(static_cast<uint32_t>(model.units.size()));
    model.units.push_back(unit);
  }
  const uint32_t odd = a.units.back();
  const Timeline timeline = timeline_of({{0, 0.5, "sil"}, {0.5, 0.58, "B"}, {0.58, 0.7, "AA"}, {0.7, 0.78, "P"}, {0.78, 1.3, "sil"}});
  // A phone mismatch that costs less than the odd one's distance from the others (it hardly opens: about 0.25).
  LipMotionOptions with;
  with.phone_mismatch_cost = 0.01;
  LipMotionOptions without = with;
  without.typicality_cost = 0;
  EXPECT_EQ(estimate_lip_motion(timeline, model, without).units.at(0).unit, odd);
  EXPECT_NE(estimate_lip_motion(timeline, model, with).units.at(0).unit, odd);
  EXPECT_GT(LipMotionOptions{}.typicality_cost, 0);
}

// Each vowel has a strong (1.0) and a weak (0.6) opening that fit the same: at the selection temperature the
// vowel plays their mean, without it the one of least E.
TEST(LipMotion, SelectionTemperaturePlaysTheMeanOfTheCandidates) {
  const UnitModel model = made_model();
  const Timeline timeline = timeline_of({{0, 0.5, "sil"}, {0.5, 0.58, "B"}, {0.58, 0.7, "AA"}, {0.7, 0.78, "P"}, {0.78, 1.3, "sil"}});
  LipMotionOptions hard;
  hard.selection_temperature = 0, hard.typicality_cost = 0, hard.enforce_bilabial_closure = false, hard.max_speed = 0;
  LipMotionOptions soft = hard;
  soft.selection_temperature = 1e3;  // far above any difference of E here: both candidates count alike
  const double peak = kShapes[0].second.height, middle = 0.64;
  const LipMotion least = estimate_lip_motion(timeline, model, hard), mean = estimate_lip_motion(timeline, model, soft);
  const double strength = least.units.at(0).unit == model.instances.at({kAnyContext, "a", kAnyContext}).units[0] ? 1.0 : 0.6;
  EXPECT_NEAR(least.trajectory.at(middle).height, strength * peak * least.units[0].scale, 1e-6);
  EXPECT_NEAR(mean.trajectory.at(middle).height, 0.8 * peak * mean.units[0].scale, 1e-6);
  EXPECT_EQ(mean.units[0].unit, least.units[0].unit);  // the placed unit is still the least-E one
  EXPECT_GT(LipMotionOptions{}.selection_temperature, 0);
}

TEST(Synthesis, WeightsAreBoundedContinuousAndCloseAtBilabials) {
  const UnitModel model = made_model();
  const Timeline t = pause_timeline();
  const SynthesisResult r = synthesize(t, model);
  expect_finite_and_bounded(r);
  expect_continuous(r);
  expect_closures(t, r);
  EXPECT_EQ(r.weights.targets, (std::vector<std::string>{"a", "i", "u", "e", "o"}));
  EXPECT_EQ(r.weights.frames(), static_cast<size_t>(3.6 * 30) + 1);
  EXPECT_EQ(r.lip.samples.size(), r.weights.frames());
  EXPECT_EQ(r.motion.units.size(), 2u);
}

TEST(Synthesis, LongPausesAreNeutralAndTheVowelsOpen) {
  const UnitModel model = made_model();
  const SynthesisResult r = synthesize(pause_timeline(), model);
  for (double t : {1.3, 1.8, 2.2}) {  // well inside the 2 s pause
    EXPECT_NEAR(r.motion.trajectory.at(t).height, 0, 1e-9) << t;
    EXPECT_NEAR(r.motion.trajectory.at(t).width, 0, 1e-9) << t;
    const size_t frame = static_cast<size_t>(std::lround(t * 30));
    for (const auto& track : r.weights.weights) EXPECT_LT(track[frame], 0.01) << t;
  }
  EXPECT_GT(r.motion.trajectory.at(0.64).height, 0.2);  // IH
  EXPECT_GT(r.motion.trajectory.at(2.96).height, 0.4);  // AA
  const size_t aa_frame = static_cast<size_t>(std::lround(2.96 * 30));
  const auto& a = r.weights.weights[0];
  EXPECT_GT(a[aa_frame], 0.3);
  EXPECT_EQ(*std::max_element(r.weights.weights[0].begin(), r.weights.weights[0].begin() + 60), 0.0);  // no a in "bin"
}

TEST(Synthesis, ShortLeadingAndTrailingPausesStartAndEndAtRest) {
  // A clip opens and closes on the rest mouth even when speech starts 0.1 s in (the lips still anticipate the
  // first vowel within the pause) and the vowel's Gaussians reach further than the pause is long.
  const UnitModel model = made_model();
  const Timeline t = timeline_of({{0, 0.1, "sil"}, {0.1, 0.45, "AA"}, {0.45, 0.55, "T"}, {0.55, 0.95, "AA"}, {0.95, 1.05, "sil"}});
  const SynthesisResult r = synthesize(t, model);
  expect_finite_and_bounded(r);
  expect_continuous(r);
  EXPECT_NEAR(r.motion.trajectory.at(0).height, 0, 1e-9);
  EXPECT_NEAR(r.motion.trajectory.at(1.05).height, 0, 1e-9);
  for (const auto& track : r.weights.weights) {
    EXPECT_EQ(track.front(), 0.0);
    EXPECT_EQ(track.back(), 0.0);
  }
  EXPECT_GT(r.weights.weights[0][static_cast<size_t>(std::lround(0.3 * 30))], 0.3);  // the AA opens

  // A window cut from a stream is not at rest at its edges: the speech goes on beyond them.
  SynthesisOptions window;
  window.motion.rest_at_start = window.blend.rest_at_start = false;
  window.motion.rest_at_end = window.blend.rest_at_end = false;
  const SynthesisResult cut = synthesize(t, model, window);
  expect_finite_and_bounded(cut);
  EXPECT_GT(cut.weights.weights[0].front(), 0.05);
}

TEST(Synthesis, VeryShortAndVeryLongVowelsStayFiniteAndALongVowelHolds) {
  const UnitModel model = made_model();
  const Timeline t = timeline_of({{0, 0.3, "sil"}, {0.3, 0.31, "AA"}, {0.31, 0.4, "T"}, {0.4, 2.4, "AA"}, {2.4, 2.5, "T"}, {2.5, 3, "sil"}});
  const SynthesisResult r = synthesize(t, model);
  expect_finite_and_bounded(r);
  expect_continuous(r);
  for (double time : {0.8, 1.4, 2.0}) EXPECT_GT(r.motion.trajectory.at(time).height, 0.4) << time;  // held, not relaxed
}

TEST(Synthesis, ShortVowelsAtTheStartKeepTheirCrossFadeInRange) {
  // A cross-fade is at least min_overlap long; between two short vowels at the very start of a timeline (a
  // streaming window cut mid-speech, recognised phones) it reaches before the first unit's start, where that
  // unit was once not warped: a heap read out of bounds (AddressSanitizer; the suite runs under it in CI).
  const UnitModel model = made_model();
  const Timeline t = timeline_of({{0, 0.01, "EH"}, {0.01, 0.05, "IH"}, {0.05, 0.2, "B"}, {0.2, 0.4, "AY"}, {0.4, 1.0, "sil"}});
  const SynthesisResult r = synthesize(t, model);
  expect_finite_and_bounded(r);
  expect_continuous(r);
}

TEST(Synthesis, VowelToVowelTransitionsBlendBothTargets) {
  const UnitModel model = made_model();
  // Japanese "ai": a then i with no consonant; English AY is a diphthong split the same way.
  for (const Timeline& t : {timeline_of({{0, 0.3, "sil"}, {0.3, 0.5, "a"}, {0.5, 0.7, "i"}, {0.7, 1.2, "sil"}}, Language::Japanese),
                            timeline_of({{0, 0.3, "sil"}, {0.3, 0.7, "AY"}, {0.7, 1.2, "sil"}})}) {
    const SynthesisResult r = synthesize(t, model);
    expect_finite_and_bounded(r);
    expect_continuous(r);
    ASSERT_EQ(r.motion.units.size(), 2u);
    EXPECT_EQ(r.motion.units[0].key.right, kVowelContext);
    EXPECT_EQ(r.motion.units[1].key.left, kVowelContext);
    const auto& a = r.weights.weights[0];
    const auto& i = r.weights.weights[1];
    EXPECT_GT(a[12], i[12]);  // 0.4 s: in a
    EXPECT_GT(i[18], a[18]);  // 0.6 s: in i
  }
}

TEST(Synthesis, ExtraTargetsSitOnlyInTheirGroups) {
  const UnitModel model = made_model();
  SynthesisOptions options;
  options.extra_targets = {{"fv", {-0.1, 0.1}, {"labiodental"}}};
  const Timeline t = timeline_of({{0, 0.5, "sil"}, {0.5, 0.7, "AA"}, {0.7, 0.8, "F"}, {0.8, 1.0, "AA"}, {1.0, 1.4, "T"}, {1.4, 1.6, "AA"}, {1.6, 2.2, "sil"}});
  const SynthesisResult r = synthesize(t, model, options);
  ASSERT_EQ(r.weights.targets.back(), "fv");
  expect_finite_and_bounded(r);
  const auto& fv = r.weights.weights.back();
  for (size_t k = 0; k < fv.size(); ++k) {
    const double time = static_cast<double>(k) / 30;
    const double reach = 4 * BlendOptions{}.max_sigma;  // Gaussians reach 4 sigma at most
    if (time < 0.7 - reach || time > 0.8 + reach) EXPECT_EQ(fv[k], 0.0) << time;
  }
  EXPECT_EQ(r.targets.back().name, "fv");
}

TEST(Synthesis, GradientDescentReachesTheExactSolveInSynthesis) {
  const UnitModel model = made_model();
  const Timeline t = timeline_of({{0, 0.2, "sil"}, {0.2, 0.3, "B"}, {0.3, 0.45, "AA"}, {0.45, 0.5, "T"}, {0.5, 0.7, "IY"},
                                  {0.7, 0.78, "M"}, {0.78, 0.9, "UW"}, {0.9, 1.3, "sil"}});
  LipMotionOptions descent;
  descent.solver = ScaleSolver::GradientDescent;
  const LipMotion exact = estimate_lip_motion(t, model), slow = estimate_lip_motion(t, model, descent);
  ASSERT_EQ(exact.units.size(), slow.units.size());
  for (size_t i = 0; i < exact.units.size(); ++i) {
    EXPECT_EQ(exact.units[i].unit, slow.units[i].unit);
    EXPECT_NEAR(exact.units[i].scale, slow.units[i].scale, 1e-6);
  }
  EXPECT_NEAR(exact.cost, slow.cost, 1e-9);
  EXPECT_GT(exact.cost, 0.0);
}

TEST(Synthesis, BadInputIsAClearError) {
  const UnitModel model = made_model();
  EXPECT_NE(error_of([&] { synthesize(Timeline{}, model); }).find("empty"), std::string::npos);
  EXPECT_NE(error_of([&] { synthesize(timeline_of({{0, 0.5, "sil"}, {0.5, 0.6, "T"}, {0.6, 1, "sil"}}), model); }).find("no vowel"), std::string::npos);
  EXPECT_NE(error_of([&] { synthesize(timeline_of({{0, 0.5, "sil"}, {0.5, 0.6, "QQ"}, {0.6, 0.8, "AA"}}), model); }).find("unknown phone 'QQ'"), std::string::npos);
  EXPECT_NE(error_of([&] { synthesize(timeline_of({{0, 0.5, "sil"}, {0.4, 0.6, "AA"}}), model); }).find("must not overlap"), std::string::npos);
  EXPECT_NE(error_of([&] { synthesize(timeline_of({{0.5, 0.7, "AA"}, {0, 0.5, "sil"}}), model); }).find("sorted"), std::string::npos);
  EXPECT_NE(error_of([&] { synthesize(timeline_of({{0, 0.5, "sil"}, {0.5, 0.5, "AA"}}), model); }).find("does not end after it starts"), std::string::npos);
  EXPECT_NE(error_of([&] { synthesize(timeline_of({{0, std::nan(""), "AA"}}), model); }).find("invalid time"), std::string::npos);
  for (double fps : {0.0, 0.5, 241.0, std::nan("")}) {
    SynthesisOptions options;
    options.fps = fps;
    EXPECT_NE(error_of([&] { synthesize(pause_timeline(), model, options); }).find("fps from 1 to 240"), std::string::npos) << fps;
  }
  SynthesisOptions bad_target;
  bad_target.extra_targets = {{"closed", {0, 0}, {"lips"}}};
  EXPECT_NE(error_of([&] { synthesize(pause_timeline(), model, bad_target); }).find("unknown lip group 'lips'"), std::string::npos);
  bad_target.extra_targets = {{"a", {0, 0}, {"bilabial"}}};
  EXPECT_NE(error_of([&] { synthesize(pause_timeline(), model, bad_target); }).find("name of its own"), std::string::npos);
  UnitModel no_o = model;
  no_o.instances.erase({kAnyContext, "o", kAnyContext});
  EXPECT_NE(error_of([&] { synthesize(timeline_of({{0, 0.5, "sil"}, {0.5, 0.7, "AO"}}), no_o); }).find("no unit for the vowel target 'o'"), std::string::npos);
  // Lowest and highest frame rates work.
  for (double fps : {kMinFps, kMaxFps}) {
    SynthesisOptions options;
    options.fps = fps;
    expect_finite_and_bounded(synthesize(pause_timeline(), model, options));
  }
}

// ---- the default model on random timelines: the properties hold for whatever a user's labels say ----

// Phones of the language's set at random, words of 1-6 phones (one a vowel) between pauses of 10 ms to 1.5 s; phones
// last 10 ms (shorter than the aligner's shortest, 30 ms, as other labellers' can be) to 400 ms, a few of them
// held up to 1.5 s.
Timeline random_timeline(std::mt19937& rng, Language language) {
  const std::vector<PhoneInfo>& phones = phone_set(language).phones();
  std::uniform_int_distribution<size_t> pick(0, phones.size() - 1), word_length(1, 6);
  std::uniform_real_distribution<double> length(0.01, 0.4), pause(0.01, 1.5), chance(0, 1);
  Timeline t;
  t.language = language;
  double time = 0;
  auto add = [&](double seconds, const std::string& phone) {
    t.segments.push_back({time, time + seconds, phone, phone == kPause ? "" : "w"});
    time += seconds;
  };
  add(pause(rng), kPause);
  for (int word = 0; word < 6; ++word) {
    const size_t count = word_length(rng), vowel = std::uniform_int_distribution<size_t>(0, count - 1)(rng);
    for (size_t k = 0; k < count; ++k) {  // a vowel somewhere in every word
      std::string phone;
      while (phone.empty() || phone == kPause || (k == vowel && phone_set(language).at(phone).kind != PhoneKind::Vowel)) phone = phones[pick(rng)].name;
      add(chance(rng) < 0.05 ? 1.5 * chance(rng) + 0.03 : length(rng), phone);
    }
    add(pause(rng), kPause);
  }
  return t;
}

TEST(Synthesis, AVeryShortBilabialStillClosesOnAFrame) {
  // A 10 ms P between two vowels: its closure lasts kMinClosedSeconds, so a 24 or 30 fps frame shows it.
  const Timeline t = timeline_of({{0, 0.4, "sil"}, {0.4, 0.6, "AA"}, {0.6, 0.61, "P"}, {0.61, 0.8, "AA"}, {0.8, 1.3, "sil"}});
  for (double fps : {24.0, 30.0, 60.0}) {
    SynthesisOptions options;
    options.fps = fps;
    SCOPED_TRACE(fps);
    expect_closures(t, synthesize(t, default_model(), options));
  }
}

// Found a unit warped onto a 53 ms vowel that moved the width 0.34 in 10 ms (LipMotionOptions::max_speed), and
// a 10 ms P whose 5 ms closure fell between 30 fps frames (kMinClosedSeconds).
TEST(Synthesis, RandomTimelinesKeepEveryPropertyWithTheDefaultModel) {
  std::mt19937 rng(2013);
  for (int n = 0; n < 300; ++n) {
    const Language language = n % 3 == 2 ? Language::Japanese : Language::English;
    const Timeline t = random_timeline(rng, language);
    SCOPED_TRACE("timeline " + std::to_string(n));
    const SynthesisResult r = synthesize(t, default_model());
    expect_finite_and_bounded(r);
    expect_continuous(r);
    expect_closures(t, r);
    // It starts and ends on a pause, so the mouth is at rest on the first and last sample, and on the first
    // and last frame where that frame falls in the pause (a trailing pause can be shorter than a frame).
    const bool last_frame_in_pause = static_cast<double>(r.weights.frames() - 1) / r.weights.fps >= t.segments.back().start;
    for (const auto& track : r.weights.weights) {
      EXPECT_EQ(track.front(), 0.0);
      if (last_frame_in_pause) EXPECT_EQ(track.back(), 0.0);
    }
    EXPECT_NEAR(r.motion.trajectory.samples.front().height, 0, 1e-9);
    EXPECT_NEAR(r.motion.trajectory.samples.back().height, 0, 1e-9);
    EXPECT_NEAR(r.motion.trajectory.samples.front().width, 0, 1e-9);
    EXPECT_NEAR(r.motion.trajectory.samples.back().width, 0, 1e-9);
    ASSERT_FALSE(HasFailure());
  }
}

// ---- on real lips: a model from GRID s1, held-out sentences ----

TEST(GridSynthesis, HeldOutSentencesGivePlausibleAnimation) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/lips");
  const UnitModel& model = grid_model();
  for (const Timeline& t : held_out_timelines(8)) {
    const SynthesisResult r = synthesize(t, model);
    expect_finite_and_bounded(r);
    expect_continuous(r);
    expect_closures(t, r);
    // The mouth opens for speech: every vowel's peak height is clearly above the neutral.
    for (const PlacedUnit& u : r.motion.units) {
      double peak = -1;
      for (double time = u.span.bounds[1]; time <= u.span.bounds[2]; time += 0.01) peak = std::max(peak, r.motion.trajectory.at(time).height);
      EXPECT_GT(peak, 0.1) << u.span.phone << " at " << u.span.bounds[1];
    }
  }
}

TEST(GridSynthesis, IdenticalInputGivesIdenticalOutputOnAnyThread) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/lips");
  const UnitModel& model = grid_model();
  const std::vector<Timeline> timelines = held_out_timelines(4);
  std::vector<SynthesisResult> first;
  for (const Timeline& t : timelines) first.push_back(synthesize(t, model));
  std::vector<std::vector<SynthesisResult>> threaded(4);
  std::vector<std::thread> threads;
  for (auto& out : threaded)
    threads.emplace_back([&] {
      for (const Timeline& t : timelines) out.push_back(synthesize(t, model));
    });
  for (auto& thread : threads) thread.join();
  for (const auto& results : threaded)
    for (size_t i = 0; i < timelines.size(); ++i) {
      EXPECT_EQ(results[i].weights, first[i].weights);
      EXPECT_EQ(results[i].motion.trajectory, first[i].motion.trajectory);
      EXPECT_EQ(results[i].reproduction, first[i].reproduction);
    }
}

TEST(GridSynthesis, GradientDescentMatchesTheExactSolveOnRealUnits) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/lips");
  LipMotionOptions descent;
  descent.solver = ScaleSolver::GradientDescent;
  for (const Timeline& t : held_out_timelines(3)) {
    const LipMotion exact = estimate_lip_motion(t, grid_model()), slow = estimate_lip_motion(t, grid_model(), descent);
    ASSERT_EQ(exact.units.size(), slow.units.size());
    for (size_t i = 0; i < exact.units.size(); ++i) EXPECT_NEAR(exact.units[i].scale, slow.units[i].scale, 1e-6);
    EXPECT_NEAR(exact.cost, slow.cost, 1e-9 * std::max(1.0, exact.cost));
  }
}

TEST(GridSynthesis, UnitSelectionLowersTheCostOverTheFirstInstance) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/lips");
  LipMotionOptions first;
  first.selection = UnitSelection::FirstInstance;
  for (const Timeline& t : held_out_timelines(3))
    EXPECT_LT(estimate_lip_motion(t, grid_model()).cost, estimate_lip_motion(t, grid_model(), first).cost);
}

}  // namespace
}  // namespace vocalip
