// What several export formats share (export_formats.h).
#include <algorithm>
#include <charconv>
#include <cmath>

#include "core/embedded_data.h"
#include "core/error.h"
#include "core/tsv.h"
#include "export/export_formats.h"
#include "phones/phone_set.h"

namespace vocalip::export_detail {

std::vector<double> sample_times(double fps, double duration) {
  std::vector<double> times{0};
  for (size_t k = 1; double(k) / fps < duration - 1e-9; ++k) times.push_back(double(k) / fps);
  times.push_back(duration);
  return times;
}

double weight_at(const WeightTrack& track, size_t target, double t) {
  const std::vector<double>& weights = track.weights[target];
  const double position = std::clamp(t * track.fps, 0.0, double(weights.size() - 1));
  const size_t i = std::min(size_t(position), weights.size() - 1);
  const size_t j = std::min(i + 1, weights.size() - 1);
  return weights[i] + (position - double(i)) * (weights[j] - weights[i]);
}

std::optional<size_t> target_index(const WeightTrack& track, std::string_view name) {
  auto found = std::find(track.targets.begin(), track.targets.end(), name);
  if (found == track.targets.end()) return std::nullopt;
  return size_t(found - track.targets.begin());
}

bool is_vowel_target(std::string_view target) {
  // The vowel targets are the five lip groups that lead data/phones/groups.tsv (see phones/phone_set.h).
  constexpr size_t kVowelTargets = 5;
  const std::vector<std::string>& groups = lip_groups();
  auto vowels_end = groups.begin() + std::min(kVowelTargets, groups.size());
  return std::find(groups.begin(), vowels_end, target) != vowels_end;
}

std::string target_list(const WeightTrack& track) {
  std::string list;
  for (const std::string& target : track.targets) list += (list.empty() ? "'" : ", '") + target + "'";
  return list;
}

const std::vector<VrmPreset>& vrm_presets() {
  static const std::vector<VrmPreset> presets = [] {
    std::vector<VrmPreset> result;
    for (const TsvRow& row : parse_tsv(embedded_file("export/vrm_expressions.tsv").value())) {
      if (row.fields.size() != 3)
        throw Error("export/vrm_expressions.tsv line " + std::to_string(row.line) +
                    ": expected target, VRM 1.0 preset and VRM 0.x preset");
      result.push_back({row.fields[0], row.fields[1], row.fields[2]});
    }
    return result;
  }();
  return presets;
}

double rounded(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  double result = std::round(value * scale) / scale;
  return result == 0 ? 0.0 : result;  // no "-0"
}

std::string decimal_text(double value, int decimals) {
  char buffer[64];
  auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, rounded(value, decimals),
                                    std::chars_format::fixed, decimals);
  std::string text(buffer, error == std::errc() ? end : buffer);
  if (text.find('.') != std::string::npos) {
    text.erase(text.find_last_not_of('0') + 1);
    if (text.back() == '.') text.pop_back();
  }
  return text;
}

}  // namespace vocalip::export_detail
