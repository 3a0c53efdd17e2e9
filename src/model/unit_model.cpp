#include "model/unit_model.h"

#include "core/error.h"
#include "model/vocalic_units.h"
#include "phones/phone_set.h"

namespace vocalip {

UnitLookup find_units(const UnitModel& model, const UnitKey& key) {
  auto lookup = [&](const UnitKey& k, int level) -> UnitLookup {
    auto it = model.instances.find(k);
    if (it == model.instances.end() || it->second.units.empty()) return {k, nullptr, level};
    return {k, &it->second, level};
  };
  if (UnitLookup exact = lookup(key, 0); exact.instances) return exact;
  UnitLookup keep_left = lookup({key.left, key.vowel, kAnyContext}, 1);
  UnitLookup keep_right = lookup({kAnyContext, key.vowel, key.right}, 1);
  // Keep the side that constrains the lips more: a closure next to the vowel matters more than a velar.
  bool right_first = context_rank(key.right) < context_rank(key.left);
  for (const UnitLookup* candidate : right_first ? std::array{&keep_right, &keep_left} : std::array{&keep_left, &keep_right})
    if (candidate->instances) return *candidate;
  if (UnitLookup any = lookup({kAnyContext, key.vowel, kAnyContext}, 2); any.instances) return any;
  throw Error("the model has no unit for the vowel target '" + key.vowel + "'; retrain it with speech containing that vowel");
}

std::string vowel_target(const UnitModel& model, Language language, const std::string& phone, int part) {
  if (language == Language::English)
    for (const VowelTarget& entry : model.vowel_targets)
      if (entry.phone == phone && part >= 0 && static_cast<size_t>(part) < entry.targets.size()) return entry.targets[part];
  const PhoneInfo& info = phone_set(language).at(phone);
  if (part < 0 || static_cast<size_t>(part) >= info.targets.size())
    throw Error("phone '" + phone + "' has no vowel part " + std::to_string(part));
  return info.targets[static_cast<size_t>(part)];
}

}  // namespace vocalip
