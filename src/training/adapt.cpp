#include "training/adapt.h"

#include <algorithm>
#include <map>

#include "core/error.h"
#include "phones/phone_set.h"
#include "training/speaker_normalisation.h"
#include "training/unit_candidates.h"

namespace vocalip {
namespace {

// The person's peaks per target (monophthongs only, as train_model learns K_n), blended with the base shape.
void adapt_targets(UnitModel& model, const std::vector<UnitCandidate>& units, double prior) {
  std::map<std::string, std::vector<LipPoint>> peaks;
  for (const UnitCandidate& c : units)
    if (phone_set(c.language).at(c.unit.phone).targets.size() == 1) peaks[c.unit.key.vowel].push_back(c.peak);
  for (TargetShape& target : model.targets) {
    auto it = peaks.find(target.name);
    if (it == peaks.end()) continue;
    std::vector<double> w, h;
    for (const LipPoint& p : it->second) w.push_back(p.width), h.push_back(p.height);
    const double n = static_cast<double>(it->second.size());
    // A target the base model never saw is the person's alone.
    const double p = target.peaks == 0 ? 0 : prior;
    target.shape.width = static_cast<float>((n * median(w) + p * target.shape.width) / (n + p));
    target.shape.height = static_cast<float>((n * median(h) + p * target.shape.height) / (n + p));
    target.peaks += static_cast<uint32_t>(it->second.size());
  }
}

// The person's representatives of every key they have, exact and backed off, first; then up to `kept` of the base
// model's (in the base model's order).
void adapt_instances(UnitModel& model, std::vector<UnitCandidate>& units, size_t k, size_t kept) {
  std::map<UnitKey, std::vector<size_t>> pools;
  for (size_t i = 0; i < units.size(); ++i) {
    const UnitKey& key = units[i].unit.key;
    for (const UnitKey& covering : {key, UnitKey{key.left, key.vowel, kAnyContext}, UnitKey{kAnyContext, key.vowel, key.right},
                                    UnitKey{kAnyContext, key.vowel, kAnyContext}})
      pools[covering].push_back(i);
  }
  std::map<size_t, uint32_t> stored;  // candidate -> index in model.units
  for (const auto& [key, members] : pools) {
    std::vector<const Unit*> pool;
    for (size_t i : members) pool.push_back(&units[i].unit);
    std::vector<uint32_t> chosen;
    for (size_t p : pick_representatives(pool, std::vector<double>(pool.size(), 1.0), k)) {
      auto [it, added] = stored.emplace(members[p], static_cast<uint32_t>(model.units.size()));
      if (added) model.units.push_back(units[members[p]].unit);
      chosen.push_back(it->second);
    }
    KeyInstances& instances = model.instances[key];
    const size_t base_kept = std::min(kept, instances.units.size());
    chosen.insert(chosen.end(), instances.units.begin(), instances.units.begin() + static_cast<std::ptrdiff_t>(base_kept));
    instances.units = std::move(chosen);
    instances.pool += static_cast<uint32_t>(members.size());
  }
}

}  // namespace

UnitModel adapt_model(const UnitModel& base, const std::vector<TrainingUtterance>& utterances, const AdaptationOptions& options) {
  if (utterances.empty()) throw Error("no lip tracks to adapt from");
  if (utterances.size() < kMinAdaptationUtterances)
    throw Error("adaptation needs at least " + std::to_string(kMinAdaptationUtterances) +
                " utterances of the person (about a minute of video is best), got " + std::to_string(utterances.size()));
  if (options.base_instances_kept < 0 || options.target_prior_peaks < 0) throw Error("adaptation options must not be negative");
  const std::string& name = utterances.front().speaker;
  std::map<std::string, const TrainingUtterance*> by_id;
  for (const TrainingUtterance& u : utterances) {
    if (u.speaker != name)
      throw Error("adaptation is to one person, but the tracks are of speakers '" + name + "' and '" + u.speaker +
                  "'; adapt to each in a run of its own");
    if (!by_id.emplace(u.id, &u).second) throw Error("speaker " + name + ": utterance id '" + u.id + "' is given twice");
  }
  for (const SpeakerModel& s : base.speakers)
    if (s.name == name) throw Error("speaker '" + name + "' is already in the base model; capture with another --speaker name");
  if (base.samples_per_part != options.training.samples_per_part)
    throw Error("the base model samples its units differently from these training options");

  std::vector<const TrainingUtterance*> ordered;
  for (const auto& [id, u] : by_id) ordered.push_back(u);
  const uint32_t index = static_cast<uint32_t>(base.speakers.size());
  SpeakerUnits cut = cut_speaker_units(name, ordered, index, options.training);
  if (cut.accepted.empty())
    throw Error("speaker " + name + ": no usable unit in the lip tracks (vowels too short, lips not tracked, or all outliers)");
  for (UnitCandidate& c : cut.accepted) c.unit.key.vowel = vowel_target(base, c.language, c.unit.phone, c.unit.phone_part);

  UnitModel model = base;
  model.speakers.push_back(std::move(cut.speaker));
  adapt_targets(model, cut.accepted, options.target_prior_peaks);
  adapt_instances(model, cut.accepted, static_cast<size_t>(options.training.max_instances_per_key),
                  static_cast<size_t>(options.base_instances_kept));
  return model;
}

}  // namespace vocalip
