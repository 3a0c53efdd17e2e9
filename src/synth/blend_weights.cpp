#include "synth/blend_weights.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "model/vocalic_units.h"
#include "phones/phone_set.h"
#include "synth/band_matrix.h"
#include "synth/lip_motion.h"

namespace vocalip {
namespace {

// A Gaussian is cut where it has fallen to exp(-6.1) ~ 2e-3 of its amplitude (a step a rig cannot show):
// that keeps the Jacobian banded (at 4 sigma the fit took 1.15 times as long, no more accurate).
constexpr double kSupportSigmas = 3.5;
// Keeps an amplitude determined where its Gaussian hardly changes the lips (tiny K_n, or a neighbour that
// explains the same stretch): such amplitudes shrink to 0 instead of drifting.
constexpr double kAmplitudeRidge = 1e-4;
constexpr double kTargetQuantile = 0.9;
// The fit sees the trajectory at this rate: lips move below 10 Hz, and the narrowest Gaussian (min_sigma,
// 50 ms) still spans several samples. (50 Hz fitted no better on the development split, at 1.4 times the cost.)
constexpr double kFitRate = 100.0 / 3;
constexpr double kInitialDamping = 1e-3;  // relative to the largest curvature
constexpr double kMaxDamping = 1e12;
constexpr double kMinCurvature = 1e-12;
constexpr double kRelativeTolerance = 1e-6;

double dot(const LipSample& a, const LipSample& b) { return a.width * b.width + a.height * b.height; }

// A Gaussian of the fit. The solver works on unconstrained coordinates that map smoothly into the bounds
// (a logistic per parameter), so Levenberg-Marquardt never has to clip a step: A = s(alpha),
// p = lo + (hi - lo) s(beta), sigma = min + (max - min) s(gamma).
struct Component {
  size_t target = 0;
  LipSample shape;
  double lo = 0, hi = 0;  // bounds of the centre
  bool closes = false;    // its weight falls at bilabials (the closure gain applies)
  double free[3] = {0, 0, 0};  // alpha, beta, gamma
  double amplitude = 0, centre = 0, sigma = 0;
};

double logistic(double v) { return 1 / (1 + std::exp(-v)); }
double logit(double u) { return std::log(u / (1 - u)); }
// Starting values just inside the bounds: the logistic's slope vanishes at the bounds themselves.
double inside(double u) { return std::clamp(u, 0.02, 0.98); }

double gaussian(double t, double centre, double sigma) {
  const double z = (t - centre) / sigma;
  return std::exp(-0.5 * z * z);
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

  void set_bounded(Component& c) const {
    c.amplitude = logistic(c.free[0]);
    c.centre = c.lo + (c.hi - c.lo) * logistic(c.free[1]);
    c.sigma = options_.min_sigma + (options_.max_sigma - options_.min_sigma) * logistic(c.free[2]);
  }

  void start(Component& c, double amplitude, double centre, double sigma) const {
    c.free[0] = logit(inside(amplitude));
    c.free[1] = logit(inside((centre - c.lo) / (c.hi - c.lo)));
    c.free[2] = logit(inside((sigma - options_.min_sigma) / (options_.max_sigma - options_.min_sigma)));
    set_bounded(c);
  }

  // Levenberg-Marquardt with Nielsen's damping update, on the iteratively reweighted soft-L1 problem,
  // from the least-squares amplitudes at the starting centres and widths.
  void fit(std::vector<Component>& components) const {
    if (components.empty()) return;
    start_amplitudes(components);
    const size_t size = 3 * components.size();
    SymmetricBandMatrix normal(size, 0), damped = normal;
    std::vector<double> rhs, step, diagonal(size);
    std::vector<LipSample> model, trial_model;
    std::vector<Component> trial;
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
  void start_amplitudes(std::vector<Component>& components) const {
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
          normal.at(active[a].first, active[b].first) += active[a].second * active[b].second * weighted_dot(ka, components[active[b].first].shape);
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
  size_t interaction_band(const std::vector<Component>& components) const {
    // Supports are whole samples (support()); a sample's worth of margin keeps rounding on the safe side.
    const double margin = 1 / x_.sample_rate;
    size_t band = 0;
    for (size_t g = 0; g < components.size(); ++g) {
      const double lo = components[g].centre - kSupportSigmas * components[g].sigma - margin;
      const double hi = components[g].centre + kSupportSigmas * components[g].sigma + margin;
      for (size_t h = g + 1; h < components.size() && components[h].lo - max_reach_ <= hi; ++h) {
        const Component& c = components[h];
        if (c.centre - kSupportSigmas * c.sigma <= hi && c.centre + kSupportSigmas * c.sigma >= lo) band = std::max(band, h - g);
      }
    }
    return band;
  }

  // Sample indices a component reaches, within the window.
  std::pair<size_t, size_t> support(const Component& c) const {
    const double reach = kSupportSigmas * c.sigma;
    const double first = std::ceil((c.centre - reach - x_.start_time) * x_.sample_rate);
    const double last = std::floor((c.centre + reach - x_.start_time) * x_.sample_rate);
    const size_t lo = static_cast<size_t>(std::clamp(first, static_cast<double>(begin_), static_cast<double>(end_)));
    const size_t hi = static_cast<size_t>(std::clamp(last + 1, static_cast<double>(lo), static_cast<double>(end_)));
    return {lo, hi};
  }

  // The model of the components at every sample, and each component's sampled Gaussian, which
  // normal_equations reuses.
  double robust_cost(const std::vector<Component>& components, std::vector<LipSample>& model,
                     std::vector<SampledGaussian>& bumps) const {
    model.assign(end_ - begin_, {});
    bumps.resize(components.size());
    for (size_t g = 0; g < components.size(); ++g) {
      const Component& c = components[g];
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
    for (const Component& c : components) cost += kAmplitudeRidge * c.amplitude * c.amplitude;
    return cost;
  }

  // Gauss-Newton normal equations of the reweighted problem, in the free coordinates: H step = rhs, where
  // rhs is minus half the cost's gradient and H (lower band) half its Gauss-Newton Hessian.
  void normal_equations(const std::vector<Component>& components, const std::vector<LipSample>& model,
                        const std::vector<SampledGaussian>& bumps, SymmetricBandMatrix& normal, std::vector<double>& rhs) const {
    rhs.assign(3 * components.size(), 0.0);
    normal.set_zero(std::min(rhs.size() - 1, 3 * interaction_band(components) + 2));
    const double d2 = options_.loss_scale * options_.loss_scale;
    // Chain factors of the logistic maps: d(A, p, sigma) / d(alpha, beta, gamma).
    std::vector<std::array<double, 3>> chain(components.size());
    for (size_t g = 0; g < components.size(); ++g) {
      const Component& c = components[g];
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
        const Component& c = components[g];
        const SampledGaussian& bump = bumps[g];
        if (k < bump.first || k >= bump.first + bump.values.size()) continue;
        const double z = (t - c.centre) / c.sigma;
        const double phi = bump.values[k - bump.first];
        active.push_back({g, {chain[g][0] * phi, chain[g][1] * c.amplitude * phi * z / c.sigma,
                              chain[g][2] * c.amplitude * phi * z * z / c.sigma}});
      }
      if (active.empty()) continue;
      const LipSample r{x_.samples[k].width - model[k - begin_].width, x_.samples[k].height - model[k - begin_].height};
      // Soft-L1 weights: 1 for small residuals, falling as 1/|r| beyond the knee.
      const LipSample weight{options_.width_weight / std::sqrt(1 + r.width * r.width / d2), 1 / std::sqrt(1 + r.height * r.height / d2)};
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
  void sample_gaussian(const Component& c, size_t lo, size_t hi, SampledGaussian& out) const {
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

  double weighted_dot(const LipSample& a, const LipSample& b) const { return options_.width_weight * a.width * b.width + a.height * b.height; }
  // What a component's Gaussian is multiplied by at sample k (the closure gain, or 1).
  double gain(const Component& c, size_t k) const { return c.closes ? gain_[k] : 1.0; }

  const LipTrajectory& x_;
  const std::vector<double>& gain_;  // per sample of x_
  size_t begin_, end_;
  const BlendOptions& options_;
  double max_reach_;
};

double quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const double pos = q * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(pos), hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

// The closure gain at times start + k / rate, k < count: the product of closure_factor over the bilabial
// segments (1 everywhere if closing is off), and a rise from 0 over a leading pause and fall to 0 over a
// trailing one (where the options say the utterance starts and ends), so that the mouth is at rest there (a
// clip never opens or closes on an open mouth), however far a Gaussian reaches.
std::vector<double> closure_gains(const std::vector<BlendSegment>& segments, double start, double rate, size_t count,
                                  const BlendOptions& options) {
  std::vector<double> gain(count, 1.0);
  if (segments.empty()) return gain;
  auto time_of = [&](size_t k) { return start + static_cast<double>(k) / rate; };
  const BlendSegment &front = segments.front(), &back = segments.back();
  // The fall ends at the last sample, which can come before the timeline's end (frames k / fps).
  const double rest = count > 0 ? std::min(back.end, time_of(count - 1)) : back.end;
  for (size_t k = 0; k < count; ++k) {
    const double t = time_of(k);
    if (options.rest_at_start && front.group == kPause && t < front.end && front.end > front.start) gain[k] *= raised_cosine((t - front.start) / (front.end - front.start));
    if (options.rest_at_end && back.group == kPause && t > back.start && rest > back.start) gain[k] *= raised_cosine((rest - t) / (rest - back.start));
  }
  if (!options.close_bilabials) return gain;
  for (const BlendSegment& s : segments) {
    if (s.group != "bilabial") continue;
    const PhoneSegment bilabial{s.start, s.end, {}, {}};
    const double centre = (s.start + s.end) / 2, reach = closure_reach(bilabial);
    const double first = std::max(0.0, std::ceil((centre - reach - start) * rate));
    for (size_t k = static_cast<size_t>(first); k < count && start + static_cast<double>(k) / rate <= centre + reach; ++k)
      gain[k] *= closure_factor(start + static_cast<double>(k) / rate, bilabial);
  }
  return gain;
}

// The target of a vowel segment, or -1.
long target_index(const std::vector<BlendTarget>& targets, const std::string& group) {
  for (size_t n = 0; n < targets.size(); ++n)
    if (targets[n].name == group) return static_cast<long>(n);
  return -1;
}

// A consonant no target is made for (a rig's own closed-mouth shape can be made for bilabials): the
// lips there are on their way between vowels (BlendOptions::coarticulate_consonants).
bool between_vowels(const BlendSegment& segment, const std::vector<BlendTarget>& targets) {
  if (segment.group == kPause) return false;
  for (const BlendTarget& t : targets)
    if (t.name == segment.group || std::find(t.groups.begin(), t.groups.end(), segment.group) != t.groups.end()) return false;
  return true;
}

// The target of the Gaussian of the consonants segments[first, last]: the vowel they lead into, or, before
// a pause or the end, the vowel they follow; -1 if neither is there, or its target has no shape to show (a
// model that never saw the vowel).
long coarticulated_target(const std::vector<BlendSegment>& segments, const std::vector<BlendTarget>& targets, size_t first, size_t last) {
  long n = last + 1 < segments.size() ? target_index(targets, segments[last + 1].group) : -1;
  if (n < 0 && first > 0) n = target_index(targets, segments[first - 1].group);
  return n >= 0 && dot(targets[static_cast<size_t>(n)].shape, targets[static_cast<size_t>(n)].shape) > 0 ? n : -1;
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

BlendFit fit_blend_weights(const LipTrajectory& estimate, const std::vector<BlendSegment>& segments,
                           const std::vector<BlendTarget>& targets, double fps, double duration,
                           const BlendOptions& options) {
  const size_t stride = std::max<size_t>(1, static_cast<size_t>(std::lround(estimate.sample_rate / kFitRate)));
  LipTrajectory trajectory{estimate.start_time, estimate.sample_rate / static_cast<double>(stride), {}};
  for (size_t k = 0; k < estimate.samples.size(); k += stride) trajectory.samples.push_back(estimate.samples[k]);
  const std::vector<double> fit_gain = closure_gains(segments, trajectory.start_time, trajectory.sample_rate,
                                                     trajectory.samples.size(), options);
  const double reach = kSupportSigmas * options.max_sigma;
  // Windows meet in the middle of pauses long enough that no Gaussian of one reaches a sample of the next:
  // fitting them one by one is then exactly the fit of the whole.
  std::vector<double> splits;
  for (const BlendSegment& s : segments)
    if (s.group == kPause && s.end - s.start >= 2 * reach) splits.push_back((s.start + s.end) / 2);

  std::vector<std::vector<Component>> windows(splits.size() + 1);
  std::vector<std::vector<std::array<double, 3>>> starts(splits.size() + 1);  // amplitude, centre, sigma
  auto add = [&](size_t window, size_t n, double lo, double hi, double centre, double sigma) {
    const BlendTarget& target = targets[n];
    Component c;
    c.target = n;
    c.shape = target.shape;
    c.closes = std::find(target.groups.begin(), target.groups.end(), "bilabial") == target.groups.end();
    c.lo = lo, c.hi = hi;
    starts[window].push_back({dot(trajectory.at(centre), target.shape) / dot(target.shape, target.shape), centre, sigma});
    windows[window].push_back(c);
  };
  for (size_t i = 0; i < segments.size(); ++i) {
    const BlendSegment& s = segments[i];
    const double length = s.end - s.start;
    const size_t window = static_cast<size_t>(std::upper_bound(splits.begin(), splits.end(), (s.start + s.end) / 2) - splits.begin());
    if (options.coarticulate_consonants && between_vowels(s, targets)) {
      size_t last = i;
      while (last + 1 < segments.size() && between_vowels(segments[last + 1], targets)) ++last;
      if (const long n = coarticulated_target(segments, targets, i, last); n >= 0) {
        const double end = segments[last].end;
        add(window, static_cast<size_t>(n), s.start, end, (s.start + end) / 2, std::max(options.min_sigma, (end - s.start) / 2));
      }
      i = last;
      continue;
    }
    for (size_t n = 0; n < targets.size(); ++n) {
      const BlendTarget& target = targets[n];
      if (dot(target.shape, target.shape) <= 0 || std::find(target.groups.begin(), target.groups.end(), s.group) == target.groups.end()) continue;
      const int count = std::max(1, static_cast<int>(std::lround(length / options.gaussian_spacing)));
      const double share = length / count;
      for (int m = 0; m < count; ++m) {
        const double lo = s.start + m * share, hi = lo + share;
        add(window, n, lo, hi, (lo + hi) / 2, share / 2);
      }
    }
  }

  BlendFit out;
  out.weights.fps = fps;
  for (const BlendTarget& t : targets) out.weights.targets.push_back(t.name);
  const size_t frames = static_cast<size_t>(std::floor(duration * fps + 1e-9)) + 1;
  out.weights.weights.assign(targets.size(), std::vector<double>(frames, 0.0));
  const std::vector<double> frame_gain = closure_gains(segments, 0, fps, frames, options);
  for (size_t w = 0; w < windows.size(); ++w) {
    const size_t begin = w == 0 ? 0 : sample_index(trajectory, splits[w - 1]);
    const size_t end = w == splits.size() ? trajectory.samples.size() : sample_index(trajectory, splits[w]);
    // Components are placed in segment order and, within a segment, per target; ordering by their bounds
    // keeps the normal equations banded.
    const WindowFit fit(trajectory, fit_gain, begin, end, options);
    for (size_t g = 0; g < windows[w].size(); ++g) fit.start(windows[w][g], starts[w][g][0], starts[w][g][1], starts[w][g][2]);
    std::stable_sort(windows[w].begin(), windows[w].end(), [](const Component& a, const Component& b) { return a.lo < b.lo; });
    fit.fit(windows[w]);
    for (const Component& c : windows[w]) {
      out.components.push_back({c.target, c.amplitude, c.centre, c.sigma});
      auto& weight = out.weights.weights[c.target];
      const double first = std::max(0.0, std::ceil((c.centre - kSupportSigmas * c.sigma) * fps));
      for (size_t k = static_cast<size_t>(first); k < frames && static_cast<double>(k) / fps <= c.centre + kSupportSigmas * c.sigma; ++k)
        weight[k] += (c.closes ? frame_gain[k] : 1.0) * c.amplitude * gaussian(static_cast<double>(k) / fps, c.centre, c.sigma);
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
