#pragma once
// The numerical core of the blend-weight fit (blend_weights.h): Gaussians of the vowel targets in one window of a
// lip trajectory, fitted to it by Levenberg-Marquardt on the soft-L1 loss, each parameter kept within its bounds.
// blend_weights.cpp places the Gaussians in the timeline's segments and cuts the trajectory into windows.
#include <cstddef>
#include <vector>

#include "synth/blend_weights.h"
#include "synth/lip_trajectory.h"

namespace vocalip {

// A Gaussian is cut where it has fallen to exp(-6.1) ~ 2e-3 of its amplitude (a step a rig cannot show):
// that keeps the Jacobian banded (at 4 sigma the fit took 1.15 times as long, no more accurate).
inline constexpr double kSupportSigmas = 3.5;

// A Gaussian of the fit. The solver works on unconstrained coordinates that map smoothly into the bounds
// (a logistic per parameter), so Levenberg-Marquardt never has to clip a step: A = s(alpha),
// p = lo + (hi - lo) s(beta), sigma = min + (max - min) s(gamma).
struct BlendComponent {
  size_t target = 0;
  LipSample shape;
  double lo = 0, hi = 0;       // bounds of the centre
  bool closes = false;         // its weight falls at bilabials (the closure gain applies)
  double free[3] = {0, 0, 0};  // alpha, beta, gamma
  double amplitude = 0, centre = 0, sigma = 0;
};

// exp(-z^2 / 2), z = (t - centre) / sigma.
double gaussian(double t, double centre, double sigma);

// Sets the component's free coordinates for these starting values, each kept just inside its bounds.
void start_component(BlendComponent& c, double amplitude, double centre, double sigma, const BlendOptions& options);

// Fits the components (ordered by their centres' lower bounds, which keeps the normal equations banded) to samples
// [begin, end) of x, gain[k] multiplying at sample k of x the Gaussians that close at bilabials: the least-squares
// amplitudes at the starting centres and widths, then Levenberg-Marquardt with Nielsen's damping update on the
// iteratively reweighted soft-L1 problem.
void fit_components(const LipTrajectory& x, const std::vector<double>& gain, size_t begin, size_t end,
                    const BlendOptions& options, std::vector<BlendComponent>& components);

}  // namespace vocalip
