#include "synth/gaussian_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "synth/band_matrix.h"

namespace vocalip {
namespace {

// Keeps an amplitude determined where its Gaussian hardly changes the lips (tiny K_n, or a neighbour that
// explains the same stretch): such amplitudes shrink to 0 instead of drifting.
constexpr double kAmplitudeRidge = 1e-4;
constexpr double kInitialDamping = 1e-3;  // relative to the largest curvature
constexpr double kMaxDamping = 1e12;
constexpr double kMinCurvature = 1e-12;
constexpr double kRelativeTolerance = 1e-6;

double logistic(double v) { return 1 / (1 + std::exp(-v)); }
double logit(double u) { return std::log(u / (1 - u)); }
// Starting values just inside the bounds: the logistic's slope vanishes at the bounds themselves.
double inside(double u) { return std::clamp(u, 0.02, 0.98); }

void set_bounded(BlendComponent& c, const BlendOptions& options) {
  c.amplitude = logistic(c.free[0]);
  c.centre = c.lo + (c.hi - c.lo) * logistic(c.free[1]);
  c.sigma = options.min_sigma + (options.max_sigma - options.min_sigma) * logistic(c.free[2]);
}

// A component's Gaussian (closure gain included) at the samples first, first + 1, ... of its support.
struct SampledGaussian {
  size_t first = 0;
  std::vector<double> values;
};

// One window of the fit: trajectory samples [begin, end) and the Gaussians placed in its segments.
class WindowFit {
 public:
  WindowFit(const LipTrajectory& x, const std::vector<double>& gain, size_t begin, size_t end, const BlendOptions& options)
      : x_(x), gain_(gain), begin_(begin), end_(end), options_(options), max_reach_(kSupportSigmas * options.max_sigma) {}

  void set_bounded(BlendComponent& c) const { vocalip::set_bounded(c, options_); }

  // Levenberg-Marquardt with Nielsen's damping update, on the iteratively reweighted soft-L1 problem,
  // from the least-squares amplitudes at the starting centres and widths.
  void fit(std::vector<BlendComponent>& components) const {
    if (components.empty()) return;
    start_amplitudes(components);
    const size_t size = 3 * components.size();
    SymmetricBandMatrix normal(size, 0), damped = normal;
    std::vector<double> rhs, step, diagonal(size);
    std::vector<LipSample> model, trial_model;
    std::vector<BlendComponent> trial;
    std::vector<SampledGaussian> bumps, trial_bumps;
    double cost = robust_cost(components, model, bumps);
    normal_equations(components, model, bumps, normal, rhs);
    double largest = 0;
    for (size_t i = 0; i < size; ++i) largest = std::max(largest, normal.at(i, i));
    double damping = kInitialDamping * largest, growth = 2;
    for (int iteration = 0; iteration < options_.max_iterations; ++iteration) {
      damped = normal;
      for (size_t i = 0; i < size; ++i) {
        diagonal[i] = std::max(normal.at(i, i), kMinCurvature);
        damped.at(i, i) += damping * diagonal[i];
      }
      step = rhs;
      double predicted = -1;
      if (cholesky_solve(damped, step)) {
        predicted = 0;
        for (size_t i = 0; i < size; ++i) predicted += step[i] * (rhs[i] + damping * diagonal[i] * step[i]);
      }
      double trial_cost = cost;
      if (predicted > 0) {
        trial = components;
        for (size_t g = 0; g < trial.size(); ++g) {
          for (int j = 0; j < 3; ++j) trial[g].free[j] += step[3 * g + j];
          set_bounded(trial[g]);
        }
        trial_cost = robust_cost(trial, trial_model, trial_bumps);
      }
      const double gain = predicted > 0 ? (cost - trial_cost) / predicted : -1;
      if (gain <= 0) {  // same point, more damping: the normal equations stay
        damping *= growth, growth *= 2;
        if (damping > kMaxDamping) break;
        continue;
      }
      const bool settled = cost - trial_cost < kRelativeTolerance * cost;
      std::swap(components, trial);
      std::swap(model, trial_model);
      std::swap(bumps, trial_bumps);
      cost = trial_cost;
      damping *= std::max(1.0 / 3, 1 - std::pow(2 * gain - 1, 3));
      growth = 2;
      if (settled) break;
      normal_equations(components, model, bumps, normal, rhs);
    }
  }

 private:
  // With centres and widths fixed, the model is linear in the amplitudes: one banded least-squares solve.
  void start_amplitudes(std::vector<BlendComponent>& components) const {
    const size_t n = components.size();
    SymmetricBandMatrix normal(n, std::min(n - 1, interaction_band(components)));
    std::vector<double> rhs(n, 0.0);
    std::vector<std::pair<size_t, double>> active;
    size_t first_candidate = 0;
    for (size_t k = begin_; k < end_; ++k) {
      const double t = x_.time(k);
      while (first_candidate < n && components[first_candidate].hi + max_reach_ < t) ++first_candidate;
      active.clear();
      for (size_t g = first_candidate; g < n && components[g].lo - max_reach_ <= t; ++g) {
        const double z = (t - components[g].centre) / components[g].sigma;
        if (std::abs(z) <= kSupportSigmas) active.push_back({g, gain(components[g], k) * std::exp(-0.5 * z * z)});
      }
      for (size_t a = 0; a < active.size(); ++a) {
        const LipSample& ka = components[active[a].first].shape;
        rhs[active[a].first] += active[a].second * weighted_dot(ka, x_.samples[k]);
        for (size_t b = 0; b <= a; ++b)
          normal.at(active[a].first, active[b].first) +=
              active[a].second * active[b].second * weighted_dot(ka, components[active[b].first].shape);
      }
    }
    for (size_t g = 0; g < n; ++g) normal.at(g, g) += kAmplitudeRidge + kMinCurvature;
    if (!cholesky_solve(normal, rhs)) return;  // keep the projections the components started with
    for (size_t g = 0; g < n; ++g) {
      components[g].free[0] = logit(inside(rhs[g]));
      set_bounded(components[g]);
    }
  }

  // How many components apart two can be and still touch the same sample, where they are now. (Components
  // are ordered by the lower bound of their centres; bounding by where they could be instead makes the band,
  // and the cost of the solve, larger.)
  size_t interaction_band(const std::vector<BlendComponent>& components) const {
    // Supports are whole samples (support()); a sample's worth of margin keeps rounding on the safe side.
    const double margin = 1 / x_.sample_rate;
    size_t band = 0;
    for (size_t g = 0; g < components.size(); ++g) {
      const double lo = components[g].centre - kSupportSigmas * components[g].sigma - margin;
      const double hi = components[g].centre + kSupportSigmas * components[g].sigma + margin;
      for (size_t h = g + 1; h < components.size() && components[h].lo - max_reach_ <= hi; ++h) {
        const BlendComponent& c = components[h];
        if (c.centre - kSupportSigmas * c.sigma <= hi && c.centre + kSupportSigmas * c.sigma >= lo) band = std::max(band, h - g);
      }
    }
    return band;
  }

  // Sample indices a component reaches, within the window.
  std::pair<size_t, size_t> support(const BlendComponent& c) const {
    const double reach = kSupportSigmas * c.sigma;
    const double first = std::ceil((c.centre - reach - x_.start_time) * x_.sample_rate);
    const double last = std::floor((c.centre + reach - x_.start_time) * x_.sample_rate);
    const size_t lo = static_cast<size_t>(std::clamp(first, static_cast<double>(begin_), static_cast<double>(end_)));
    const size_t hi = static_cast<size_t>(std::clamp(last + 1, static_cast<double>(lo), static_cast<double>(end_)));
    return {lo, hi};
  }

  // The model of the components at every sample, and each component's sampled Gaussian, which
  // normal_equations reuses.
  double robust_cost(const std::vector<BlendComponent>& components, std::vector<LipSample>& model,
                     std::vector<SampledGaussian>& bumps) const {
    model.assign(end_ - begin_, {});
    bumps.resize(components.size());
    for (size_t g = 0; g < components.size(); ++g) {
      const BlendComponent& c = components[g];
      const auto [lo, hi] = support(c);
      sample_gaussian(c, lo, hi, bumps[g]);
      for (size_t k = lo; k < hi; ++k) {
        const double w = c.amplitude * bumps[g].values[k - lo];
        model[k - begin_].width += w * c.shape.width;
        model[k - begin_].height += w * c.shape.height;
      }
    }
    const double d2 = options_.loss_scale * options_.loss_scale;
    double cost = 0;
    for (size_t k = begin_; k < end_; ++k)
      for (const auto& [r, w] : {std::pair{x_.samples[k].width - model[k - begin_].width, options_.width_weight},
                                 std::pair{x_.samples[k].height - model[k - begin_].height, 1.0}})
        cost += w * 2 * d2 * (std::sqrt(1 + r * r / d2) - 1);
    for (const BlendComponent& c : components) cost += kAmplitudeRidge * c.amplitude * c.amplitude;
    return cost;
  }

  // Gauss-Newton normal equations of the reweighted problem, in the free coordinates: H step = rhs, where
  // rhs is minus half the cost's gradient and H (lower band) half its Gauss-Newton Hessian.
  void normal_equations(const std::vector<BlendComponent>& components, const std::vector<LipSample>& model,
                        const std::vector<SampledGaussian>& bumps, SymmetricBandMatrix& normal, std::vector<double>& rhs) const {
    rhs.assign(3 * components.size(), 0.0);
    normal.set_zero(std::min(rhs.size() - 1, 3 * interaction_band(components) + 2));
    const double d2 = options_.loss_scale * options_.loss_scale;
    // Chain factors of the logistic maps: d(A, p, sigma) / d(alpha, beta, gamma).
    std::vector<std::array<double, 3>> chain(components.size());
    for (size_t g = 0; g < components.size(); ++g) {
      const BlendComponent& c = components[g];
      const double sa = c.amplitude, sb = logistic(c.free[1]), sc = logistic(c.free[2]);
      chain[g] = {sa * (1 - sa), (c.hi - c.lo) * sb * (1 - sb), (options_.max_sigma - options_.min_sigma) * sc * (1 - sc)};
    }
    struct Active {
      size_t index;
      double u[3];  // d(A phi) / d(alpha, beta, gamma)
    };
    std::vector<Active> active;
    size_t first_candidate = 0;
    for (size_t k = begin_; k < end_; ++k) {
      const double t = x_.time(k);
      while (first_candidate < components.size() && components[first_candidate].hi + max_reach_ < t) ++first_candidate;
      active.clear();
      for (size_t g = first_candidate; g < components.size() && components[g].lo - max_reach_ <= t; ++g) {
        const BlendComponent& c = components[g];
        const SampledGaussian& bump = bumps[g];
        if (k < bump.first || k >= bump.first + bump.values.size()) continue;
        const double z = (t - c.centre) / c.sigma;
        const double phi = bump.values[k - bump.first];
        active.push_back({g,
                          {chain[g][0] * phi, chain[g][1] * c.amplitude * phi * z / c.sigma,
                           chain[g][2] * c.amplitude * phi * z * z / c.sigma}});
      }
      if (active.empty()) continue;
      const LipSample r{x_.samples[k].width - model[k - begin_].width, x_.samples[k].height - model[k - begin_].height};
      // Soft-L1 weights: 1 for small residuals, falling as 1/|r| beyond the knee.
      const LipSample weight{options_.width_weight / std::sqrt(1 + r.width * r.width / d2),
                             1 / std::sqrt(1 + r.height * r.height / d2)};
      for (size_t a = 0; a < active.size(); ++a) {
        const LipSample& ka = components[active[a].index].shape;
        const double pull = weight.width * ka.width * r.width + weight.height * ka.height * r.height;
        for (int i = 0; i < 3; ++i) rhs[3 * active[a].index + i] += pull * active[a].u[i];
        for (size_t b = 0; b <= a; ++b) {
          const LipSample& kb = components[active[b].index].shape;
          const double coupling = weight.width * ka.width * kb.width + weight.height * ka.height * kb.height;
          const size_t ga = active[a].index, gb = active[b].index;
          // Active components come in index order, so ga >= gb.
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
              if (ga == gb && j > i) continue;
              normal.at(3 * ga + i, 3 * gb + j) += coupling * active[a].u[i] * active[b].u[j];
            }
        }
      }
    }
    for (size_t g = 0; g < components.size(); ++g) {
      const double da = chain[g][0];
      normal.at(3 * g, 3 * g) += kAmplitudeRidge * da * da;
      rhs[3 * g] -= kAmplitudeRidge * components[g].amplitude * da;
    }
  }

  // gain * exp(-z^2 / 2) at samples [lo, hi), z = (t - centre) / sigma, by the recurrence of a sampled
  // Gaussian (two exponentials per component instead of one per sample: the fit's cost was a fifth exp).
  void sample_gaussian(const BlendComponent& c, size_t lo, size_t hi, SampledGaussian& out) const {
    out.first = lo;
    out.values.resize(hi - lo);
    if (lo == hi) return;
    const double z = (x_.time(lo) - c.centre) / c.sigma, step = 1 / (x_.sample_rate * c.sigma);
    double value = std::exp(-0.5 * z * z), ratio = std::exp(-z * step - 0.5 * step * step);
    const double ratio_step = std::exp(-step * step);
    for (size_t k = lo; k < hi; ++k) {
      out.values[k - lo] = gain(c, k) * value;
      value *= ratio, ratio *= ratio_step;
    }
  }

  double weighted_dot(const LipSample& a, const LipSample& b) const {
    return options_.width_weight * a.width * b.width + a.height * b.height;
  }
  // What a component's Gaussian is multiplied by at sample k (the closure gain, or 1).
  double gain(const BlendComponent& c, size_t k) const { return c.closes ? gain_[k] : 1.0; }

  const LipTrajectory& x_;
  const std::vector<double>& gain_;  // per sample of x_
  size_t begin_, end_;
  const BlendOptions& options_;
  double max_reach_;
};

}  // namespace

double gaussian(double t, double centre, double sigma) {
  const double z = (t - centre) / sigma;
  return std::exp(-0.5 * z * z);
}

void start_component(BlendComponent& c, double amplitude, double centre, double sigma, const BlendOptions& options) {
  c.free[0] = logit(inside(amplitude));
  c.free[1] = logit(inside((centre - c.lo) / (c.hi - c.lo)));
  c.free[2] = logit(inside((sigma - options.min_sigma) / (options.max_sigma - options.min_sigma)));
  set_bounded(c, options);
}

void fit_components(const LipTrajectory& x, const std::vector<double>& gain, size_t begin, size_t end,
                    const BlendOptions& options, std::vector<BlendComponent>& components) {
  WindowFit(x, gain, begin, end, options).fit(components);
}

}  // namespace vocalip
