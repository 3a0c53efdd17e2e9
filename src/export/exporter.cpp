#include "export/exporter.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "export/export_formats.h"
#include "labels/labels.h"

namespace vocalip {
namespace {

struct FormatEntry {
  ExportFormat format;
  std::string_view name;
  std::string_view extension;  // "" where only the name selects it
};

// Longer extensions first: ".motion3.json" is Live2D's, plain ".json" vocalip's own.
constexpr FormatEntry kFormats[] = {
    {ExportFormat::Live2dMotion, "live2d", ".motion3.json"},
    {ExportFormat::Json, "json", ".json"},
    {ExportFormat::Csv, "csv", ".csv"},
    {ExportFormat::Vmd, "vmd", ".vmd"},
    {ExportFormat::RhubarbJson, "rhubarb-json", ""},
    {ExportFormat::RhubarbTsv, "rhubarb-tsv", ""},
    {ExportFormat::Lab, "lab", ".lab"},
    {ExportFormat::TextGrid, "textgrid", ".TextGrid"},
    {ExportFormat::Vrma, "vrma", ".vrma"},
};

std::string lower_case(std::string_view text) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return lower;
}

std::string supported_names() {
  std::string names;
  for (const FormatEntry& entry : kFormats) names += (names.empty() ? "" : ", ") + std::string(entry.name);
  return names;
}

std::string supported_extensions() {
  std::string extensions;
  for (const FormatEntry& entry : kFormats)
    if (!entry.extension.empty()) extensions += (extensions.empty() ? "" : ", ") + std::string(entry.extension);
  return extensions;
}

}  // namespace

namespace export_detail {
void check_animation(const Animation& animation) {
  const WeightTrack& track = animation.weights;
  if (!(std::isfinite(animation.duration) && animation.duration > 0))
    throw Error("the animation's duration must be a positive number of seconds");
  if (!(std::isfinite(track.fps) && track.fps > 0)) throw Error("the weight track's frame rate must be positive");
  if (track.targets.empty() || track.weights.size() != track.targets.size())
    throw Error("the weight track must have one row of weights for each of its targets");
  if (track.frames() == 0) throw Error("the weight track has no frames: there is nothing to export");
  std::set<std::string> names;
  for (size_t n = 0; n < track.targets.size(); ++n) {
    const std::string& target = track.targets[n];
    if (target.empty() || !names.insert(target).second)
      throw Error("the weight track's target names must be distinct and not empty (" +
                  export_detail::target_list(track) + ")");
    if (track.weights[n].size() != track.frames())
      throw Error("target '" + target + "' has " + std::to_string(track.weights[n].size()) + " frames, '" +
                  track.targets.front() + "' " + std::to_string(track.frames()));
    if (!std::all_of(track.weights[n].begin(), track.weights[n].end(), [](double w) { return std::isfinite(w); }))
      throw Error("target '" + target + "' has a weight that is not a number");
  }
  for (const LipSample& sample : animation.lip.samples)
    if (!std::isfinite(sample.width) || !std::isfinite(sample.height))
      throw Error("the lip trajectory has a value that is not a number");
}
}  // namespace export_detail

ExportFormat export_format_for(const std::filesystem::path& path, std::string_view format_name) {
  if (!format_name.empty()) {
    std::string name = lower_case(format_name);
    for (const FormatEntry& entry : kFormats)
      if (entry.name == name) return entry.format;
    throw Error("unknown output format '" + std::string(format_name) + "'; the formats are " + supported_names());
  }
  std::string file_name = lower_case(path.filename().string());
  for (const FormatEntry& entry : kFormats)
    if (!entry.extension.empty() && file_name.ends_with(lower_case(entry.extension))) return entry.format;
  throw Error("cannot tell the output format of '" + path.string() + "' from its extension; use " +
              supported_extensions() + ", or name a format (" + supported_names() + ")");
}

std::string_view export_format_name(ExportFormat format) {
  for (const FormatEntry& entry : kFormats)
    if (entry.format == format) return entry.name;
  throw Error("internal: unknown export format");
}

std::string export_bytes(const Animation& animation, ExportFormat format, const ExportOptions& options) {
  if (!(options.keyframe_tolerance >= 0)) throw Error("the keyframe tolerance must be 0 or more");
  export_detail::check_animation(animation);
  switch (format) {
    case ExportFormat::Json: return export_detail::write_animation_json(animation);
    case ExportFormat::Csv: return export_detail::write_animation_csv(animation);
    case ExportFormat::Vmd: return export_detail::write_vmd(animation, options);
    case ExportFormat::Live2dMotion: return export_detail::write_live2d_motion(animation, options);
    case ExportFormat::RhubarbJson: return export_detail::write_rhubarb_json(animation, options);
    case ExportFormat::RhubarbTsv: return export_detail::write_rhubarb_tsv(animation);
    case ExportFormat::Lab: return format_labels(animation.timeline, LabelFormat::Lab);
    case ExportFormat::TextGrid: return format_labels(animation.timeline, LabelFormat::TextGrid);
    case ExportFormat::Vrma: return export_detail::write_vrma(animation, options);
  }
  throw Error("internal: unknown export format");
}

void write_export(const Animation& animation, ExportFormat format, const std::filesystem::path& path,
                  const ExportOptions& options) {
  std::string bytes = export_bytes(animation, format, options);  // before touching the disk
  write_file_atomically(path, bytes);
}

}  // namespace vocalip
