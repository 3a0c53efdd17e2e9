#include "training/train.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "core/error.h"
#include "model/vocalic_units.h"
#include "phones/phone_set.h"
#include "training/unit_candidates.h"

namespace vocalip {
namespace {

// A vowel moves from its phone-set target to another only if its median peak is this much nearer the other target:
// near-ties (a and i open alike in stressed GRID letter names) are noise, not evidence.
constexpr double kReassignRatio = 0.7;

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

// The value where the cumulative weight reaches half (the lower of two at an exact tie).
double weighted_median(std::vector<std::pair<double, double>> value_weight) {
  std::sort(value_weight.begin(), value_weight.end());
  double total = 0;
  for (const auto& [value, weight] : value_weight) total += weight;
  double sum = 0;
  for (const auto& [value, weight] : value_weight)
    if ((sum += weight) >= total / 2) return value;
  return value_weight.back().first;
}

struct WeightedPeaks {
  std::vector<std::pair<double, double>> width, height;  // (value, weight)
  uint32_t count = 0;
  void add(LipPoint p, double weight) { width.push_back({p.width, weight}), height.push_back({p.height, weight}), ++count; }
  LipPoint median() const { return {static_cast<float>(weighted_median(width)), static_cast<float>(weighted_median(height))}; }
};

// Each unit's weight: 1 / (its speaker's accepted units)^balance, so that with balance 1 every speaker counts alike
// however much of them there is, with 0 every unit does.
std::vector<double> speaker_weights(const std::vector<UnitCandidate>& accepted, double balance) {
  std::map<uint32_t, double> units_of;
  for (const UnitCandidate& c : accepted) ++units_of[c.unit.speaker];
  std::vector<double> weight;
  for (const UnitCandidate& c : accepted) weight.push_back(std::pow(units_of[c.unit.speaker], -balance));
  return weight;
}

// K_n from the peaks of the monophthongs whose phone-set target is n; then each English vowel (each part of a
// diphthong) goes to the target nearest its own median peak. Medians are weighted by speaker_weights.
void learn_targets(UnitModel& model, const std::vector<UnitCandidate>& accepted, const std::vector<double>& weight,
                   int min_peaks) {
  std::map<std::string, WeightedPeaks> by_target;
  std::map<std::pair<std::string, int>, WeightedPeaks> by_phone_part;
  const PhoneSet& english = phone_set(Language::English);
  for (size_t i = 0; i < accepted.size(); ++i) {
    const UnitCandidate& c = accepted[i];
    // Diphthong halves are short glides that rarely reach their target, so only monophthongs define K_n.
    const PhoneSet& set = c.language == Language::English ? english : phone_set(c.language);
    if (set.at(c.unit.phone).targets.size() == 1) by_target[c.default_target].add(c.peak, weight[i]);
    if (c.language == Language::English) by_phone_part[{c.unit.phone, c.unit.phone_part}].add(c.peak, weight[i]);
  }
  for (const std::string& name : vowel_target_names()) {
    TargetShape target{name, {}, 0};
    if (auto it = by_target.find(name); it != by_target.end()) {
      target.shape = it->second.median();
      target.peaks = it->second.count;
    }
    model.targets.push_back(target);
  }
  for (const PhoneInfo& phone : english.phones()) {
    if (phone.kind != PhoneKind::Vowel) continue;
    VowelTarget entry{phone.name, phone.targets, {}, {}};
    for (size_t part = 0; part < phone.targets.size(); ++part) {
      auto it = by_phone_part.find({phone.name, static_cast<int>(part)});
      uint32_t count = it == by_phone_part.end() ? 0 : it->second.count;
      entry.peaks.push_back(count);
      entry.learned.push_back(count >= static_cast<uint32_t>(min_peaks));
      if (!entry.learned.back()) continue;
      const LipPoint peak = it->second.median();
      auto distance_to = [&](const TargetShape& t) {
        return std::hypot(peak.width - t.shape.width, peak.height - t.shape.height);
      };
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

// Exact keys keep representatives of their own instances, each instance weighted by speaker_weights. A back-off key
// picks from the representatives of the exact keys it covers, each weighted by the weight of the instances it stands
// for.
void select_instances(UnitModel& model, std::vector<UnitCandidate>& accepted, const std::vector<double>& weight, size_t k) {
  std::map<UnitKey, std::vector<size_t>> pools;
  for (size_t i = 0; i < accepted.size(); ++i) pools[accepted[i].unit.key].push_back(i);

  std::map<UnitKey, std::vector<uint32_t>> exact;
  std::map<UnitKey, double> key_weight;
  for (const auto& [key, members] : pools) {
    std::vector<const Unit*> pool;
    std::vector<double> pool_weight;
    for (size_t i : members) pool.push_back(&accepted[i].unit), pool_weight.push_back(weight[i]), key_weight[key] += weight[i];
    auto picks = pick_representatives(pool, pool_weight, k);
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
    std::vector<double> representative_weight;
    uint32_t total = 0;
    for (const UnitKey& key : covered) {
      const KeyInstances& inst = model.instances.at(key);
      total += inst.pool;
      for (uint32_t u : inst.units) {
        pool.push_back(&model.units[u]);
        index.push_back(u);
        representative_weight.push_back(key_weight.at(key) / static_cast<double>(inst.units.size()));
      }
    }
    std::vector<uint32_t> units;
    for (size_t p : pick_representatives(pool, representative_weight, k)) units.push_back(index[p]);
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
  std::vector<UnitCandidate> accepted;
  for (const auto& [name, speaker_utterances] : by_speaker) {
    std::vector<const TrainingUtterance*> ordered;
    for (const auto& [id, u] : speaker_utterances) ordered.push_back(u);
    SpeakerUnits cut = cut_speaker_units(name, ordered, static_cast<uint32_t>(model.speakers.size()), options);
    model.speakers.push_back(std::move(cut.speaker));
    for (UnitCandidate& c : cut.accepted) accepted.push_back(std::move(c));
  }
  if (accepted.empty()) throw Error("no usable unit in the training data (see the drop counts of each speaker)");

  const std::vector<double> weight = speaker_weights(accepted, options.speaker_balance);
  learn_targets(model, accepted, weight, options.min_peaks_to_decide_target);
  for (UnitCandidate& c : accepted) c.unit.key.vowel = vowel_target(model, c.language, c.unit.phone, c.unit.phone_part);
  select_instances(model, accepted, weight, static_cast<size_t>(options.max_instances_per_key));
  return model;
}

}  // namespace vocalip
