// HTK/Julius .lab files: one "start end label [ignored columns...]" line per segment.
#include <algorithm>
#include <charconv>

#include "core/error.h"
#include "core/tsv.h"
#include "labels/label_formats.h"

namespace vocalip::label_detail {
namespace {

// HTK, HTS, VOICEVOX and CeVIO count time in 100 ns units.
constexpr double kHtkUnitsPerSecond = 1e7;
// An all-integer file whose last time is beyond this is in 100 ns units: in those units it is 10 ms, in
// seconds it would be more than a day.
constexpr double kLargestTimeInSeconds = 1e5;

struct LabLine {
  int line = 0;
  double start = 0;
  double end = 0;
  bool integer_times = false;
  std::string label;
};

bool is_integer_token(std::string_view token) {
  return !token.empty() && std::all_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; });
}

std::optional<double> parse_number(std::string_view token) {
  double value = 0;
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (error != std::errc() || end != token.data() + token.size()) return std::nullopt;
  return value;
}

// HTS full-context labels ("x^sil-hh+iy=t@1_2/A:...") name the current phone between '-' and '+'.
std::string monophone(const std::string& label) {
  size_t minus = label.find('-');
  size_t plus = minus == std::string::npos ? std::string::npos : label.find('+', minus + 1);
  if (plus == std::string::npos) return label;
  return label.substr(minus + 1, plus - minus - 1);
}

LabLine parse_line(std::string_view text, int line_number) {
  std::vector<std::string> columns = split_words(text);
  auto fail = [&] {
    throw Error("line " + std::to_string(line_number) + ": expected 'start end phone' with numeric times, got '" +
                std::string(text) + "'");
  };
  if (columns.size() < 3) fail();
  auto start = parse_number(columns[0]);
  auto end = parse_number(columns[1]);
  if (!start || !end) fail();
  return {line_number, *start, *end, is_integer_token(columns[0]) && is_integer_token(columns[1]),
          monophone(columns[2])};
}

std::vector<LabLine> parse_lines(std::string_view text) {
  std::vector<LabLine> lines;
  int line_number = 0;
  size_t position = 0;
  while (position < text.size()) {
    size_t newline = std::min(text.find('\n', position), text.size());
    std::string_view line = text.substr(position, newline - position);
    position = newline + 1;
    ++line_number;
    if (split_words(line).empty()) continue;
    lines.push_back(parse_line(line, line_number));
  }
  return lines;
}

bool in_htk_units(const std::vector<LabLine>& lines) {
  bool all_integer = std::all_of(lines.begin(), lines.end(), [](const LabLine& l) { return l.integer_times; });
  double last_time = 0;
  for (const LabLine& line : lines) last_time = std::max({last_time, line.start, line.end});
  return all_integer && last_time > kLargestTimeInSeconds;
}

void append_fixed(std::string& out, double seconds) {
  char text[40];
  auto [end, error] = std::to_chars(text, text + sizeof text, seconds, std::chars_format::fixed, 7);
  out.append(text, error == std::errc() ? end : text);
}

}  // namespace

std::vector<SourcedInterval> read_lab(std::string_view text) {
  std::vector<LabLine> lines = parse_lines(text);
  double units_per_second = in_htk_units(lines) ? kHtkUnitsPerSecond : 1;
  std::vector<SourcedInterval> intervals;
  intervals.reserve(lines.size());
  for (LabLine& line : lines)
    intervals.push_back({{line.start / units_per_second, line.end / units_per_second, std::move(line.label)},
                         "line " + std::to_string(line.line),
                         ""});
  return intervals;
}

std::string write_lab(const Timeline& timeline) {
  std::string out;
  for (const PhoneSegment& segment : timeline.segments) {
    append_fixed(out, segment.start);
    out += ' ';
    append_fixed(out, segment.end);
    out += ' ';
    out += segment.phone;
    out += '\n';
  }
  return out;
}

}  // namespace vocalip::label_detail
