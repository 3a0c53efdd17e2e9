#include "model/model_info.h"

#include <cstdio>
#include <sstream>

#include "model/vocalic_units.h"

namespace vocalip {
namespace {

std::string fixed(double value, int decimals = 3) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%+.*f", decimals, value);
  return buffer;
}

bool is_exact(const UnitKey& key) { return key.left != kAnyContext && key.right != kAnyContext; }

}  // namespace

std::string model_info(const UnitModel& model) {
  std::ostringstream out;
  out << "vocalic-unit model: " << model.units.size() << " unit instances, samples per part " << model.samples_per_part[0]
      << "/" << model.samples_per_part[1] << "/" << model.samples_per_part[2] << "\n";

  out << "speakers: " << model.speakers.size() << "\n";
  for (const SpeakerModel& s : model.speakers) {
    uint32_t dropped = 0;
    for (const auto& [reason, n] : s.dropped) dropped += n;
    out << "  " << s.name << ": " << s.utterances << " utterances, " << s.units_found << " units found, " << s.units_accepted
        << " accepted, " << dropped << " dropped";
    const char* separator = " (";
    for (const auto& [reason, n] : s.dropped) out << separator << reason << " " << n, separator = ", ";
    out << (s.dropped.empty() ? "" : ")") << "\n";
    out << "    neutral width " << fixed(s.neutral_width) << " height " << fixed(s.neutral_height)
        << " (interocular units); range width " << fixed(s.width_scale) << " height " << fixed(s.height_scale) << "\n";
  }

  out << "target shapes (width, height displacement at the vowel peak):\n";
  for (const TargetShape& t : model.targets)
    out << "  " << t.name << "  " << fixed(t.shape.width) << " " << fixed(t.shape.height) << "  from " << t.peaks << " peaks\n";

  out << "vowel -> target (learned from measured peaks, else the phone set's default):\n";
  for (const VowelTarget& v : model.vowel_targets) {
    out << "  " << v.phone << " ";
    for (size_t k = 0; k < v.targets.size(); ++k)
      out << " " << v.targets[k] << (v.learned[k] ? " (" + std::to_string(v.peaks[k]) + " peaks)" : " (default)");
    out << "\n";
  }

  // Every (left, vowel, right) key that could occur: consonant groups, pause and vowel contexts on each side.
  std::vector<std::string> contexts(kLipDominance.begin(), kLipDominance.end());
  contexts.push_back(kPause);
  contexts.push_back(kVowelContext);
  size_t possible = contexts.size() * contexts.size() * model.targets.size(), covered = 0, backoff = 0;
  for (const auto& [key, inst] : model.instances) (is_exact(key) ? covered : backoff) += inst.units.empty() ? 0 : 1;
  out << "key coverage: " << covered << " of " << possible << " possible (left, vowel, right) keys have units; " << backoff
      << " back-off keys\n";
  out << "units per key (kept of accepted):\n";
  for (const auto& [key, inst] : model.instances)
    out << "  " << (is_exact(key) ? "" : "~ ") << key.text() << "  " << inst.units.size() << " of " << inst.pool << "\n";
  return out.str();
}

}  // namespace vocalip
