// The animate result as JSON and CSV (formats in exporter.h).
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "export/export_formats.h"
#include "phones/phone_set.h"  // lip_group

namespace vocalip::export_detail {
namespace {

using Json = nlohmann::ordered_json;

constexpr int kResultVersion = 1;
constexpr int kValueDecimals = 4;  // weights 0..1 and lip values: finer steps are invisible on any rig
constexpr int kTimeDecimals = 6;   // seconds to the microsecond, as the label files keep them

// The lip trajectory at the weight track's frames, whatever its own sample rate.
std::vector<LipSample> lip_at_frames(const Animation& animation) {
  std::vector<LipSample> samples;
  samples.reserve(animation.weights.frames());
  for (size_t k = 0; k < animation.weights.frames(); ++k)
    samples.push_back(animation.lip.at(double(k) / animation.weights.fps));
  return samples;
}

// Whole numbers as integers ("0", not "0.0"): weights rest at 0 or 1 for long stretches.
Json compact_number(double value) {
  double value_rounded = rounded(value, kValueDecimals);
  if (value_rounded == std::trunc(value_rounded)) return Json(int64_t(value_rounded));
  return Json(value_rounded);
}

Json rounded_values(const std::vector<double>& values) {
  Json array = Json::array();
  for (double value : values) array.push_back(compact_number(value));
  return array;
}

}  // namespace

std::string write_animation_json(const Animation& animation) {
  const WeightTrack& track = animation.weights;
  Json document;
  document["version"] = kResultVersion;
  document["fps"] = track.fps;
  document["duration"] = rounded(animation.duration, kTimeDecimals);
  document["targets"] = track.targets;
  Json weights = Json::object();
  for (size_t n = 0; n < track.targets.size(); ++n) weights[track.targets[n]] = rounded_values(track.weights[n]);
  document["weights"] = std::move(weights);
  Json width = Json::array(), height = Json::array();
  for (const LipSample& sample : lip_at_frames(animation)) {
    width.push_back(compact_number(sample.width));
    height.push_back(compact_number(sample.height));
  }
  document["lip"] = {{"width", std::move(width)}, {"height", std::move(height)}};
  Json phonemes = Json::array();
  const Timeline& timeline = animation.timeline;
  for (size_t i = 0; i < timeline.segments.size(); ++i) {
    const PhoneSegment& segment = timeline.segments[i];
    phonemes.push_back({{"start", rounded(segment.start, kTimeDecimals)},
                        {"end", rounded(segment.end, kTimeDecimals)},
                        {"phone", segment.phone},
                        {"group", lip_group(timeline, i)}});
  }
  document["phonemes"] = std::move(phonemes);
  if (timeline.recognised) document["recognised"] = true;  // no transcript: the phones came from the voice alone
  return document.dump() + "\n";
}

std::string write_animation_csv(const Animation& animation) {
  const WeightTrack& track = animation.weights;
  // The documented columns first (time, the five vowels, the lips), so that readers by position keep
  // working when a rig adds extra targets, which follow.
  std::vector<size_t> vowel_columns, extra_columns;
  for (size_t n = 0; n < track.targets.size(); ++n)
    (is_vowel_target(track.targets[n]) ? vowel_columns : extra_columns).push_back(n);
  std::string text = "time";
  for (size_t n : vowel_columns) text += "," + track.targets[n];
  text += ",width,height";
  for (size_t n : extra_columns) text += "," + track.targets[n];
  text += "\n";
  std::vector<LipSample> lip = lip_at_frames(animation);
  text.reserve(text.size() + track.frames() * (track.targets.size() + 3) * 8);
  for (size_t k = 0; k < track.frames(); ++k) {
    text += decimal_text(double(k) / track.fps, kTimeDecimals);
    for (size_t n : vowel_columns) (text += ',') += decimal_text(track.weights[n][k], kValueDecimals);
    (text += ',') += decimal_text(lip[k].width, kValueDecimals);
    (text += ',') += decimal_text(lip[k].height, kValueDecimals);
    for (size_t n : extra_columns) (text += ',') += decimal_text(track.weights[n][k], kValueDecimals);
    text += '\n';
  }
  return text;
}

}  // namespace vocalip::export_detail
