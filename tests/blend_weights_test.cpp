#include "synth/blend_weights.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "synth/band_matrix.h"
#include "synth/bilabial_closure.h"
#include "synth/lip_motion.h"

// The blend fit of eq. 2 on its own (hand-made trajectories and targets), its banded solver, and the closure's shape.
namespace vocalip {
namespace {

TEST(BandMatrix, CholeskySolvesBandedSystemsAndRejectsIndefiniteOnes) {
  const size_t n = 30, band = 4;
  SymmetricBandMatrix m(n, band);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i >= band ? i - band : 0; j <= i; ++j)
      m.at(i, j) =
          i == j ? 10.0 + static_cast<double>(i % 3) : 1.0 / (1.0 + static_cast<double>(i - j) + static_cast<double>(j % 2));
  std::vector<double> x(n);
  for (size_t i = 0; i < n; ++i) x[i] = std::sin(static_cast<double>(i));
  std::vector<double> rhs(n, 0.0);  // rhs = M x
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) {
      const size_t hi = std::max(i, j), lo = std::min(i, j);
      if (hi - lo <= band) rhs[i] += m.at(hi, lo) * x[j];
    }
  ASSERT_TRUE(cholesky_solve(m, rhs));
  for (size_t i = 0; i < n; ++i) EXPECT_NEAR(rhs[i], x[i], 1e-10);
  SymmetricBandMatrix indefinite(2, 1);
  indefinite.at(0, 0) = 1, indefinite.at(1, 0) = 2, indefinite.at(1, 1) = 1;
  std::vector<double> b = {1, 1};
  EXPECT_FALSE(cholesky_solve(indefinite, b));
}

// ---- eq. 2 on its own: weights made of known Gaussians are recovered ----

TEST(BlendWeights, FitReproducesATrajectoryMadeOfTargetGaussians) {
  const std::vector<BlendTarget> targets = {{"a", {0.2, 0.8}, {"a"}}, {"u", {-0.4, 0.2}, {"u"}}};
  const std::vector<BlendSegment> segments = {{0, 0.3, "sil"},       {0.3, 0.45, "a"}, {0.45, 0.5, "bilabial"}, {0.5, 0.7, "u"},
                                              {0.7, 0.8, "coronal"}, {0.8, 0.95, "a"}, {0.95, 1.5, "sil"}};
  struct Known {
    size_t target;
    double amplitude, centre, sigma;
  };
  // The lips close at the bilabial as the fit's closure gain closes them.
  const std::vector<Known> known = {{0, 0.9, 0.38, 0.05}, {1, 0.7, 0.6, 0.07}, {0, 0.5, 0.86, 0.04}};
  const PhoneSegment bilabial{0.45, 0.5, "B", ""};
  LipTrajectory x{0, kLipMotionRate, {}};
  for (int k = 0; k <= 150; ++k) {
    LipSample s;
    for (const Known& g : known) {
      const double w = g.amplitude * std::exp(-0.5 * std::pow((k / kLipMotionRate - g.centre) / g.sigma, 2));
      s.width += w * targets[g.target].shape.width, s.height += w * targets[g.target].shape.height;
    }
    const double closing = closure_factor(k / kLipMotionRate, bilabial, kClosureLeadSeconds);
    x.samples.push_back({s.width * closing, s.height * closing});
  }
  const BlendFit fit = fit_blend_weights(x, segments, targets, 100, 1.5);
  ASSERT_EQ(fit.weights.targets, (std::vector<std::string>{"a", "u"}));
  ASSERT_EQ(fit.weights.frames(), 151u);
  const LipTrajectory shown = reproduce_lips(fit.weights, targets);
  double squared = 0;
  for (size_t k = 0; k < shown.samples.size(); ++k)
    squared +=
        std::pow(shown.samples[k].height - x.samples[k].height, 2) + std::pow(shown.samples[k].width - x.samples[k].width, 2);
  EXPECT_LT(std::sqrt(squared / shown.samples.size()), 0.02);
  EXPECT_LT(shown.at(closure_centre(bilabial, kClosureLeadSeconds)).height,
            1e-6);  // closed where the bilabial's closure is centred
  // Each Gaussian stays in a segment of its own target, or in a consonant next to one (the consonants' own
  // Gaussians, and the vowels' reaching into them); none in a pause.
  for (const GaussianComponent& g : fit.components) {
    const std::string& own = targets[g.target].name;
    bool allowed = false;  // by a segment it is in (a centre on a boundary is in both)
    for (size_t i = 0; i < segments.size(); ++i) {
      if (g.centre < segments[i].start || g.centre > segments[i].end) continue;
      const bool next_to_own =
          (i > 0 && segments[i - 1].group == own) || (i + 1 < segments.size() && segments[i + 1].group == own);
      allowed = allowed || segments[i].group == own || (segments[i].group != "sil" && next_to_own);
    }
    EXPECT_TRUE(allowed) << own << " at " << g.centre;
    EXPECT_GE(g.sigma, BlendOptions{}.min_sigma - 1e-12);
    EXPECT_LE(g.sigma, BlendOptions{}.max_sigma + 1e-12);
    EXPECT_GE(g.amplitude, 0.0);
  }
}

TEST(BlendWeights, ConsonantsBetweenVowelsKeepTheMouthOpen) {
  // The lips hold "a" through a long "s t r" between two a's, as they do in speech. The vowels' own
  // Gaussians stay in their vowels and cannot hold it through the consonants; the consonants' Gaussian,
  // of the vowel they lead into, does.
  const std::vector<BlendTarget> targets = {{"a", {0.2, 0.8}, {"a"}}, {"i", {0.6, 0.3}, {"i"}}};
  const std::vector<BlendSegment> segments = {{0, 0.3, "sil"},       {0.3, 0.4, "a"},        {0.4, 0.6, "coronal"},
                                              {0.6, 0.7, "coronal"}, {0.7, 0.85, "rounded"}, {0.85, 0.95, "a"},
                                              {0.95, 1.4, "sil"}};
  LipTrajectory x{0, kLipMotionRate, {}};
  for (int k = 0; k <= 140; ++k) {
    const double t = k / kLipMotionRate;
    const double open = t < 0.3 || t > 0.95 ? 0.0 : 1.0;
    x.samples.push_back({0.2 * open, 0.8 * open});
  }
  BlendOptions coming_vowel_only, without;
  coming_vowel_only.consonant_targets = {};
  without.coarticulate_consonants = false;
  const BlendFit fit = fit_blend_weights(x, segments, targets, 100, 1.4, coming_vowel_only);
  const LipTrajectory shown = reproduce_lips(fit.weights, targets);
  const LipTrajectory without_them = reproduce_lips(fit_blend_weights(x, segments, targets, 100, 1.4, without).weights, targets);
  EXPECT_GT(shown.at(0.62).height, 0.72);         // of 0.8, in the middle of the consonants
  EXPECT_LT(without_them.at(0.62).height, 0.65);  // 0.60 when written
  // One Gaussian for the run of consonants, of the coming vowel's target: "i" stays out.
  size_t in_consonants = 0;
  for (const GaussianComponent& g : fit.components) in_consonants += g.centre > 0.4 && g.centre < 0.85;
  EXPECT_EQ(in_consonants, 1u);
  for (double w : fit.weights.weights[1]) EXPECT_EQ(w, 0.0);
}

TEST(BlendWeights, ConsonantsSpreadTheLipsWithTheSpreadShape) {
  // Between two a's the lips spread through "s t" (as wide as "i", half as open as "a"): the coming vowel's target
  // alone cannot show that width; the run's Gaussian of "i" (BlendOptions::consonant_targets) does, and its weight
  // stays off the vowels.
  const std::vector<BlendTarget> targets = {{"a", {0.2, 0.8}, {"a"}}, {"i", {0.6, 0.3}, {"i"}}, {"u", {-0.4, 0.2}, {"u"}}};
  const std::vector<BlendSegment> segments = {
      {0, 0.3, "sil"}, {0.3, 0.45, "a"}, {0.45, 0.65, "coronal"}, {0.65, 0.8, "a"}, {0.8, 1.2, "sil"}};
  LipTrajectory x{0, kLipMotionRate, {}};
  for (int k = 0; k <= 120; ++k) {
    const double t = k / kLipMotionRate;
    const bool vowel = (t >= 0.3 && t < 0.45) || (t >= 0.65 && t <= 0.8);
    x.samples.push_back(vowel ? LipSample{0.2, 0.8} : t >= 0.45 && t < 0.65 ? LipSample{0.6, 0.3} : LipSample{0, 0});
  }
  BlendOptions coming_vowel_only;
  coming_vowel_only.consonant_targets = {};
  const BlendFit fit = fit_blend_weights(x, segments, targets, 100, 1.2);
  const LipTrajectory shown = reproduce_lips(fit.weights, targets);
  const LipTrajectory vowel_only =
      reproduce_lips(fit_blend_weights(x, segments, targets, 100, 1.2, coming_vowel_only).weights, targets);
  EXPECT_GT(shown.at(0.55).width, 0.45);       // of 0.6
  EXPECT_LT(vowel_only.at(0.55).width, 0.25);  // an "a" as wide is twice as open
  EXPECT_GT(fit.weights.weights[1][55], 0.7);
  for (int frame : {37, 72}) EXPECT_GT(fit.weights.weights[0][frame], 3 * fit.weights.weights[1][frame]);  // vowels show "a"
  for (double w : fit.weights.weights[2]) EXPECT_LT(w, 0.1);  // nothing here is rounded
}

TEST(BlendWeights, ConsonantsAtAPauseOnlyLeadIntoTheirVowel) {
  // "s a" after silence and "a s" before it: the runs there get the vowel's Gaussian alone, not i's or u's (what
  // loud noise decoded as a fricative and a vowel would otherwise spread the mouth with); the run between the two
  // a's gets all three.
  const std::vector<BlendTarget> targets = {{"a", {0.2, 0.8}, {"a"}}, {"i", {0.6, 0.3}, {"i"}}, {"u", {-0.4, 0.2}, {"u"}}};
  const std::vector<BlendSegment> segments = {{0, 0.3, "sil"},        {0.3, 0.4, "coronal"}, {0.4, 0.55, "a"},
                                              {0.55, 0.7, "coronal"}, {0.7, 0.85, "a"},      {0.85, 0.95, "coronal"},
                                              {0.95, 1.4, "sil"}};
  LipTrajectory x{0, kLipMotionRate, std::vector<LipSample>(141, LipSample{0.3, 0.5})};
  const BlendFit fit = fit_blend_weights(x, segments, targets, 100, 1.4);
  std::map<std::string, std::vector<size_t>> in;
  for (const GaussianComponent& g : fit.components) {
    const char* where = g.centre <= 0.4                       ? "before"
                        : g.centre >= 0.85                    ? "after"
                        : g.centre >= 0.55 && g.centre <= 0.7 ? "between"
                                                              : "";
    in[where].push_back(g.target);
  }
  // Which targets (a vowel's own Gaussians may sit on its segment's edge, beside the run's).
  auto targets_in = [&](const char* where) {
    std::vector<size_t> t = in[where];
    std::sort(t.begin(), t.end());
    t.erase(std::unique(t.begin(), t.end()), t.end());
    return t;
  };
  EXPECT_EQ(targets_in("before"), std::vector<size_t>{0});
  EXPECT_EQ(targets_in("after"), std::vector<size_t>{0});
  EXPECT_EQ(targets_in("between"), (std::vector<size_t>{0, 1, 2}));
}

TEST(BlendWeights, ATargetWithoutAShapeGetsNoGaussians) {
  // A model that never saw a vowel has a zero shape for it: neither its vowels nor the consonants before
  // them get a Gaussian of it (there is nothing to show, and its fit would divide by zero).
  const std::vector<BlendTarget> targets = {{"a", {0.2, 0.8}, {"a"}}, {"o", {0, 0}, {"o"}}};
  const std::vector<BlendSegment> segments = {{0, 0.3, "sil"},         {0.3, 0.4, "coronal"}, {0.4, 0.55, "o"},
                                              {0.55, 0.65, "coronal"}, {0.65, 0.8, "a"},      {0.8, 1.2, "sil"}};
  LipTrajectory x{0, kLipMotionRate, std::vector<LipSample>(121, LipSample{0.1, 0.5})};
  const BlendFit fit = fit_blend_weights(x, segments, targets, 100, 1.2);
  for (const auto& track : fit.weights.weights)
    for (double w : track) ASSERT_TRUE(std::isfinite(w));
  for (const GaussianComponent& g : fit.components) EXPECT_EQ(g.target, 0u);
  for (double w : fit.weights.weights[1]) EXPECT_EQ(w, 0.0);
}

TEST(BlendWeights, BilabialClosureLeavesTargetsMadeForBilabialsOpen) {
  // A rig shape for p/b/m (lips pressed, corners in) keeps its weight where the vowels' weights must close.
  const std::vector<BlendTarget> targets = {{"a", {0.2, 0.8}, {"a"}}, {"press", {-0.5, 0.1}, {"bilabial"}}};
  const std::vector<BlendSegment> segments = {
      {0, 0.3, "sil"}, {0.3, 0.45, "a"}, {0.45, 0.55, "bilabial"}, {0.55, 0.7, "a"}, {0.7, 1.2, "sil"}};
  LipTrajectory x{0, kLipMotionRate, {}};
  for (int k = 0; k <= 120; ++k) {
    const double t = k / kLipMotionRate, press = 0.8 * std::exp(-0.5 * std::pow((t - 0.5) / 0.04, 2));
    x.samples.push_back({press * targets[1].shape.width, press * targets[1].shape.height});
  }
  const BlendFit fit = fit_blend_weights(x, segments, targets, 100, 1.2);
  EXPECT_NEAR(fit.weights.weights[1][50], 0.8, 0.05);
  const size_t closed = static_cast<size_t>(std::lround(closure_centre({0.45, 0.55, "B", ""}, kClosureLeadSeconds) * 100));
  EXPECT_EQ(fit.weights.weights[0][closed], 0.0);
}

TEST(BilabialClosure, IsCentredAheadOfTheSegmentsMiddleButNeverBeforeItsStart) {
  // GRID's measured lips are shut about 30 ms before the middle of an aligned p/b/m (lip_motion.h).
  const PhoneSegment long_m{1.0, 1.12, "M", ""}, short_p{2.0, 2.04, "P", ""};
  EXPECT_NEAR(closure_centre(long_m, kClosureLeadSeconds), 1.06 - kClosureLeadSeconds, 1e-12);
  EXPECT_EQ(closure_centre(short_p, kClosureLeadSeconds), 2.0);
  // Shut over half the segment around there, open again within the ramp: closed 30 ms before the middle of the M,
  // already opening at its end, and fully open a ramp beyond.
  EXPECT_NEAR(closure_factor(1.06 - kClosureLeadSeconds, long_m, kClosureLeadSeconds), 0.0, 1e-9);
  EXPECT_NEAR(closure_factor(1.0, long_m, kClosureLeadSeconds), 0.0, 1e-9);
  EXPECT_GT(closure_factor(1.12, long_m, kClosureLeadSeconds), 0.3);
  EXPECT_NEAR(closure_factor(1.03 + 0.03 + kClosureRampSeconds, long_m, kClosureLeadSeconds), 1.0, 1e-9);
  EXPECT_NEAR(closure_factor(2.0 - kMinClosedSeconds / 2, short_p, kClosureLeadSeconds), 0.0, 1e-9);
}

}  // namespace
}  // namespace vocalip
