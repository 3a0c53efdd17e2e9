#pragma once
// The instance part of eq. 1 with the scales fixed: a chain of spans, each choosing one of its candidates, with a
// target cost per candidate and a join cost per pair of neighbouring candidates (lip_motion.h). Two answers:
// - best_instances: the choice of least E (Viterbi), the poster's argmin;
// - instance_marginals: the probability of each candidate under exp(-E / T) (forward-backward), for the mean
//   trajectory over all choices. The trajectory is linear in each span's unit, so weighting each span's candidates
//   by their marginal gives exactly that mean. An unseen speaker's lips are better predicted by it than by the
//   one best chain of another speaker's instances: it keeps what the well-fitting instances share.
#include <cstddef>
#include <vector>

#include "synth/unit_scales.h"

namespace vocalip {

// The terms of eq. 1 over overlap i (between spans i and i+1) for every pair of their candidates (unit_scales.h:
// P, Q, R). Empty vectors: the two spans do not overlap (no join cost).
struct OverlapTerms {
  std::vector<double> self_left;   // per candidate of span i
  std::vector<double> self_right;  // per candidate of span i+1
  std::vector<double> cross;       // [candidate of i][candidate of i+1], row-major
};

struct SelectionProblem {
  std::vector<size_t> counts;                     // candidates per span, each >= 1
  std::vector<std::vector<double>> target_costs;  // [span][candidate]
  std::vector<OverlapTerms> terms;                // size spans - 1
};

// Join cost of candidate c of span i and d of span i+1 at scales a and b.
double pair_cost(const SelectionProblem& problem, size_t i, size_t c, size_t d, double a, double b);

// The candidate of each span minimising target plus join costs at the given scales. Ties go to the earlier
// candidate, so the choice is deterministic.
std::vector<size_t> best_instances(const SelectionProblem& problem, const std::vector<double>& scales);

// [span][candidate]: the marginal probability of each candidate under exp(-(target + join costs) / temperature),
// each span's summing to 1. temperature > 0.
std::vector<std::vector<double>> instance_marginals(const SelectionProblem& problem, const std::vector<double>& scales,
                                                    double temperature);

// The scale problem (unit_scales.h) of the chosen candidates.
ScaleProblem scale_problem(const SelectionProblem& problem, const std::vector<size_t>& choice, double prior);

}  // namespace vocalip
