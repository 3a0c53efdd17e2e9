#include "tracks/lip_track.h"

#include <charconv>
#include <cmath>
#include <map>
#include <optional>

#include "core/error.h"
#include "core/input_limits.h"

namespace vocalip {
namespace {

struct CsvLine {
  int number = 0;  // 1-based, for messages
  std::vector<std::string_view> fields;
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Comma-separated lines with fields trimmed (OpenFace pads its header with spaces); blank lines skipped.
std::vector<CsvLine> split_csv(std::string_view text) {
  std::vector<CsvLine> lines;
  int number = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = trim(text.substr(pos, end - pos));
    ++number;
    pos = end + 1;
    if (line.empty()) continue;
    CsvLine row{number, {}};
    size_t start = 0;
    while (true) {
      size_t comma = line.find(',', start);
      row.fields.push_back(trim(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start)));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    lines.push_back(std::move(row));
  }
  return lines;
}

std::optional<double> parse_number(std::string_view field) {
  if (field.empty()) return std::nullopt;
  if (field == "nan" || field == "NaN" || field == "-nan") return std::nan("");
  double value = 0;
  auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (ec != std::errc() || end != field.data() + field.size()) return std::nullopt;
  return value;
}

[[noreturn]] void fail(std::string_view source, int line, const std::string& what) {
  throw Error(std::string(source) + (line > 0 ? " line " + std::to_string(line) : std::string()) + ": " + what);
}

// Column positions by header name; throws naming the first missing column.
class Columns {
 public:
  Columns(const CsvLine& header, std::string_view source) : source_(source) {
    for (size_t i = 0; i < header.fields.size(); ++i) index_.emplace(std::string(header.fields[i]), i);
  }
  bool has(const std::string& name) const { return index_.count(name) > 0; }
  size_t at(const std::string& name) const {
    auto it = index_.find(name);
    if (it == index_.end()) fail(source_, 0, "missing column '" + name + "'; is this the right file and format?");
    return it->second;
  }
  size_t count() const { return index_.size(); }

 private:
  std::string_view source_;
  std::map<std::string, size_t> index_;
};

double number_at(const CsvLine& row, size_t column, std::string_view source, std::string_view what) {
  if (column >= row.fields.size())
    fail(source, row.number, "expected at least " + std::to_string(column + 1) + " fields, found " + std::to_string(row.fields.size()));
  auto value = parse_number(row.fields[column]);
  if (!value) fail(source, row.number, "'" + std::string(row.fields[column]) + "' is not a number (" + std::string(what) + ")");
  return *value;
}

bool all_finite(std::initializer_list<double> values) {
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

void append_frame(LipTrack& track, LipFrame frame, std::string_view source, int line) {
  if (!std::isfinite(frame.time)) fail(source, line, "the time is not a number");
  if (!track.frames.empty() && frame.time <= track.frames.back().time)
    fail(source, line, "time " + std::to_string(frame.time) + " s does not increase; frames must be in time order");
  track.frames.push_back(frame);
}

LipTrack finish(LipTrack track, std::string_view source) {
  for (const LipFrame& f : track.frames)
    if (f.valid) return track;
  fail(source, 0, track.frames.empty() ? "no frames" : "no valid frame: the face was not tracked anywhere");
}

double distance(double x0, double y0, double x1, double y1) { return std::hypot(x1 - x0, y1 - y0); }

}  // namespace

LipTrack parse_grid_lip_csv(std::string_view text, std::string_view source_name) {
  auto lines = split_csv(text);
  if (lines.empty()) fail(source_name, 0, "empty file");
  Columns columns(lines.front(), source_name);
  const size_t time = columns.at("time_s"), width = columns.at("mouth_width"), inner = columns.at("inner_height"),
               outer = columns.at("outer_height"), interocular = columns.at("interocular"), face_ok = columns.at("face_ok");
  LipTrack track;
  for (size_t i = 1; i < lines.size(); ++i) {
    const CsvLine& row = lines[i];
    if (row.fields.size() != columns.count())
      fail(source_name, row.number, "expected " + std::to_string(columns.count()) + " fields, found " + std::to_string(row.fields.size()));
    LipFrame f;
    f.time = number_at(row, time, source_name, "time_s");
    f.width = number_at(row, width, source_name, "mouth_width");
    f.inner_height = number_at(row, inner, source_name, "inner_height");
    f.outer_height = number_at(row, outer, source_name, "outer_height");
    f.face_scale = number_at(row, interocular, source_name, "interocular");
    double ok = number_at(row, face_ok, source_name, "face_ok");
    if (ok != 0 && ok != 1) fail(source_name, row.number, "face_ok must be 0 or 1");
    f.valid = ok == 1 && all_finite({f.width, f.inner_height, f.outer_height, f.face_scale}) && f.face_scale > 0;
    append_frame(track, f, source_name, row.number);
  }
  return finish(std::move(track), source_name);
}

LipTrack parse_plain_lip_csv(std::string_view text, std::string_view source_name) {
  auto lines = split_csv(text);
  if (lines.empty()) fail(source_name, 0, "empty file");
  size_t first = parse_number(lines.front().fields.front()) ? 0 : 1;  // a header is optional
  if (first == 1) {
    Columns columns(lines.front(), source_name);
    if (columns.at("time") != 0 || columns.at("width") != 1 || columns.at("height") != 2)
      fail(source_name, lines.front().number, "plain lip CSV columns must be time,width,height in that order");
  }
  LipTrack track;
  for (size_t i = first; i < lines.size(); ++i) {
    const CsvLine& row = lines[i];
    if (row.fields.size() != 3) fail(source_name, row.number, "expected 3 fields (time,width,height), found " + std::to_string(row.fields.size()));
    LipFrame f;
    f.time = number_at(row, 0, source_name, "time");
    // An empty measurement is a frame the tracker missed, not a malformed line.
    f.width = row.fields[1].empty() ? std::nan("") : number_at(row, 1, source_name, "width");
    f.inner_height = row.fields[2].empty() ? std::nan("") : number_at(row, 2, source_name, "height");
    f.valid = all_finite({f.width, f.inner_height});
    append_frame(track, f, source_name, row.number);
  }
  return finish(std::move(track), source_name);
}

LipTrack parse_openface_csv(std::string_view text, std::string_view source_name, double min_confidence) {
  auto lines = split_csv(text);
  if (lines.empty()) fail(source_name, 0, "empty file");
  Columns columns(lines.front(), source_name);
  const size_t time = columns.at("timestamp"), success = columns.at("success"), confidence = columns.at("confidence");
  std::optional<size_t> face_id;
  if (columns.has("face_id")) face_id = columns.at("face_id");
  auto x = [&](int p) { return columns.at("x_" + std::to_string(p)); };
  auto y = [&](int p) { return columns.at("y_" + std::to_string(p)); };
  // The landmarks this track needs: mouth corners, lip midpoints, eye corners.
  constexpr int kPoints[] = {36, 39, 42, 45, 48, 51, 54, 57, 62, 66};
  std::map<int, std::pair<size_t, size_t>> point_columns;
  for (int p : kPoints) point_columns[p] = {x(p), y(p)};

  LipTrack track;
  for (size_t i = 1; i < lines.size(); ++i) {
    const CsvLine& row = lines[i];
    if (row.fields.size() != columns.count())
      fail(source_name, row.number, "expected " + std::to_string(columns.count()) + " fields, found " + std::to_string(row.fields.size()));
    if (face_id && number_at(row, *face_id, source_name, "face_id") != 0) continue;
    std::map<int, std::pair<double, double>> pt;
    for (const auto& [p, xy] : point_columns)
      pt[p] = {number_at(row, xy.first, source_name, "x_" + std::to_string(p)),
               number_at(row, xy.second, source_name, "y_" + std::to_string(p))};
    auto dist = [&](int a, int b) { return distance(pt[a].first, pt[a].second, pt[b].first, pt[b].second); };
    LipFrame f;
    f.time = number_at(row, time, source_name, "timestamp");
    f.width = dist(48, 54);
    f.inner_height = dist(62, 66);
    f.outer_height = dist(51, 57);
    // Eye centre = midpoint of its two corners, as in the GRID CSVs.
    f.face_scale = distance((pt[36].first + pt[39].first) / 2, (pt[36].second + pt[39].second) / 2,
                            (pt[42].first + pt[45].first) / 2, (pt[42].second + pt[45].second) / 2);
    f.valid = number_at(row, success, source_name, "success") == 1 &&
              number_at(row, confidence, source_name, "confidence") >= min_confidence &&
              all_finite({f.width, f.inner_height, f.outer_height, f.face_scale}) && f.face_scale > 0;
    append_frame(track, f, source_name, row.number);
  }
  return finish(std::move(track), source_name);
}

LipTrackFormat detect_lip_track_format(std::string_view text) {
  auto lines = split_csv(text.substr(0, text.find('\n')));
  if (lines.empty()) return LipTrackFormat::Plain;
  bool grid = false, openface = false;
  for (std::string_view field : lines.front().fields) {
    grid = grid || field == "mouth_width";
    openface = openface || field == "x_48";
  }
  return grid ? LipTrackFormat::Grid : openface ? LipTrackFormat::OpenFace : LipTrackFormat::Plain;
}

LipTrack read_lip_track(const std::filesystem::path& path) {
  const std::string text = limits::read_limited_file(path, limits::kLipTrackBytes, "lip track");
  const std::string name = path.string();
  switch (detect_lip_track_format(text)) {
    case LipTrackFormat::Grid: return bridge_short_gaps(parse_grid_lip_csv(text, name));
    case LipTrackFormat::OpenFace: return bridge_short_gaps(parse_openface_csv(text, name));
    case LipTrackFormat::Plain: break;
  }
  return bridge_short_gaps(parse_plain_lip_csv(text, name));
}

LipTrack bridge_short_gaps(LipTrack track, int max_gap_frames) {
  auto& frames = track.frames;
  size_t i = 0;
  while (i < frames.size()) {
    if (frames[i].valid) {
      ++i;
      continue;
    }
    size_t gap_end = i;
    while (gap_end < frames.size() && !frames[gap_end].valid) ++gap_end;
    bool inside = i > 0 && gap_end < frames.size();
    if (inside && gap_end - i <= static_cast<size_t>(max_gap_frames)) {
      const LipFrame& a = frames[i - 1];
      const LipFrame& b = frames[gap_end];
      for (size_t k = i; k < gap_end; ++k) {
        double u = (frames[k].time - a.time) / (b.time - a.time);
        auto lerp = [u](double from, double to) { return from + u * (to - from); };
        frames[k].width = lerp(a.width, b.width);
        frames[k].inner_height = lerp(a.inner_height, b.inner_height);
        frames[k].outer_height = lerp(a.outer_height, b.outer_height);
        frames[k].face_scale = lerp(a.face_scale, b.face_scale);
        frames[k].valid = true;
        frames[k].bridged = true;
      }
    }
    i = gap_end;
  }
  return track;
}

}  // namespace vocalip
