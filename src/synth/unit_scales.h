#pragma once
// The scale part of eq. 1 with the unit instances fixed. For a chain of N placed units,
//   E(a) = sum_i [ a_i^2 P_i - 2 a_i a_{i+1} Q_i + a_{i+1}^2 R_i ] + prior * sum_i (a_i - 1)^2,
// where overlap i lies between unit i and unit i+1 and P_i, Q_i, R_i integrate the trajectories and their
// derivatives over it: P_i = <x_i, x_i>, Q_i = <x_i, x_{i+1}>, R_i = <x_{i+1}, x_{i+1}> (see lip_motion.cpp).
// E is quadratic in a, so its minimum solves a tridiagonal system: exact and O(N).
#include <cstddef>
#include <vector>

namespace vocalip {

struct ScaleProblem {
  double prior = 0;             // > 0; without it a = 0 is optimal
  std::vector<double> self_left;   // P_i, size N-1 (0 where two units do not overlap)
  std::vector<double> cross;       // Q_i, size N-1
  std::vector<double> self_right;  // R_i, size N-1
  size_t units() const { return cross.size() + 1; }
};

double scale_cost(const ScaleProblem& problem, const std::vector<double>& scales);

// The exact minimiser (Thomas algorithm on the positive definite tridiagonal normal equations).
std::vector<double> solve_scales_exact(const ScaleProblem& problem);

// The poster's method, kept as a reference: plain gradient descent from a = 1 with the step 1 / L (L a
// Gershgorin bound of the Hessian, so every step decreases E), until the gradient's largest component is
// below `tolerance` or `max_iterations` steps were taken.
struct GradientDescentOptions {
  double tolerance = 1e-10;
  int max_iterations = 100000;
};
std::vector<double> solve_scales_gradient_descent(const ScaleProblem& problem, const GradientDescentOptions& options = {});

}  // namespace vocalip
