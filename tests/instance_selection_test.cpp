#include "synth/instance_selection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace vocalip {
namespace {

// A chain of spans with 1-3 candidates each and random (positive semi-definite per pair) join terms, some spans
// not overlapping their neighbour.
SelectionProblem random_problem(std::mt19937& random, size_t spans) {
  std::uniform_real_distribution<double> unit(0, 1);
  std::uniform_int_distribution<size_t> count(1, 3);
  SelectionProblem p;
  for (size_t i = 0; i < spans; ++i) {
    p.counts.push_back(count(random));
    p.target_costs.emplace_back();
    for (size_t c = 0; c < p.counts[i]; ++c) p.target_costs[i].push_back(0.05 * unit(random));
  }
  for (size_t i = 0; i + 1 < spans; ++i) {
    OverlapTerms terms;
    if (unit(random) < 0.8) {
      // Each candidate a vector in the plane; P, Q, R its inner products, as eq. 1's integrals are.
      std::vector<std::pair<double, double>> left, right;
      for (size_t c = 0; c < p.counts[i]; ++c) left.push_back({unit(random), unit(random)});
      for (size_t d = 0; d < p.counts[i + 1]; ++d) right.push_back({unit(random), unit(random)});
      for (auto [x, y] : left) terms.self_left.push_back(0.1 * (x * x + y * y));
      for (auto [x, y] : right) terms.self_right.push_back(0.1 * (x * x + y * y));
      for (auto [x, y] : left)
        for (auto [u, v] : right) terms.cross.push_back(0.1 * (x * u + y * v));
    }
    p.terms.push_back(terms);
  }
  return p;
}

// E of one choice: target costs plus join costs.
double energy(const SelectionProblem& p, const std::vector<size_t>& choice, const std::vector<double>& scales) {
  double e = 0;
  for (size_t i = 0; i < choice.size(); ++i) e += p.target_costs[i][choice[i]];
  for (size_t i = 0; i + 1 < choice.size(); ++i) e += pair_cost(p, i, choice[i], choice[i + 1], scales[i], scales[i + 1]);
  return e;
}

// Every choice of the chain, in order.
template <typename F>
void for_each_choice(const SelectionProblem& p, F&& visit) {
  std::vector<size_t> choice(p.counts.size(), 0);
  while (true) {
    visit(choice);
    size_t i = 0;
    while (i < choice.size() && ++choice[i] == p.counts[i]) choice[i++] = 0;
    if (i == choice.size()) return;
  }
}

TEST(InstanceSelection, ViterbiFindsTheChoiceOfLeastEnergy) {
  std::mt19937 random(7);
  for (int trial = 0; trial < 50; ++trial) {
    const SelectionProblem p = random_problem(random, 1 + trial % 6);
    const std::vector<double> scales(p.counts.size(), 0.9 + 0.01 * trial);
    double least = std::numeric_limits<double>::infinity();
    for_each_choice(p, [&](const std::vector<size_t>& c) { least = std::min(least, energy(p, c, scales)); });
    EXPECT_NEAR(energy(p, best_instances(p, scales), scales), least, 1e-12) << trial;
  }
}

TEST(InstanceSelection, MarginalsAreThoseOfTheBoltzmannDistributionOverAllChoices) {
  std::mt19937 random(11);
  for (int trial = 0; trial < 50; ++trial) {
    const SelectionProblem p = random_problem(random, 1 + trial % 6);
    const std::vector<double> scales(p.counts.size(), 1.1);
    const double temperature = trial % 2 ? 0.03 : 0.3;
    std::vector<std::vector<double>> expected(p.counts.size());
    for (size_t i = 0; i < p.counts.size(); ++i) expected[i].assign(p.counts[i], 0);
    double total = 0;
    for_each_choice(p, [&](const std::vector<size_t>& c) {
      const double w = std::exp(-energy(p, c, scales) / temperature);
      for (size_t i = 0; i < c.size(); ++i) expected[i][c[i]] += w;
      total += w;
    });
    const auto marginals = instance_marginals(p, scales, temperature);
    ASSERT_EQ(marginals.size(), p.counts.size());
    for (size_t i = 0; i < p.counts.size(); ++i) {
      ASSERT_EQ(marginals[i].size(), p.counts[i]);
      for (size_t c = 0; c < p.counts[i]; ++c) EXPECT_NEAR(marginals[i][c], expected[i][c] / total, 1e-9) << trial;
    }
  }
}

TEST(InstanceSelection, AtLowTemperatureTheMarginalsPickTheLeastEnergyChoice) {
  std::mt19937 random(3);
  const SelectionProblem p = random_problem(random, 8);
  const std::vector<double> scales(p.counts.size(), 1);
  const std::vector<size_t> best = best_instances(p, scales);
  // Far below the gaps between the energies of different choices (they differ by about 1e-3 and more), and no
  // overflow although exp(-E / T) underflows for every choice.
  const auto marginals = instance_marginals(p, scales, 1e-7);
  for (size_t i = 0; i < best.size(); ++i) EXPECT_NEAR(marginals[i][best[i]], 1, 1e-6) << i;
}

}  // namespace
}  // namespace vocalip
