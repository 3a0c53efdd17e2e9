#include "training/unit_candidates.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>

#include "model/vocalic_units.h"

namespace vocalip {
namespace {

constexpr double kMinVowelSeconds = 0.02;

// A unit's trajectory from the frames, or the reason it cannot be made.
class UnitCutter {
 public:
  UnitCutter(const std::vector<ScaledFrame>& frames, const SpeakerModel& speaker, std::array<uint16_t, 3> samples)
      : frames_(frames), speaker_(speaker), samples_(samples) {
    std::vector<double> steps;
    for (size_t i = 1; i < frames.size(); ++i) steps.push_back(frames[i].time - frames[i - 1].time);
    frame_step_ = steps.empty() ? 0 : median(steps);
  }

  // Empty string on success (unit filled in), else the drop reason.
  std::string cut(const VocalicSpan& span, Unit& unit) const {
    if (span.duration(kVowelPart) < kMinVowelSeconds) return "vowel_too_short";
    if (frames_.empty() || span.bounds[0] < frames_.front().time || span.bounds[3] > frames_.back().time)
      return "outside_lip_track";
    // Every frame that the interpolation touches must be measured (bridged gaps count as measured).
    auto first = std::lower_bound(frames_.begin(), frames_.end(), span.bounds[0] - frame_step_,
                                  [](const ScaledFrame& f, double t) { return f.time < t; });
    for (auto f = first; f != frames_.end() && f->time <= span.bounds[3] + frame_step_; ++f)
      if (!f->valid) return "invalid_frames";
    for (int part = 0; part < 3; ++part) {
      unit.durations[part] = static_cast<float>(span.duration(part));
      unit.parts[part].clear();
      const int n = samples_[part];
      for (int k = 0; k < n; ++k) {
        double tau = n == 1 ? 0.5 : static_cast<double>(k) / (n - 1);
        unit.parts[part].push_back(at(span.bounds[part] + tau * span.duration(part)));
      }
    }
    return {};
  }

 private:
  LipPoint at(double t) const {
    auto next = std::lower_bound(frames_.begin(), frames_.end(), t, [](const ScaledFrame& f, double v) { return f.time < v; });
    if (next == frames_.begin()) return displacement(*next, *next, 0);
    if (next == frames_.end()) return displacement(frames_.back(), frames_.back(), 0);
    const ScaledFrame& a = *(next - 1);
    return displacement(a, *next, (t - a.time) / (next->time - a.time));
  }
  LipPoint displacement(const ScaledFrame& a, const ScaledFrame& b, double u) const {
    double w = a.width + u * (b.width - a.width), h = a.height + u * (b.height - a.height);
    return {static_cast<float>((w - speaker_.neutral_width) / speaker_.width_scale),
            static_cast<float>((h - speaker_.neutral_height) / speaker_.height_scale)};
  }

  const std::vector<ScaledFrame>& frames_;
  const SpeakerModel& speaker_;
  std::array<uint16_t, 3> samples_;
  double frame_step_ = 0;
};

// The vowel sample furthest from neutral: where the mouth reaches for the vowel's target.
LipPoint peak_of(const Unit& unit) {
  LipPoint best;
  float best_norm = -1;
  for (const LipPoint& p : unit.parts[kVowelPart]) {
    float norm = p.width * p.width + p.height * p.height;
    if (norm > best_norm) best_norm = norm, best = p;
  }
  return best;
}

// Extremes of the whole trajectory: what a mistracked frame or a misaligned phone shows up in.
std::array<double, 4> outlier_features(const Unit& unit) {
  std::array<double, 4> f = {-1e9, 1e9, -1e9, 1e9};
  for (const auto& part : unit.parts)
    for (const LipPoint& p : part) {
      f[0] = std::max<double>(f[0], p.height), f[1] = std::min<double>(f[1], p.height);
      f[2] = std::max<double>(f[2], p.width), f[3] = std::min<double>(f[3], p.width);
    }
  return f;
}

// Marks outliers among the candidates of one speaker, per vowel target.
std::vector<bool> find_outliers(const std::vector<UnitCandidate>& candidates, double sigmas) {
  constexpr size_t kMinToJudge = 8;
  constexpr double kMinSpread = 0.05;  // model units: below this, differences are tracking noise
  std::vector<bool> outlier(candidates.size(), false);
  std::map<std::string, std::vector<size_t>> by_target;
  for (size_t i = 0; i < candidates.size(); ++i) by_target[candidates[i].default_target].push_back(i);
  for (const auto& [target, members] : by_target) {
    if (members.size() < kMinToJudge) continue;
    for (int k = 0; k < 4; ++k) {
      std::vector<double> values;
      for (size_t i : members) values.push_back(outlier_features(candidates[i].unit)[k]);
      double med = median(values);
      std::vector<double> deviations;
      for (double v : values) deviations.push_back(std::abs(v - med));
      double spread = std::max(kMinSpread, 1.4826 * median(deviations));
      for (size_t j = 0; j < members.size(); ++j)
        if (std::abs(values[j] - med) > sigmas * spread) outlier[members[j]] = true;
    }
  }
  return outlier;
}

double trajectory_distance(const Unit& a, const Unit& b) {
  double sum = 0;
  for (int part = 0; part < 3; ++part)
    for (size_t k = 0; k < a.parts[part].size(); ++k) {
      double dw = a.parts[part][k].width - b.parts[part][k].width;
      double dh = a.parts[part][k].height - b.parts[part][k].height;
      sum += dw * dw + dh * dh;
    }
  return sum;
}

// Up to k representatives of a pool: greedy facility location (each step adds the instance that most reduces the
// weighted sum of every member's distance to its nearest pick), starting from the medoid. Deterministic: ties go to
// the earlier member. Returns positions in `pool`, in pool order. Pools beyond kMaxSelectionPool are thinned to every
// s-th member first, so the distance matrix stays small (quadratic memory) however large the corpus.
constexpr size_t kMaxSelectionPool = 2000;

}  // namespace

std::vector<size_t> pick_representatives(const std::vector<const Unit*>& pool, const std::vector<double>& weight, size_t k) {
  std::vector<size_t> members;
  const size_t stride = (pool.size() + kMaxSelectionPool - 1) / kMaxSelectionPool;
  for (size_t i = 0; i < pool.size(); i += std::max<size_t>(stride, 1)) members.push_back(i);
  const size_t n = members.size();
  if (n <= k) return members;
  std::vector<double> distance(n * n, 0);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      distance[i * n + j] = distance[j * n + i] = trajectory_distance(*pool[members[i]], *pool[members[j]]);
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  std::vector<bool> chosen(n, false);
  for (size_t step = 0; step < k; ++step) {
    size_t best = n;
    double best_cost = std::numeric_limits<double>::infinity();
    for (size_t c = 0; c < n; ++c) {
      if (chosen[c]) continue;
      double cost = 0;
      for (size_t i = 0; i < n; ++i) cost += weight[members[i]] * std::min(nearest[i], distance[i * n + c]);
      if (cost < best_cost) best_cost = cost, best = c;
    }
    chosen[best] = true;
    for (size_t i = 0; i < n; ++i) nearest[i] = std::min(nearest[i], distance[i * n + best]);
  }
  std::vector<size_t> picks;
  for (size_t i = 0; i < n; ++i)
    if (chosen[i]) picks.push_back(members[i]);
  return picks;
}

SpeakerUnits cut_speaker_units(const std::string& name, const std::vector<const TrainingUtterance*>& utterances,
                               uint32_t speaker_index, const TrainingOptions& options) {
  std::vector<std::vector<ScaledFrame>> frames;
  frames.reserve(utterances.size());
  std::vector<SpeakerTake> takes;
  for (const TrainingUtterance* u : utterances) {
    frames.push_back(scaled_frames(u->lips));
    if (!u->timeline.low_confidence) takes.push_back({&frames.back(), &u->timeline});
  }
  SpeakerUnits out;
  SpeakerModel& speaker = out.speaker;
  speaker = speaker_normalisation(name, takes);

  std::vector<UnitCandidate> candidates;
  for (size_t k = 0; k < utterances.size(); ++k) {
    const TrainingUtterance* u = utterances[k];
    auto spans = vocalic_spans(u->timeline);
    speaker.units_found += static_cast<uint32_t>(spans.size());
    if (u->timeline.low_confidence) {
      speaker.dropped["low_confidence_alignment"] += static_cast<uint32_t>(spans.size());
      continue;
    }
    ++speaker.utterances;
    UnitCutter cutter(frames[k], speaker, options.samples_per_part);
    for (const VocalicSpan& span : spans) {
      UnitCandidate c;
      c.language = u->timeline.language;
      c.default_target = span.target;
      c.unit.key = {span.left, span.target, span.right};
      c.unit.phone = span.phone;
      c.unit.phone_part = span.part;
      c.unit.speaker = speaker_index;
      c.unit.utterance = u->id;
      c.unit.start = static_cast<float>(span.bounds[0]);
      if (std::string reason = cutter.cut(span, c.unit); !reason.empty()) {
        ++speaker.dropped[reason];
        continue;
      }
      c.peak = peak_of(c.unit);
      candidates.push_back(std::move(c));
    }
  }
  auto outlier = find_outliers(candidates, options.outlier_sigmas);
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (outlier[i]) {
      ++speaker.dropped["outlier_trajectory"];
      continue;
    }
    ++speaker.units_accepted;
    out.accepted.push_back(std::move(candidates[i]));
  }
  return out;
}

}  // namespace vocalip
