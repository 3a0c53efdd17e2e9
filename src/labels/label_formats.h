#pragma once
// Internal to labels/: what the three file formats share, and each format's reader and writer.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/timeline.h"
#include "labels/labels.h"

namespace vocalip::label_detail {

// A label interval with where it stands in its file ("line 12", "phonemes[3]") for error messages.
struct SourcedInterval {
  LabelInterval interval;
  std::string where;
  std::string word;
};

// Reads labels as phones and validates times (the rules are in labels.h). The language is guessed from the
// labels when not given. Throws Error prefixed with the interval's where.
Timeline timeline_from_intervals(const std::vector<SourcedInterval>& intervals, std::optional<Language> language);

// Shortest text that reads back as the same double, independent of the C locale.
std::string number_text(double value);

std::vector<SourcedInterval> read_lab(std::string_view text);
std::string write_lab(const Timeline& timeline);

// A TextGrid tier with the line of each interval's label, for error messages.
struct SourcedTier {
  TextGridTier tier;
  std::vector<int> lines;
};
std::vector<SourcedTier> read_textgrid_tiers(std::string_view text);
Timeline read_textgrid(std::string_view text);
std::string write_textgrid(const Timeline& timeline);

Timeline read_json_timeline(std::string_view text);
std::string write_json_timeline(const Timeline& timeline);

}  // namespace vocalip::label_detail
