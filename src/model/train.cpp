#include "model/train.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "core/error.h"
#include "model/vocalic_units.h"
#include "phones/phone_set.h"

namespace vocalip {
namespace {

// Lips divided by the interocular distance: comparable across video sizes and speakers.
struct ScaledFrame {
  double time = 0;
  double width = 0;
  double height = 0;
  bool valid = false;
};

std::vector<ScaledFrame> scaled_frames(const LipTrack& track) {
  std::vector<ScaledFrame> out;
  out.reserve(track.frames.size());
  for (const LipFrame& f : track.frames)
    out.push_back({f.time, f.width / f.face_scale, f.inner_height / f.face_scale, f.valid});
  return out;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  double pos = q * static_cast<double>(values.size() - 1);
  size_t lo = static_cast<size_t>(pos);
  size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

double median(std::vector<double> values) { return quantile(std::move(values), 0.5); }

// Pause frames this far from speech show the relaxed mouth, not the opening before a word or the closing
// after it.
constexpr double kRelaxedPauseMargin = 0.1;
// A speaker's range is where the top 5 % of speech frames reach: robust to single mistracked frames.
constexpr double kRangeQuantile = 0.95;
constexpr double kMinVowelSeconds = 0.02;
// A vowel moves from its phone-set target to another only if its median peak is this much nearer the other
// target: near-ties (a and i open alike in stressed GRID letter names) are noise, not evidence.
constexpr double kReassignRatio = 0.7;

bool is_pause(const PhoneSegment& s) { return s.phone == kPause; }

struct SpeakerFrames {
  std::vector<double> pause_width, pause_height, speech_width, speech_height;
};

void collect_frames(const std::vector<ScaledFrame>& frames, const Timeline& timeline, SpeakerFrames& out) {
  size_t seg = 0;
  const auto& segs = timeline.segments;
  for (const ScaledFrame& f : frames) {
    if (!f.valid) continue;
    while (seg < segs.size() && segs[seg].end <= f.time) ++seg;
    if (seg == segs.size()) break;
    const PhoneSegment& s = segs[seg];
    if (f.time < s.start) continue;
    if (!is_pause(s)) {
      out.speech_width.push_back(f.width);
      out.speech_height.push_back(f.height);
      continue;
    }
    bool speech_before = seg > 0 && !is_pause(segs[seg - 1]);
    bool speech_after = seg + 1 < segs.size() && !is_pause(segs[seg + 1]);
    if ((speech_before && f.time - s.start < kRelaxedPauseMargin) || (speech_after && s.end - f.time < kRelaxedPauseMargin))
      continue;
    out.pause_width.push_back(f.width);
    out.pause_height.push_back(f.height);
  }
}

SpeakerModel normalisation_of(const std::string& name, const SpeakerFrames& frames) {
  if (frames.pause_width.empty())
    throw Error("speaker " + name + ": no validly tracked frame inside a pause, so the neutral mouth is unknown; "
                "give utterances with silence before or after the speech");
  if (frames.speech_width.empty()) throw Error("speaker " + name + ": no validly tracked frame during speech");
  SpeakerModel speaker;
  speaker.name = name;
  // Median of the relaxed pause frames: the closed mouth, robust to breaths and the odd open-mouthed pause.
  double w0 = median(frames.pause_width), h0 = median(frames.pause_height);
  std::vector<double> width_excursion;
  for (double w : frames.speech_width) width_excursion.push_back(std::abs(w - w0));
  double width_scale = quantile(width_excursion, kRangeQuantile);
  double height_scale = quantile(frames.speech_height, kRangeQuantile) - h0;
  if (!(width_scale > 1e-4) || !(height_scale > 1e-4))
    throw Error("speaker " + name + ": the lips hardly move between pauses and speech; check the lip tracks");
  speaker.neutral_width = static_cast<float>(w0);
  speaker.neutral_height = static_cast<float>(h0);
  speaker.width_scale = static_cast<float>(width_scale);
  speaker.height_scale = static_cast<float>(height_scale);
  return speaker;
}

struct Candidate {
  Unit unit;
  Language language = Language::English;
  std::string default_target;
  LipPoint peak;
};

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
std::vector<bool> find_outliers(const std::vector<Candidate>& candidates, double sigmas) {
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

// Up to k representatives of a pool: greedy facility location (each step adds the instance that most reduces
// the weighted sum of every member's distance to its nearest pick), starting from the medoid. Deterministic:
// ties go to the earlier member. Returns positions in `pool`, in pool order.
// Pools beyond kMaxSelectionPool are thinned to every s-th member first, so the distance matrix stays small
// (quadratic memory) however large the corpus.
constexpr size_t kMaxSelectionPool = 2000;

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

std::vector<std::string> vowel_target_names() {
  const PhoneSet& en = phone_set(Language::English);
  std::vector<std::string> names;
  for (const std::string& group : lip_groups()) {
    bool is_target = std::any_of(en.phones().begin(), en.phones().end(), [&](const PhoneInfo& p) {
      return std::find(p.targets.begin(), p.targets.end(), group) != p.targets.end();
    });
    if (is_target) names.push_back(group);
  }
  return names;
}

LipPoint median_point(const std::vector<LipPoint>& points) {
  std::vector<double> w, h;
  for (const LipPoint& p : points) w.push_back(p.width), h.push_back(p.height);
  return {static_cast<float>(median(w)), static_cast<float>(median(h))};
}

// K_n from the peaks of the monophthongs whose phone-set target is n; then each English vowel (each part of a
// diphthong) goes to the target nearest its own median peak.
void learn_targets(UnitModel& model, const std::vector<Candidate>& accepted, int min_peaks) {
  std::map<std::string, std::vector<LipPoint>> by_target;
  std::map<std::pair<std::string, int>, std::vector<LipPoint>> by_phone_part;
  const PhoneSet& english = phone_set(Language::English);
  for (const Candidate& c : accepted) {
    // Diphthong halves are short glides that rarely reach their target, so only monophthongs define K_n.
    const PhoneSet& set = c.language == Language::English ? english : phone_set(c.language);
    if (set.at(c.unit.phone).targets.size() == 1) by_target[c.default_target].push_back(c.peak);
    if (c.language == Language::English) by_phone_part[{c.unit.phone, c.unit.phone_part}].push_back(c.peak);
  }
  for (const std::string& name : vowel_target_names()) {
    TargetShape target{name, {}, 0};
    if (auto it = by_target.find(name); it != by_target.end()) {
      target.shape = median_point(it->second);
      target.peaks = static_cast<uint32_t>(it->second.size());
    }
    model.targets.push_back(target);
  }
  for (const PhoneInfo& phone : english.phones()) {
    if (phone.kind != PhoneKind::Vowel) continue;
    VowelTarget entry{phone.name, phone.targets, {}, {}};
    for (size_t part = 0; part < phone.targets.size(); ++part) {
      auto it = by_phone_part.find({phone.name, static_cast<int>(part)});
      uint32_t count = it == by_phone_part.end() ? 0 : static_cast<uint32_t>(it->second.size());
      entry.peaks.push_back(count);
      entry.learned.push_back(count >= static_cast<uint32_t>(min_peaks));
      if (!entry.learned.back()) continue;
      const LipPoint peak = median_point(it->second);
      auto distance_to = [&](const TargetShape& t) { return std::hypot(peak.width - t.shape.width, peak.height - t.shape.height); };
      const TargetShape* nearest = nullptr;
      const TargetShape* default_target = nullptr;
      for (const TargetShape& t : model.targets) {
        if (t.peaks == 0) continue;
        if (!nearest || distance_to(t) < distance_to(*nearest)) nearest = &t;
        if (t.name == phone.targets[part]) default_target = &t;
      }
      // The phonetic default stands unless the measured peak is clearly nearer another target.
      if (nearest && (!default_target || distance_to(*nearest) < kReassignRatio * distance_to(*default_target)))
        entry.targets[part] = nearest->name;
    }
    model.vowel_targets.push_back(std::move(entry));
  }
}

// Exact keys keep representatives of their own instances. A back-off key picks from the representatives of
// the exact keys it covers, each weighted by how many instances it stands for.
void select_instances(UnitModel& model, std::vector<Candidate>& accepted, size_t k) {
  std::map<UnitKey, std::vector<size_t>> pools;
  for (size_t i = 0; i < accepted.size(); ++i) pools[accepted[i].unit.key].push_back(i);

  std::map<UnitKey, std::vector<uint32_t>> exact;
  for (const auto& [key, members] : pools) {
    std::vector<const Unit*> pool;
    for (size_t i : members) pool.push_back(&accepted[i].unit);
    auto picks = pick_representatives(pool, std::vector<double>(pool.size(), 1.0), k);
    auto& units = exact[key];
    for (size_t p : picks) {
      units.push_back(static_cast<uint32_t>(model.units.size()));
      model.units.push_back(std::move(accepted[members[p]].unit));
    }
    model.instances[key] = {units, static_cast<uint32_t>(members.size())};
  }

  std::map<UnitKey, std::vector<UnitKey>> backoff;
  for (const auto& [key, units] : exact) {
    backoff[{key.left, key.vowel, kAnyContext}].push_back(key);
    backoff[{kAnyContext, key.vowel, key.right}].push_back(key);
    backoff[{kAnyContext, key.vowel, kAnyContext}].push_back(key);
  }
  for (const auto& [general, covered] : backoff) {
    std::vector<const Unit*> pool;
    std::vector<uint32_t> index;
    std::vector<double> weight;
    uint32_t total = 0;
    for (const UnitKey& key : covered) {
      const KeyInstances& inst = model.instances.at(key);
      total += inst.pool;
      for (uint32_t u : inst.units) {
        pool.push_back(&model.units[u]);
        index.push_back(u);
        weight.push_back(static_cast<double>(inst.pool) / static_cast<double>(inst.units.size()));
      }
    }
    std::vector<uint32_t> units;
    for (size_t p : pick_representatives(pool, weight, k)) units.push_back(index[p]);
    std::sort(units.begin(), units.end());
    model.instances[general] = {units, total};
  }
}

}  // namespace

UnitModel train_model(const std::vector<TrainingUtterance>& utterances, const TrainingOptions& options) {
  if (utterances.empty()) throw Error("no training utterances");
  if (options.max_instances_per_key < 1) throw Error("max_instances_per_key must be at least 1");
  for (uint16_t n : options.samples_per_part)
    if (n < 2) throw Error("each unit part needs at least 2 samples");

  // Speakers by name, utterances by id: the model does not depend on the order of the input.
  std::map<std::string, std::map<std::string, const TrainingUtterance*>> by_speaker;
  for (const TrainingUtterance& u : utterances)
    if (!by_speaker[u.speaker].emplace(u.id, &u).second)
      throw Error("speaker " + u.speaker + ": utterance id '" + u.id + "' is given twice");

  UnitModel model;
  model.samples_per_part = options.samples_per_part;
  std::vector<Candidate> accepted;
  for (const auto& [name, speaker_utterances] : by_speaker) {
    std::map<std::string, std::vector<ScaledFrame>> frames;
    SpeakerFrames pooled;
    for (const auto& [id, u] : speaker_utterances) {
      frames[id] = scaled_frames(u->lips);
      if (!u->timeline.low_confidence) collect_frames(frames[id], u->timeline, pooled);
    }
    SpeakerModel speaker = normalisation_of(name, pooled);
    const uint32_t speaker_index = static_cast<uint32_t>(model.speakers.size());

    std::vector<Candidate> candidates;
    for (const auto& [id, u] : speaker_utterances) {
      auto spans = vocalic_spans(u->timeline);
      speaker.units_found += static_cast<uint32_t>(spans.size());
      if (u->timeline.low_confidence) {
        speaker.dropped["low_confidence_alignment"] += static_cast<uint32_t>(spans.size());
        continue;
      }
      ++speaker.utterances;
      UnitCutter cutter(frames[id], speaker, options.samples_per_part);
      for (const VocalicSpan& span : spans) {
        Candidate c;
        c.language = u->timeline.language;
        c.default_target = span.target;
        c.unit.key = {span.left, span.target, span.right};
        c.unit.phone = span.phone;
        c.unit.phone_part = span.part;
        c.unit.speaker = speaker_index;
        c.unit.utterance = id;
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
      accepted.push_back(std::move(candidates[i]));
    }
    model.speakers.push_back(std::move(speaker));
  }
  if (accepted.empty()) throw Error("no usable unit in the training data (see the drop counts of each speaker)");

  learn_targets(model, accepted, options.min_peaks_to_decide_target);
  for (Candidate& c : accepted)
    c.unit.key.vowel = vowel_target(model, c.language, c.unit.phone, c.unit.phone_part);
  select_instances(model, accepted, static_cast<size_t>(options.max_instances_per_key));
  return model;
}

}  // namespace vocalip
