#include "synth/unit_scales.h"

#include <algorithm>
#include <cmath>

namespace vocalip {
namespace {

// Gradient of E: dE/da_i = 2 [ a_i (P_i + R_{i-1} + prior) - Q_i a_{i+1} - Q_{i-1} a_{i-1} - prior ].
std::vector<double> scale_gradient(const ScaleProblem& p, const std::vector<double>& a) {
  const size_t n = p.units();
  std::vector<double> g(n);
  for (size_t i = 0; i < n; ++i) {
    double diagonal = p.prior, coupling = 0;
    if (i + 1 < n) diagonal += p.self_left[i], coupling += p.cross[i] * a[i + 1];
    if (i > 0) diagonal += p.self_right[i - 1], coupling += p.cross[i - 1] * a[i - 1];
    g[i] = 2 * (diagonal * a[i] - coupling - p.prior);
  }
  return g;
}

}  // namespace

double scale_cost(const ScaleProblem& p, const std::vector<double>& a) {
  double cost = 0;
  for (size_t i = 0; i + 1 < p.units(); ++i)
    cost += a[i] * a[i] * p.self_left[i] - 2 * a[i] * a[i + 1] * p.cross[i] + a[i + 1] * a[i + 1] * p.self_right[i];
  for (double s : a) cost += p.prior * (s - 1) * (s - 1);
  return cost;
}

std::vector<double> solve_scales_exact(const ScaleProblem& p) {
  const size_t n = p.units();
  // Normal equations: diagonal d_i, off-diagonal -Q_i, right-hand side prior. The matrix is positive definite
  // (a sum of squares plus prior * I), so elimination without pivoting is stable.
  std::vector<double> diagonal(n, p.prior), rhs(n, p.prior);
  for (size_t i = 0; i + 1 < n; ++i) diagonal[i] += p.self_left[i], diagonal[i + 1] += p.self_right[i];
  for (size_t i = 1; i < n; ++i) {
    const double factor = -p.cross[i - 1] / diagonal[i - 1];
    diagonal[i] -= factor * -p.cross[i - 1];
    rhs[i] -= factor * rhs[i - 1];
  }
  std::vector<double> a(n);
  for (size_t i = n; i-- > 0;) a[i] = (rhs[i] + (i + 1 < n ? p.cross[i] * a[i + 1] : 0)) / diagonal[i];
  return a;
}

std::vector<double> solve_scales_gradient_descent(const ScaleProblem& p, const GradientDescentOptions& options) {
  const size_t n = p.units();
  // Hessian row sums bound its largest eigenvalue.
  double lipschitz = 0;
  for (size_t i = 0; i < n; ++i) {
    double row = p.prior;
    if (i + 1 < n) row += p.self_left[i] + std::abs(p.cross[i]);
    if (i > 0) row += p.self_right[i - 1] + std::abs(p.cross[i - 1]);
    lipschitz = std::max(lipschitz, 2 * row);
  }
  std::vector<double> a(n, 1.0);
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    const std::vector<double> g = scale_gradient(p, a);
    double largest = 0;
    for (double v : g) largest = std::max(largest, std::abs(v));
    if (largest < options.tolerance) break;
    for (size_t i = 0; i < n; ++i) a[i] -= g[i] / lipschitz;
  }
  return a;
}

}  // namespace vocalip
