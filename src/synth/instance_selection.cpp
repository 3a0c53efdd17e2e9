#include "synth/instance_selection.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vocalip {

double pair_cost(const SelectionProblem& problem, size_t i, size_t c, size_t d, double a, double b) {
  const OverlapTerms& terms = problem.terms[i];
  if (terms.cross.empty()) return 0;
  return a * a * terms.self_left[c] - 2 * a * b * terms.cross[c * problem.counts[i + 1] + d] + b * b * terms.self_right[d];
}

std::vector<size_t> best_instances(const SelectionProblem& problem, const std::vector<double>& scales) {
  const std::vector<size_t>& counts = problem.counts;
  const size_t n = counts.size();
  std::vector<std::vector<size_t>> back(n);
  std::vector<double> cost = problem.target_costs[0];
  for (size_t i = 1; i < n; ++i) {
    std::vector<double> next(counts[i], std::numeric_limits<double>::infinity());
    back[i].assign(counts[i], 0);
    for (size_t d = 0; d < counts[i]; ++d) {
      for (size_t c = 0; c < counts[i - 1]; ++c) {
        const double total = cost[c] + pair_cost(problem, i - 1, c, d, scales[i - 1], scales[i]);
        if (total < next[d]) next[d] = total, back[i][d] = c;
      }
      next[d] += problem.target_costs[i][d];
    }
    cost = std::move(next);
  }
  std::vector<size_t> choice(n);
  choice[n - 1] = static_cast<size_t>(std::min_element(cost.begin(), cost.end()) - cost.begin());
  for (size_t i = n - 1; i > 0; --i) choice[i - 1] = back[i][choice[i]];
  return choice;
}

namespace {

// log(sum exp(v)), without overflow.
double log_sum_exp(const std::vector<double>& v) {
  const double top = *std::max_element(v.begin(), v.end());
  double sum = 0;
  for (double x : v) sum += std::exp(x - top);
  return top + std::log(sum);
}

}  // namespace

std::vector<std::vector<double>> instance_marginals(const SelectionProblem& problem, const std::vector<double>& scales,
                                                    double temperature) {
  const std::vector<size_t>& counts = problem.counts;
  const size_t n = counts.size();
  const double inverse = 1 / temperature;
  // Log-domain forward (alpha: the span's own target cost included) and backward (beta: everything after it).
  std::vector<std::vector<double>> alpha(n), beta(n);
  for (double cost : problem.target_costs[0]) alpha[0].push_back(-cost * inverse);
  std::vector<double> terms;
  for (size_t i = 1; i < n; ++i) {
    alpha[i].resize(counts[i]);
    terms.resize(counts[i - 1]);
    for (size_t d = 0; d < counts[i]; ++d) {
      for (size_t c = 0; c < counts[i - 1]; ++c)
        terms[c] = alpha[i - 1][c] - pair_cost(problem, i - 1, c, d, scales[i - 1], scales[i]) * inverse;
      alpha[i][d] = log_sum_exp(terms) - problem.target_costs[i][d] * inverse;
    }
  }
  beta[n - 1].assign(counts[n - 1], 0);
  for (size_t i = n - 1; i-- > 0;) {
    beta[i].resize(counts[i]);
    terms.resize(counts[i + 1]);
    for (size_t c = 0; c < counts[i]; ++c) {
      for (size_t d = 0; d < counts[i + 1]; ++d)
        terms[d] =
            beta[i + 1][d] - (pair_cost(problem, i, c, d, scales[i], scales[i + 1]) + problem.target_costs[i + 1][d]) * inverse;
      beta[i][c] = log_sum_exp(terms);
    }
  }
  std::vector<std::vector<double>> marginals(n);
  for (size_t i = 0; i < n; ++i) {
    std::vector<double>& m = marginals[i];
    for (size_t c = 0; c < counts[i]; ++c) m.push_back(alpha[i][c] + beta[i][c]);
    const double total = log_sum_exp(m);
    for (double& p : m) p = std::exp(p - total);
  }
  return marginals;
}

ScaleProblem scale_problem(const SelectionProblem& problem, const std::vector<size_t>& choice, double prior) {
  ScaleProblem out;
  out.prior = prior;
  for (size_t i = 0; i + 1 < choice.size(); ++i) {
    const OverlapTerms& terms = problem.terms[i];
    const bool joined = !terms.cross.empty();
    out.self_left.push_back(joined ? terms.self_left[choice[i]] : 0);
    out.self_right.push_back(joined ? terms.self_right[choice[i + 1]] : 0);
    out.cross.push_back(joined ? terms.cross[choice[i] * problem.counts[i + 1] + choice[i + 1]] : 0);
  }
  return out;
}

}  // namespace vocalip
