#include "labels/labels.h"

#include <algorithm>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/input_limits.h"
#include "labels/label_formats.h"

namespace vocalip {
namespace {

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

std::string lower_case_extension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return extension;
}

// Error messages of the parsers start with "line N" or a phrase; either reads well after the path.
Error with_path(const std::filesystem::path& path, const Error& error) {
  std::string message = error.what();
  bool names_a_place = message.starts_with("line ") || message.starts_with("phonemes[");
  return Error(quoted(path) + (names_a_place ? " " : ": ") + message);
}

std::string file_contents(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw Error("label file not found: " + quoted(path) + "; check the path");
  if (std::filesystem::is_directory(path, error)) throw Error("label path is a folder, not a file: " + quoted(path));
  return limits::read_limited_file(path, limits::kLabelFileBytes, "label file");
}

}  // namespace

LabelFormat label_format_for(const std::filesystem::path& path) {
  std::string extension = lower_case_extension(path);
  if (extension == ".lab") return LabelFormat::Lab;
  if (extension == ".textgrid") return LabelFormat::TextGrid;
  if (extension == ".json") return LabelFormat::Json;
  throw Error("cannot tell the label format of " + quoted(path) + " from its extension; use .lab, .TextGrid or .json");
}

std::string format_labels(const Timeline& timeline, LabelFormat format) {
  if (timeline.segments.empty()) throw Error("the timeline is empty: there are no labels to write");
  switch (format) {
    case LabelFormat::Lab: return label_detail::write_lab(timeline);
    case LabelFormat::TextGrid: return label_detail::write_textgrid(timeline);
    case LabelFormat::Json: return label_detail::write_json_timeline(timeline);
  }
  throw Error("internal: unknown label format");
}

Timeline parse_labels(std::string_view text, LabelFormat format) {
  switch (format) {
    case LabelFormat::Lab: return label_detail::timeline_from_intervals(label_detail::read_lab(text), std::nullopt);
    case LabelFormat::TextGrid: return label_detail::read_textgrid(text);
    case LabelFormat::Json: return label_detail::read_json_timeline(text);
  }
  throw Error("internal: unknown label format");
}

Timeline read_labels(const std::filesystem::path& path) {
  LabelFormat format = label_format_for(path);
  std::string text = file_contents(path);
  try {
    return parse_labels(text, format);
  } catch (const Error& error) {
    throw with_path(path, error);
  }
}

void write_labels(const Timeline& timeline, const std::filesystem::path& path) {
  LabelFormat format = label_format_for(path);
  std::string text = format_labels(timeline, format);  // before touching the disk: a bad timeline writes nothing
  write_file_atomically(path, text);
}

std::vector<LabelInterval> parse_lab_intervals(std::string_view text) {
  std::vector<LabelInterval> intervals;
  for (auto& sourced : label_detail::read_lab(text)) intervals.push_back(std::move(sourced.interval));
  return intervals;
}

std::vector<TextGridTier> parse_textgrid(std::string_view text) {
  std::vector<TextGridTier> tiers;
  for (auto& sourced : label_detail::read_textgrid_tiers(text)) tiers.push_back(std::move(sourced.tier));
  return tiers;
}

std::vector<LabelInterval> parse_textgrid_tier(std::string_view text, std::string_view tier_name) {
  std::vector<TextGridTier> tiers = parse_textgrid(text);
  std::string names;
  for (TextGridTier& tier : tiers) {
    if (tier.name == tier_name) return std::move(tier.intervals);
    names += (names.empty() ? "" : ", ") + ("'" + tier.name + "'");
  }
  throw Error("the TextGrid has no tier '" + std::string(tier_name) + "' (its tiers: " +
              (names.empty() ? "none" : names) + ")");
}

}  // namespace vocalip
