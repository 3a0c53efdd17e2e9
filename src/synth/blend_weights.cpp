#include "synth/blend_weights.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "model/vocalic_units.h"
#include "phones/phone_set.h"
#include "synth/gaussian_fit.h"
#include "synth/lip_motion.h"

namespace vocalip {
namespace {

constexpr double kTargetQuantile = 0.9;
// The fit sees the trajectory at this rate: lips move below 10 Hz, and the narrowest Gaussian (min_sigma,
// 30 ms) still spans several samples. (50 Hz fitted no better on the development split, at 1.4 times the cost.)
constexpr double kFitRate = 100.0 / 3;

double dot(const LipSample& a, const LipSample& b) { return a.width * b.width + a.height * b.height; }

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
    const double centre = closure_centre(bilabial, options.closure_lead), reach = closure_reach(bilabial);
    const double first = std::max(0.0, std::ceil((centre - reach - start) * rate));
    for (size_t k = static_cast<size_t>(first); k < count && start + static_cast<double>(k) / rate <= centre + reach; ++k)
      gain[k] *= closure_factor(start + static_cast<double>(k) / rate, bilabial, options.closure_lead);
  }
  return gain;
}

// A model that never saw a vowel has a zero shape for it: there is nothing to show, and its fit would divide by zero.
bool has_shape(const BlendTarget& target) { return dot(target.shape, target.shape) > 0; }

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
  return n >= 0 && has_shape(targets[static_cast<size_t>(n)]) ? n : -1;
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

  std::vector<std::vector<BlendComponent>> windows(splits.size() + 1);
  std::vector<std::vector<std::array<double, 3>>> starts(splits.size() + 1);  // amplitude, centre, sigma
  auto add = [&](size_t window, size_t n, double lo, double hi, double centre, double sigma) {
    const BlendTarget& target = targets[n];
    BlendComponent c;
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
        const double end = segments[last].end, centre = (s.start + end) / 2;
        const double sigma = std::max(options.min_sigma, (end - s.start) / 2);
        add(window, static_cast<size_t>(n), s.start, end, centre, sigma);
        const bool between_two = i > 0 && last + 1 < segments.size() && target_index(targets, segments[i - 1].group) >= 0 &&
                                 target_index(targets, segments[last + 1].group) >= 0;
        if (between_two)
          for (const std::string& name : options.consonant_targets)
            if (const long o = target_index(targets, name); o >= 0 && o != n && has_shape(targets[static_cast<size_t>(o)]))
              add(window, static_cast<size_t>(o), s.start, end, centre, sigma);
      }
      i = last;
      continue;
    }
    for (size_t n = 0; n < targets.size(); ++n) {
      const BlendTarget& target = targets[n];
      if (!has_shape(target) || std::find(target.groups.begin(), target.groups.end(), s.group) == target.groups.end()) continue;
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
    for (size_t g = 0; g < windows[w].size(); ++g)
      start_component(windows[w][g], starts[w][g][0], starts[w][g][1], starts[w][g][2], options);
    std::stable_sort(windows[w].begin(), windows[w].end(),
                     [](const BlendComponent& a, const BlendComponent& b) { return a.lo < b.lo; });
    fit_components(trajectory, fit_gain, begin, end, options, windows[w]);
    for (const BlendComponent& c : windows[w]) {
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
