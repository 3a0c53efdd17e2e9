#include "synth/blend_weights.h"

#include <algorithm>
#include <cmath>

#include "model/vocalic_units.h"
#include "phones/phone_set.h"
#include "synth/band_matrix.h"

namespace vocalip {
namespace {

// A Gaussian is cut where it has fallen to exp(-8) ~ 3e-4 of its amplitude: that keeps the Jacobian banded.
constexpr double kSupportSigmas = 4;
// Keeps an amplitude determined where its Gaussian hardly changes the lips (tiny K_n, or a neighbour that
// explains the same stretch): such amplitudes shrink to 0 instead of drifting.
constexpr double kAmplitudeRidge = 1e-4;
constexpr double kTargetQuantile = 0.9;
constexpr double kInitialDamping = 1e-3;
constexpr double kMaxDamping = 1e8;
constexpr double kRelativeTolerance = 1e-7;

double dot(const LipSample& a, const LipSample& b) { return a.width * b.width + a.height * b.height; }

struct Component {
  size_t target = 0;
  LipSample shape;
  double lo = 0, hi = 0;  // bounds of the centre
  double amplitude = 0, centre = 0, sigma = 0;
};

double gaussian(double t, double centre, double sigma) {
  const double z = (t - centre) / sigma;
  return std::exp(-0.5 * z * z);
}

// One window of the fit: trajectory samples [begin, end) and the Gaussians placed in its segments.
class WindowFit {
 public:
  WindowFit(const LipTrajectory& x, size_t begin, size_t end, const BlendOptions& options)
      : x_(x), begin_(begin), end_(end), options_(options), reach_(kSupportSigmas * options.max_sigma) {}

  void fit(std::vector<Component>& components) const {
    if (components.empty()) return;
    const size_t band = 3 * component_band(components) + 2;
    std::vector<LipSample> model;
    double cost = robust_cost(components, model);
    double damping = kInitialDamping;
    for (int iteration = 0; iteration < options_.max_iterations && damping < kMaxDamping; ++iteration) {
      SymmetricBandMatrix normal(3 * components.size(), band);
      std::vector<double> step;
      normal_equations(components, model, normal, step);
      for (size_t i = 0; i < normal.size(); ++i) normal.at(i, i) += damping * (normal.at(i, i) + 1e-9);
      if (!cholesky_solve(normal, step)) {
        damping *= 4;
        continue;
      }
      std::vector<Component> trial = components;
      for (size_t g = 0; g < trial.size(); ++g) {
        Component& c = trial[g];
        c.amplitude = std::clamp(c.amplitude + step[3 * g], 0.0, 1.0);
        c.centre = std::clamp(c.centre + step[3 * g + 1], c.lo, c.hi);
        c.sigma = std::clamp(c.sigma + step[3 * g + 2], options_.min_sigma, options_.max_sigma);
      }
      std::vector<LipSample> trial_model;
      const double trial_cost = robust_cost(trial, trial_model);
      if (!(trial_cost < cost)) {
        damping *= 4;
        continue;
      }
      const double gain = (cost - trial_cost) / std::max(cost, 1e-12);
      components = std::move(trial);
      model = std::move(trial_model);
      cost = trial_cost;
      damping = std::max(damping / 3, 1e-9);
      if (gain < kRelativeTolerance) break;
    }
  }

 private:
  // How many components apart two can be and still touch the same sample.
  size_t component_band(const std::vector<Component>& components) const {
    size_t band = 0, h = 0;
    for (size_t g = 0; g < components.size(); ++g) {
      h = std::max(h, g);
      while (h + 1 < components.size() && components[h + 1].lo - reach_ <= components[g].hi + reach_) ++h;
      band = std::max(band, h - g);
    }
    return band;
  }

  // Sample indices a component at `centre` reaches, within the window.
  std::pair<size_t, size_t> support(double centre) const {
    const double first = std::ceil((centre - reach_ - x_.start_time) * x_.sample_rate);
    const double last = std::floor((centre + reach_ - x_.start_time) * x_.sample_rate);
    const size_t lo = static_cast<size_t>(std::max(first, static_cast<double>(begin_)));
    const size_t hi = static_cast<size_t>(std::clamp(last + 1, static_cast<double>(lo), static_cast<double>(end_)));
    return {lo, hi};
  }

  double robust_cost(const std::vector<Component>& components, std::vector<LipSample>& model) const {
    model.assign(end_ - begin_, {});
    for (const Component& c : components) {
      const auto [lo, hi] = support(c.centre);
      for (size_t k = lo; k < hi; ++k) {
        const double w = c.amplitude * gaussian(x_.time(k), c.centre, c.sigma);
        model[k - begin_].width += w * c.shape.width;
        model[k - begin_].height += w * c.shape.height;
      }
    }
    const double d2 = options_.loss_scale * options_.loss_scale;
    double cost = 0;
    for (size_t k = begin_; k < end_; ++k)
      for (double r : {x_.samples[k].width - model[k - begin_].width, x_.samples[k].height - model[k - begin_].height})
        cost += 2 * d2 * (std::sqrt(1 + r * r / d2) - 1);
    for (const Component& c : components) cost += kAmplitudeRidge * c.amplitude * c.amplitude;
    return cost;
  }

  // Gauss-Newton normal equations of the reweighted problem: H step = rhs (lower band of H).
  void normal_equations(const std::vector<Component>& components, const std::vector<LipSample>& model,
                        SymmetricBandMatrix& normal, std::vector<double>& rhs) const {
    rhs.assign(3 * components.size(), 0.0);
    const double d2 = options_.loss_scale * options_.loss_scale;
    struct Active {
      size_t index;
      double u[3];  // d(A phi)/dA, d/dp, d/dsigma
    };
    std::vector<Active> active;
    size_t first_candidate = 0;
    for (size_t k = begin_; k < end_; ++k) {
      const double t = x_.time(k);
      while (first_candidate < components.size() && components[first_candidate].hi + reach_ < t) ++first_candidate;
      active.clear();
      for (size_t g = first_candidate; g < components.size() && components[g].lo - reach_ <= t; ++g) {
        const Component& c = components[g];
        if (std::abs(t - c.centre) > reach_) continue;
        const double phi = gaussian(t, c.centre, c.sigma), z = (t - c.centre) / c.sigma;
        active.push_back({g, {phi, c.amplitude * phi * z / c.sigma, c.amplitude * phi * z * z / c.sigma}});
      }
      if (active.empty()) continue;
      const LipSample r{x_.samples[k].width - model[k - begin_].width, x_.samples[k].height - model[k - begin_].height};
      // Soft-L1 weights: 1 for small residuals, falling as 1/|r| beyond the knee.
      const LipSample weight{1 / std::sqrt(1 + r.width * r.width / d2), 1 / std::sqrt(1 + r.height * r.height / d2)};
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
      normal.at(3 * g, 3 * g) += kAmplitudeRidge;
      rhs[3 * g] -= kAmplitudeRidge * components[g].amplitude;
    }
  }

  const LipTrajectory& x_;
  size_t begin_, end_;
  const BlendOptions& options_;
  double reach_;
};

double quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const double pos = q * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(pos), hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

size_t sample_index(const LipTrajectory& x, double t) {
  const double pos = std::ceil((t - x.start_time) * x.sample_rate - 1e-9);
  return static_cast<size_t>(std::clamp(pos, 0.0, static_cast<double>(x.samples.size())));
}

}  // namespace

std::vector<BlendTarget> vowel_blend_targets(const UnitModel& model) {
  std::vector<BlendTarget> out;
  for (const TargetShape& target : model.targets) {
    const LipSample k{target.shape.width, target.shape.height};
    const double norm2 = dot(k, k);
    double scale = 1;
    std::vector<double> reach;
    if (norm2 > 0)
      for (const Unit& unit : model.units) {
        if (unit.key.vowel != target.name) continue;
        double best = 0;
        for (const LipPoint& p : unit.parts[kVowelPart]) best = std::max(best, dot({p.width, p.height}, k) / norm2);
        reach.push_back(best);
      }
    if (!reach.empty()) scale = std::max(1.0, quantile(reach, kTargetQuantile));
    out.push_back({target.name, {scale * k.width, scale * k.height}, {target.name}});
  }
  return out;
}

std::vector<BlendSegment> blend_segments(const Timeline& timeline, const UnitModel& model) {
  const std::vector<VocalicSpan> spans = vocalic_spans(timeline);
  const PhoneSet& set = phone_set(timeline.language);
  std::vector<BlendSegment> out;
  size_t next_span = 0;
  for (size_t i = 0; i < timeline.segments.size(); ++i) {
    const PhoneSegment& s = timeline.segments[i];
    if (set.at(s.phone).kind != PhoneKind::Vowel) {
      out.push_back({s.start, s.end, lip_group(timeline, i)});
      continue;
    }
    for (; next_span < spans.size() && spans[next_span].segment == i; ++next_span) {
      const VocalicSpan& span = spans[next_span];
      out.push_back({span.bounds[1], span.bounds[2], vowel_target(model, timeline.language, span.phone, span.part)});
    }
  }
  return out;
}

BlendFit fit_blend_weights(const LipTrajectory& trajectory, const std::vector<BlendSegment>& segments,
                           const std::vector<BlendTarget>& targets, double fps, double duration,
                           const BlendOptions& options) {
  const double reach = kSupportSigmas * options.max_sigma;
  // Windows meet in the middle of pauses long enough that no Gaussian of one reaches a sample of the next:
  // fitting them one by one is then exactly the fit of the whole.
  std::vector<double> splits;
  for (const BlendSegment& s : segments)
    if (s.group == kPause && s.end - s.start >= 2 * reach) splits.push_back((s.start + s.end) / 2);

  std::vector<std::vector<Component>> windows(splits.size() + 1);
  for (const BlendSegment& s : segments) {
    const double length = s.end - s.start;
    const size_t window = static_cast<size_t>(std::upper_bound(splits.begin(), splits.end(), (s.start + s.end) / 2) - splits.begin());
    for (size_t n = 0; n < targets.size(); ++n) {
      const BlendTarget& target = targets[n];
      const double norm2 = dot(target.shape, target.shape);
      if (norm2 <= 0 || std::find(target.groups.begin(), target.groups.end(), s.group) == target.groups.end()) continue;
      const int count = std::max(1, static_cast<int>(std::lround(length / options.gaussian_spacing)));
      const double share = length / count;
      for (int m = 0; m < count; ++m) {
        Component c;
        c.target = n;
        c.shape = target.shape;
        c.lo = s.start + m * share;
        c.hi = c.lo + share;
        c.centre = (c.lo + c.hi) / 2;
        c.sigma = std::clamp(share / 2, options.min_sigma, options.max_sigma);
        c.amplitude = std::clamp(dot(trajectory.at(c.centre), target.shape) / norm2, 0.0, 1.0);
        windows[window].push_back(c);
      }
    }
  }

  BlendFit out;
  out.weights.fps = fps;
  for (const BlendTarget& t : targets) out.weights.targets.push_back(t.name);
  const size_t frames = static_cast<size_t>(std::floor(duration * fps + 1e-9)) + 1;
  out.weights.weights.assign(targets.size(), std::vector<double>(frames, 0.0));
  for (size_t w = 0; w < windows.size(); ++w) {
    const size_t begin = w == 0 ? 0 : sample_index(trajectory, splits[w - 1]);
    const size_t end = w == splits.size() ? trajectory.samples.size() : sample_index(trajectory, splits[w]);
    // Components are placed in segment order and, within a segment, per target; ordering by their bounds
    // keeps the normal equations banded.
    std::stable_sort(windows[w].begin(), windows[w].end(), [](const Component& a, const Component& b) { return a.lo < b.lo; });
    WindowFit(trajectory, begin, end, options).fit(windows[w]);
    for (const Component& c : windows[w]) {
      out.components.push_back({c.target, c.amplitude, c.centre, c.sigma});
      auto& weight = out.weights.weights[c.target];
      const double first = std::max(0.0, std::ceil((c.centre - reach) * fps));
      for (size_t k = static_cast<size_t>(first); k < frames && static_cast<double>(k) / fps <= c.centre + reach; ++k)
        weight[k] += c.amplitude * gaussian(static_cast<double>(k) / fps, c.centre, c.sigma);
    }
  }
  for (auto& weight : out.weights.weights)
    for (double& v : weight) v = std::clamp(v, 0.0, 1.0);
  return out;
}

LipTrajectory reproduce_lips(const WeightTrack& weights, const std::vector<BlendTarget>& targets) {
  LipTrajectory out{0, weights.fps, std::vector<LipSample>(weights.frames())};
  for (size_t n = 0; n < targets.size() && n < weights.weights.size(); ++n)
    for (size_t k = 0; k < weights.frames(); ++k) {
      out.samples[k].width += targets[n].shape.width * weights.weights[n][k];
      out.samples[k].height += targets[n].shape.height * weights.weights[n][k];
    }
  return out;
}

}  // namespace vocalip
