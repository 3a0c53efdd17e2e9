#include "synth/lip_motion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "phones/phone_set.h"
#include "synth/instance_selection.h"
#include "synth/timeline_check.h"
#include "synth/unit_scales.h"

namespace vocalip {

double raised_cosine(double u) {
  if (u <= 0) return 0;
  if (u >= 1) return 1;
  return 0.5 - 0.5 * std::cos(std::numbers::pi * u);
}

namespace {

constexpr double kStep = 1.0 / kLipMotionRate;
// A source part shorter than this has no shape to stretch (a unit cut at the edge of its utterance).
constexpr double kMinSourceSeconds = 1e-3;
// Each round lowers E and there are finitely many instance choices; in practice two or three rounds settle.
constexpr int kMaxSelectionRounds = 8;
// A candidate less probable than this is left out of a span's mean (it would move a sample by less than 1e-3
// of its range, and warping every candidate again costs as much as the selection).
constexpr double kNegligibleMarginal = 1e-3;

long grid_floor(double t) { return static_cast<long>(std::floor(t * kLipMotionRate + 1e-9)); }
long grid_ceil(double t) { return static_cast<long>(std::ceil(t * kLipMotionRate - 1e-9)); }
double grid_time(long k) { return static_cast<double>(k) * kStep; }

double dot(const LipSample& a, const LipSample& b) { return a.width * b.width + a.height * b.height; }

double target_cost(const Unit& unit, const VocalicSpan& span, const LipMotionOptions& options) {
  double cost = unit.phone == span.phone && unit.phone_part == span.part ? 0 : options.phone_mismatch_cost;
  for (int part = 0; part < 3; ++part) {
    const double source = unit.durations[part], target = span.duration(part);
    if (source >= kMinSourceSeconds && target > 0)
      cost += options.duration_mismatch_cost * std::pow(std::log(target / source), 2);
  }
  return cost;
}

// Per candidate, the mean squared distance (over every sample of the three parts) of its trajectory from the
// candidates' per-sample median: how atypical it is of its key. The median, because the representatives
// include the key's unusual instances on purpose (training picks them to cover the pool).
std::vector<double> atypicality(const UnitModel& model, const std::vector<uint32_t>& candidates) {
  const auto median_of = [](std::vector<double>& v) {
    const auto middle = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), middle, v.end());
    return *middle;
  };
  std::vector<double> out(candidates.size(), 0);
  if (candidates.size() < 3) return out;
  size_t samples = 0;
  std::vector<double> widths, heights;
  for (int part = 0; part < 3; ++part)
    for (size_t k = 0; k < model.samples_per_part[part]; ++k) {
      widths.clear(), heights.clear();
      for (uint32_t u : candidates) {
        const LipPoint& p = model.units[u].parts[part][k];
        widths.push_back(p.width), heights.push_back(p.height);
      }
      const double median_width = median_of(widths), median_height = median_of(heights);
      for (size_t c = 0; c < candidates.size(); ++c) {
        const LipPoint& p = model.units[candidates[c]].parts[part][k];
        out[c] += std::pow(p.width - median_width, 2) + std::pow(p.height - median_height, 2);
      }
      ++samples;
    }
  for (double& v : out) v /= static_cast<double>(samples);
  return out;
}

// Normalised time in [0, 1] of part `part` at offset u from its start, when the source part lasted `source`
// seconds and the new one lasts `target` seconds (see LipMotionOptions::max_stretch).
double part_time(int part, double u, double source, double target, double max_stretch) {
  const double played = max_stretch * source;
  if (source < kMinSourceSeconds || target <= played) return std::clamp(u / target, 0.0, 1.0);
  const double hold = target - played;
  switch (part) {
    case kLeftPart:  // the approach to the vowel happens at the vowel end of the context
      return std::clamp((u - hold) / played, 0.0, 1.0);
    case kVowelPart:  // open, hold the middle, close
      if (u < played / 2) return std::max(u, 0.0) / played;
      if (u < played / 2 + hold) return 0.5;
      return std::min((u - hold) / played, 1.0);
    default:
      return std::clamp(u / played, 0.0, 1.0);
  }
}

LipSample sample_part(const std::vector<LipPoint>& samples, double tau) {
  const double pos = tau * static_cast<double>(samples.size() - 1);
  const size_t i = std::min(static_cast<size_t>(pos), samples.size() - 2);
  const double u = pos - static_cast<double>(i);
  const LipPoint& a = samples[i];
  const LipPoint& b = samples[i + 1];
  return {a.width + u * (b.width - a.width), a.height + u * (b.height - a.height)};
}

// A unit time-warped onto a span, on the grid t_k = k / kLipMotionRate, with its derivative; it holds its
// end values beyond the sampled range.
struct WarpedUnit {
  long first = 0;
  std::vector<LipSample> values, slopes;

  const LipSample& at(long k) const {
    const long last = first + static_cast<long>(values.size()) - 1;
    return values[static_cast<size_t>(std::clamp(k, first, last) - first)];
  }
};

// Adds weight times the unit warped onto the span to sum[k - first] for k in [first, last].
void add_warped(const Unit& unit, const std::array<double, 4>& bounds, long first, long last, double max_stretch, double weight,
                std::vector<LipSample>& sum) {
  for (long k = first; k <= last; ++k) {
    const double t = grid_time(k);
    int part = kVowelPart;
    if (t < bounds[1] && bounds[1] > bounds[0])
      part = kLeftPart;
    else if (t > bounds[2] && bounds[3] > bounds[2])
      part = kRightPart;
    const double target = bounds[part + 1] - bounds[part];
    const double tau = target > 0 ? part_time(part, t - bounds[part], unit.durations[part], target, max_stretch)
                                  : (t < bounds[part] ? 0.0 : 1.0);
    const LipSample v = sample_part(unit.parts[part], tau);
    LipSample& out = sum[static_cast<size_t>(k - first)];
    out.width += weight * v.width, out.height += weight * v.height;
  }
}

WarpedUnit warp(const Unit& unit, const std::array<double, 4>& bounds, long first, long last, double max_stretch) {
  WarpedUnit out;
  out.first = first;
  out.values.resize(static_cast<size_t>(last - first + 1));
  add_warped(unit, bounds, first, last, max_stretch, 1, out.values);
  const size_t n = out.values.size();
  out.slopes.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const LipSample& a = out.values[k > 0 ? k - 1 : 0];
    const LipSample& b = out.values[std::min(k + 1, n - 1)];
    const double span = (static_cast<double>(std::min(k + 1, n - 1)) - static_cast<double>(k > 0 ? k - 1 : 0)) * kStep;
    out.slopes[k] = {(b.width - a.width) / span, (b.height - a.height) / span};
  }
  return out;
}

// Where units i and i+1 meet. Joined units cross-fade over [lo, hi], at least min_overlap long; others are
// separated by a pause that the relaxation fills.
struct Overlap {
  bool joined = false;
  double lo = 0, hi = 0;
};

Overlap overlap_of(const VocalicSpan& left, const VocalicSpan& right, double min_overlap) {
  const double end = left.bounds[3], start = right.bounds[0];
  if (start >= end + min_overlap) return {};
  const double centre = (start + end) / 2, half = std::max((end - start) / 2, min_overlap / 2);
  return {true, centre - half, centre + half};
}

// The inner product of eq. 1 over an overlap: value term (D) plus derivative term (G). Both units were
// warped over the whole overlap.
double inner(const WarpedUnit& x, const WarpedUnit& y, const Overlap& overlap, double tau2) {
  double sum = 0;
  const long first = grid_ceil(overlap.lo), last = grid_floor(overlap.hi);
  const LipSample *xv = &x.values[static_cast<size_t>(first - x.first)], *xs = &x.slopes[static_cast<size_t>(first - x.first)];
  const LipSample *yv = &y.values[static_cast<size_t>(first - y.first)], *ys = &y.slopes[static_cast<size_t>(first - y.first)];
  for (long k = 0; k <= last - first; ++k) sum += dot(xv[k], yv[k]) + tau2 * dot(xs[k], ys[k]);
  return sum * kStep;
}

// P, Q, R of every candidate pair across overlap i (unit_scales.h), for all candidates of both units.
OverlapTerms overlap_terms(const std::vector<WarpedUnit>& left, const std::vector<WarpedUnit>& right, const Overlap& overlap,
                           double tau2) {
  OverlapTerms terms;
  if (!overlap.joined) return terms;
  for (const WarpedUnit& x : left) terms.self_left.push_back(inner(x, x, overlap, tau2));
  for (const WarpedUnit& y : right) terms.self_right.push_back(inner(y, y, overlap, tau2));
  for (const WarpedUnit& x : left)
    for (const WarpedUnit& y : right) terms.cross.push_back(inner(x, y, overlap, tau2));
  return terms;
}

// What span i plays (values only: the cross-fade needs no slopes): its chosen candidate, or with a selection
// temperature the mean of its candidates weighted by their marginals (those below kNegligibleMarginal left out).
WarpedUnit span_unit(const UnitModel& model, const std::vector<uint32_t>& candidates, size_t chosen,
                     const std::vector<double>* marginals, const VocalicSpan& span, std::pair<long, long> range,
                     double max_stretch) {
  WarpedUnit out;
  out.first = range.first;
  out.values.resize(static_cast<size_t>(range.second - range.first + 1));
  if (!marginals) {
    add_warped(model.units.at(candidates[chosen]), span.bounds, range.first, range.second, max_stretch, 1, out.values);
    return out;
  }
  double total = 0;
  for (size_t c = 0; c < candidates.size(); ++c)
    if ((*marginals)[c] >= kNegligibleMarginal) total += (*marginals)[c];
  for (size_t c = 0; c < candidates.size(); ++c)
    if ((*marginals)[c] >= kNegligibleMarginal)
      add_warped(model.units.at(candidates[c]), span.bounds, range.first, range.second, max_stretch, (*marginals)[c] / total,
                 out.values);
  return out;
}

// Fills the grid points no unit covers: from the last covered value the mouth relaxes to neutral, and from
// neutral it moves to the next covered value, each within relax_seconds (or the gap, if shorter).
void relax_in_pauses(std::vector<LipSample>& values, const std::vector<bool>& covered, long first_index, double relax_seconds,
                     bool rest_at_start, bool rest_at_end) {
  const size_t n = values.size();
  size_t k = 0;
  while (k < n) {
    if (covered[k]) {
      ++k;
      continue;
    }
    size_t end = k;
    while (end < n && !covered[end]) ++end;
    const bool has_before = k > 0, has_after = end < n;
    const double t_before = grid_time(first_index + static_cast<long>(k) - 1);
    const double t_after = grid_time(first_index + static_cast<long>(end));
    // At the start and end of the timeline the mouth is at rest: a leading or trailing pause moves between
    // neutral and the speech within its own length.
    const double t_first = grid_time(first_index), t_last = grid_time(first_index + static_cast<long>(n) - 1);
    const double relax = has_before && has_after      ? std::min(relax_seconds, t_after - t_before)
                         : has_after && rest_at_start ? std::min(relax_seconds, t_after - t_first)
                         : has_before && rest_at_end  ? std::min(relax_seconds, t_last - t_before)
                                                      : relax_seconds;
    const LipSample before = has_before ? values[k - 1] : LipSample{};
    const LipSample after = has_after ? values[end] : LipSample{};
    for (size_t g = k; g < end; ++g) {
      const double t = grid_time(first_index + static_cast<long>(g));
      const double keep_before = has_before ? 1 - raised_cosine((t - t_before) / relax) : 0;
      const double keep_after = has_after ? 1 - raised_cosine((t_after - t) / relax) : 0;
      values[g] = {before.width * keep_before + after.width * keep_after,
                   before.height * keep_before + after.height * keep_after};
    }
    k = end;
  }
}

// Keeps the lips below max_speed (model units per second) in width and height: a unit warped onto a much
// shorter span plays its motion faster than lips move. The mean of the trajectory limited forwards in time
// and limited backwards: each keeps every step within the bound, so their mean does too, and neither
// direction of time is favoured (a one-way limiter would delay the motion). A pinned end is at rest
// (neutral) where the timeline starts or ends on a pause, even where a unit's pause context covers all of a
// short pause: the result is clamped into what is reachable from rest at that speed, and clamping between
// bounds that move no faster keeps every step within the bound.
void limit_speed(std::vector<LipSample>& values, double max_speed, bool pin_start, bool pin_end) {
  const size_t n = values.size();
  if (!(max_speed > 0) || n < 2) return;
  const double step = max_speed / kLipMotionRate;
  auto follow = [step](double from, double to) { return std::clamp(to, from - step, from + step); };
  std::vector<LipSample> forward = values, backward = values;
  for (size_t k = 1; k < n; ++k)
    forward[k] = {follow(forward[k - 1].width, forward[k].width), follow(forward[k - 1].height, forward[k].height)};
  for (size_t k = n - 1; k-- > 0;)
    backward[k] = {follow(backward[k + 1].width, backward[k].width), follow(backward[k + 1].height, backward[k].height)};
  auto reachable = [&](double value, size_t k) {
    double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
    const double from_start = static_cast<double>(k) * step, to_end = static_cast<double>(n - 1 - k) * step;
    if (pin_start) lo = std::max(lo, -from_start), hi = std::min(hi, from_start);
    if (pin_end) lo = std::max(lo, -to_end), hi = std::min(hi, to_end);
    return std::clamp(value, lo, hi);  // lo <= 0 <= hi: rest is reachable from both ends
  };
  for (size_t k = 0; k < n; ++k)
    values[k] = {reachable((forward[k].width + backward[k].width) / 2, k),
                 reachable((forward[k].height + backward[k].height) / 2, k)};
}

// Pulls the height to 0 around closure_centre of every bilabial segment whose estimate does not close.
void enforce_bilabial_closures(const Timeline& timeline, LipTrajectory& trajectory, double closed_height, double lead) {
  const long first = grid_floor(trajectory.start_time);
  const long last = first + static_cast<long>(trajectory.samples.size()) - 1;
  auto height_at = [&](long k) -> double& {
    return trajectory.samples[static_cast<size_t>(std::clamp(k, first, last) - first)].height;
  };
  for (size_t s = 0; s < timeline.segments.size(); ++s) {
    if (lip_group(timeline, s) != "bilabial") continue;
    const PhoneSegment& segment = timeline.segments[s];
    const double centre = closure_centre(segment, lead);
    double lowest = height_at(std::lround((segment.start + segment.end) / 2 * kLipMotionRate));
    for (long k = grid_ceil(segment.start); k <= grid_floor(segment.end); ++k) lowest = std::min(lowest, height_at(k));
    if (lowest <= closed_height) continue;
    const double reach = closure_reach(segment);
    for (long k = std::max(first, grid_floor(centre - reach)); k <= std::min(last, grid_ceil(centre + reach)); ++k)
      height_at(k) *= closure_factor(grid_time(k), segment, lead);
  }
}

}  // namespace

LipMotion estimate_lip_motion(const Timeline& timeline, const UnitModel& model, const LipMotionOptions& options) {
  check_timeline(timeline);
  const std::vector<VocalicSpan> spans = vocalic_spans(timeline);
  const size_t n = spans.size();
  LipMotion motion;

  // Candidates of every span, warped onto it over the span plus both cross-fade windows. Only two spans'
  // warped candidates are held at a time, for the terms of the overlap between them (all of them at once took
  // 50 MB for 10 minutes of speech); the chosen ones are warped again for the cross-fade.
  std::vector<Overlap> overlaps;
  for (size_t i = 0; i + 1 < n; ++i) overlaps.push_back(overlap_of(spans[i], spans[i + 1], options.min_overlap));
  std::vector<std::vector<uint32_t>> candidates(n);
  std::vector<std::pair<long, long>> warp_range(n);  // grid indices each span's candidates are warped over
  std::vector<WarpedUnit> previous, current;
  SelectionProblem problem;
  problem.counts.resize(n);
  problem.target_costs.resize(n);
  std::vector<std::vector<double>>& target_costs = problem.target_costs;
  std::map<const KeyInstances*, std::vector<double>> atypicality_of;
  const double tau2 = options.gradient_time_scale * options.gradient_time_scale;
  for (size_t i = 0; i < n; ++i) {
    const VocalicSpan& span = spans[i];
    PlacedUnit placed{span, {span.left, vowel_target(model, timeline.language, span.phone, span.part), span.right}, 0, 0, 1};
    const UnitLookup found = find_units(model, placed.key);
    placed.backoff = found.backoff;
    candidates[i] = found.instances->units;
    if (options.selection == UnitSelection::FirstInstance) candidates[i].resize(1);
    // Both overlaps whole: an overlap stretched to min_overlap around a very short unit reaches past its
    // other end.
    double lo = span.bounds[0], hi = span.bounds[3];
    for (const Overlap* o : {i > 0 ? &overlaps[i - 1] : nullptr, i + 1 < n ? &overlaps[i] : nullptr})
      if (o && o->joined) lo = std::min(lo, o->lo), hi = std::max(hi, o->hi);
    for (uint32_t u : candidates[i]) target_costs[i].push_back(target_cost(model.units.at(u), span, options));
    if (options.typicality_cost > 0 && candidates[i].size() == found.instances->units.size()) {
      // Spans of one key share their candidates: each key's atypicality is worked out once a timeline.
      auto [cached, added] = atypicality_of.try_emplace(found.instances);
      if (added) cached->second = atypicality(model, candidates[i]);
      for (size_t c = 0; c < cached->second.size(); ++c) target_costs[i][c] += options.typicality_cost * cached->second[c];
    }
    warp_range[i] = {grid_floor(lo) - 1, grid_ceil(hi) + 1};
    current.clear();
    for (uint32_t u : candidates[i])
      current.push_back(warp(model.units.at(u), span.bounds, warp_range[i].first, warp_range[i].second, options.max_stretch));
    if (i > 0) problem.terms.push_back(overlap_terms(previous, current, overlaps[i - 1], tau2));
    std::swap(previous, current);
    problem.counts[i] = candidates[i].size();
    motion.units.push_back(std::move(placed));
  }

  std::vector<double> scales(n, 1.0);
  std::vector<size_t> choice;
  for (int round = 0; round < kMaxSelectionRounds; ++round) {
    std::vector<size_t> next = best_instances(problem, scales);
    if (next == choice) break;
    choice = std::move(next);
    const ScaleProblem scaling = scale_problem(problem, choice, options.scale_prior);
    scales = options.solver == ScaleSolver::Exact ? solve_scales_exact(scaling) : solve_scales_gradient_descent(scaling);
  }
  motion.cost = scale_cost(scale_problem(problem, choice, options.scale_prior), scales);
  for (size_t i = 0; i < n; ++i) motion.cost += target_costs[i][choice[i]];
  for (size_t i = 0; i < n; ++i) motion.units[i].unit = candidates[i][choice[i]], motion.units[i].scale = scales[i];

  std::vector<std::vector<double>> marginals;
  if (options.selection_temperature > 0) marginals = instance_marginals(problem, scales, options.selection_temperature);

  // Cross-fade the scaled units into one trajectory over the timeline.
  const long first = grid_floor(timeline.segments.front().start), last = grid_ceil(timeline.segments.back().end);
  const size_t length = static_cast<size_t>(last - first + 1);
  std::vector<LipSample> sum(length);
  std::vector<double> weight(length, 0);
  for (size_t i = 0; i < n; ++i) {
    const bool joined_before = i > 0 && overlaps[i - 1].joined, joined_after = i + 1 < n && overlaps[i].joined;
    const double own_lo = joined_before ? overlaps[i - 1].lo : spans[i].bounds[0];
    const double own_hi = joined_after ? overlaps[i].hi : spans[i].bounds[3];
    const WarpedUnit x = span_unit(model, candidates[i], choice[i], marginals.empty() ? nullptr : &marginals[i], spans[i],
                                   warp_range[i], options.max_stretch);
    for (long k = std::max(first, grid_ceil(own_lo)); k <= std::min(last, grid_floor(own_hi)); ++k) {
      const double t = grid_time(k);
      double share = 1;
      if (joined_before) share *= raised_cosine((t - overlaps[i - 1].lo) / (overlaps[i - 1].hi - overlaps[i - 1].lo));
      if (joined_after) share *= 1 - raised_cosine((t - overlaps[i].lo) / (overlaps[i].hi - overlaps[i].lo));
      const LipSample& v = x.at(k);
      const size_t g = static_cast<size_t>(k - first);
      sum[g].width += share * scales[i] * v.width;
      sum[g].height += share * scales[i] * v.height;
      weight[g] += share;
    }
  }
  std::vector<bool> covered(length);
  for (size_t g = 0; g < length; ++g) {
    covered[g] = weight[g] > 1e-9;
    if (covered[g]) sum[g] = {sum[g].width / weight[g], sum[g].height / weight[g]};
  }
  relax_in_pauses(sum, covered, first, options.relax_seconds, options.rest_at_start, options.rest_at_end);
  // At rest where the timeline starts / ends on a pause (relax_in_pauses does that unless a unit covers it).
  const bool pause_first = timeline.segments.front().phone == kPause, pause_last = timeline.segments.back().phone == kPause;
  limit_speed(sum, options.max_speed, options.rest_at_start && pause_first, options.rest_at_end && pause_last);
  motion.trajectory = {grid_time(first), kLipMotionRate, std::move(sum)};
  if (options.enforce_bilabial_closure)
    enforce_bilabial_closures(timeline, motion.trajectory, options.closed_height, options.closure_lead);
  return motion;
}

}  // namespace vocalip
