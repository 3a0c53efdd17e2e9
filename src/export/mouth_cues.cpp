// Rhubarb Lip Sync mouth cues (mouth_cues.h) and Rhubarb's JSON and TSV files of them.
#include "export/mouth_cues.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "core/embedded_data.h"
#include "core/error.h"
#include "core/tsv.h"
#include "export/export_formats.h"
#include "phones/phone_set.h"

namespace vocalip {
namespace {

constexpr const char* kShapeTable = "export/rhubarb_shapes.tsv";
constexpr std::string_view kShapes = "ABCDEFGHX";
constexpr char kIdle = 'X';
constexpr char kClosed = 'A';
constexpr int kMinimumCue = int(kMinimumCueSeconds * 100 + 0.5);  // centiseconds
// Below this weight no vowel target shows, and the segment's own vowel decides.
constexpr double kDominantWeight = 0.05;

struct ShapeRule {
  char shape = kIdle;
  char open_shape = 0;  // 0: none
  double open_height = 0;
};

struct ShapeTable {
  std::map<std::string, ShapeRule, std::less<>> groups;
  std::map<std::pair<Language, std::string>, ShapeRule> phones;
};

ShapeTable parse_shape_table() {
  ShapeTable table;
  for (const TsvRow& row : parse_tsv(embedded_file(kShapeTable).value())) {
    auto fail = [&](const std::string& what) {
      throw Error(std::string(kShapeTable) + " line " + std::to_string(row.line) + ": " + what);
    };
    auto shape = [&](const std::string& field) {
      if (field.size() != 1 || kShapes.find(field[0]) == kShapes.npos)
        fail("'" + field + "' is not a Rhubarb mouth shape (A-H or X)");
      return field[0];
    };
    if (row.fields.size() != 5) fail("expected 5 tab-separated fields: scope name shape open_shape open_height");
    const std::string& scope = row.fields[0];
    const std::string& name = row.fields[1];
    ShapeRule rule{shape(row.fields[2])};
    if ((row.fields[3] == "-") != (row.fields[4] == "-")) fail("open_shape and open_height go together");
    if (row.fields[3] != "-") {
      rule.open_shape = shape(row.fields[3]);
      const std::string& height = row.fields[4];
      auto [end, error] = std::from_chars(height.data(), height.data() + height.size(), rule.open_height);
      if (error != std::errc() || end != height.data() + height.size()) fail("open_height must be a number");
    }
    bool unique = true;
    if (scope == "group") {
      const std::vector<std::string>& groups = lip_groups();
      if (std::find(groups.begin(), groups.end(), name) == groups.end()) fail("unknown lip group '" + name + "'");
      unique = table.groups.emplace(name, rule).second;
    } else if (scope == "en" || scope == "ja") {
      Language language = scope == "en" ? Language::English : Language::Japanese;
      if (!phone_set(language).find(name)) fail("'" + name + "' is not a phone of " + phone_set(language).name());
      unique = table.phones.emplace(std::pair(language, name), rule).second;
    } else {
      fail("scope must be group, en or ja");
    }
    if (!unique) fail("'" + name + "' is listed twice");
  }
  for (const std::string& group : lip_groups())
    if (!table.groups.count(group)) throw Error(std::string(kShapeTable) + ": no row for lip group '" + group + "'");
  return table;
}

const ShapeTable& shape_table() {
  static const ShapeTable table = parse_shape_table();
  return table;
}

// A stretch of time with one mouth shape, before rounding to centiseconds.
struct Piece {
  double start = 0;
  double end = 0;
  char shape = kIdle;
};

class CueBuilder {
 public:
  explicit CueBuilder(const Animation& animation) : animation_(animation), table_(shape_table()) {
    for (size_t n = 0; n < animation.weights.targets.size(); ++n)
      if (export_detail::is_vowel_target(animation.weights.targets[n])) vowel_targets_.push_back(n);
  }

  // The pieces of [0, duration]: segments of the timeline, pauses between and around them.
  std::vector<Piece> pieces() {
    const Timeline& timeline = animation_.timeline;
    double covered = 0;
    for (size_t i = 0; i < timeline.segments.size(); ++i) {
      const PhoneSegment& segment = timeline.segments[i];
      double start = std::max(segment.start, covered), end = std::min(segment.end, animation_.duration);
      if (end <= start) continue;
      if (start > covered) add_pause(covered, start);
      std::string group = lip_group(timeline, i);
      auto phone_rule = table_.phones.find(std::pair(timeline.language, segment.phone));
      if (phone_rule != table_.phones.end()) {
        add_span(start, end, [&](double t) { return shape_at(phone_rule->second, t); });
      } else if (export_detail::is_vowel_target(group)) {
        add_span(start, end, [&](double t) { return shape_at(table_.groups.at(dominant_vowel(group, t)), t); });
      } else {
        const ShapeRule& rule = table_.groups.at(group);
        add_span(start, end, [&](double t) { return shape_at(rule, t); });
      }
      covered = end;
    }
    if (covered < animation_.duration) add_pause(covered, animation_.duration);
    return std::move(pieces_);
  }

 private:
  char shape_at(const ShapeRule& rule, double t) const {
    bool open = rule.open_shape && animation_.lip.at(t).height >= rule.open_height;
    return open ? rule.open_shape : rule.shape;
  }

  // The vowel target whose weight is largest at t, or the segment's own vowel where none shows.
  const std::string& dominant_vowel(const std::string& own_vowel, double t) const {
    const std::string* dominant = &own_vowel;
    double largest = kDominantWeight;
    for (size_t n : vowel_targets_) {
      double weight = export_detail::weight_at(animation_.weights, n, t);
      if (weight > largest) largest = weight, dominant = &animation_.weights.targets[n];
    }
    return *dominant;
  }

  void add_pause(double start, double end) {
    const ShapeRule& rule = table_.groups.at(kPause);
    add_span(start, end, [&](double t) { return shape_at(rule, t); });
  }

  // One piece for each frame of the weight track inside [start, end), split halfway between frames; one
  // piece for the middle of a span too short to hold a frame.
  template <typename ShapeAt>
  void add_span(double start, double end, ShapeAt shape_at_time) {
    const double fps = animation_.weights.fps;
    const long first = long(std::ceil(start * fps - 1e-9));
    long last = long(std::ceil(end * fps - 1e-9)) - 1;  // the last frame before end
    if (first > last) {
      pieces_.push_back({start, end, shape_at_time((start + end) / 2)});
      return;
    }
    for (long k = first; k <= last; ++k)
      pieces_.push_back({k == first ? start : (double(k) - 0.5) / fps, k == last ? end : (double(k) + 0.5) / fps,
                         shape_at_time(double(k) / fps)});
  }

  const Animation& animation_;
  const ShapeTable& table_;
  std::vector<size_t> vowel_targets_;
  std::vector<Piece> pieces_;
};

struct CentisecondCue {
  int start = 0;
  int end = 0;
  char shape = kIdle;
  int length() const { return end - start; }
};

int centiseconds(double seconds) { return int(std::lround(seconds * 100)); }

// Whole centiseconds, contiguous from 0, equal neighbours merged, empty cues dropped.
std::vector<CentisecondCue> rounded_cues(const std::vector<Piece>& pieces, int end) {
  std::vector<CentisecondCue> cues;
  for (const Piece& piece : pieces) {
    int start = cues.empty() ? 0 : cues.back().end;
    int piece_end = std::min(centiseconds(piece.end), end);
    if (piece_end <= start) continue;
    if (!cues.empty() && cues.back().shape == piece.shape)
      cues.back().end = piece_end;
    else
      cues.push_back({start, piece_end, piece.shape});
  }
  if (!cues.empty()) cues.back().end = end;
  return cues;
}

// Rhubarb's minimum shape length (see mouth_cues.h for the rules).
std::vector<CentisecondCue> without_flicker(std::vector<CentisecondCue> cues) {
  std::vector<CentisecondCue> kept;
  for (size_t i = 0; i < cues.size(); ++i) {
    CentisecondCue cue = cues[i];
    const bool last = i + 1 == cues.size();
    if (!kept.empty() && kept.back().shape == cue.shape) {
      kept.back().end = cue.end;
    } else if (kept.empty() || last || cue.length() >= kMinimumCue) {
      kept.push_back(cue);
    } else if (cue.shape == kClosed) {
      // Lengthened into its neighbours as far as they stay long enough themselves: the cue before first,
      // as Rhubarb does (the lips close a little early), then the one after.
      int from_before = std::clamp(kept.back().length() - kMinimumCue, 0, kMinimumCue - cue.length());
      kept.back().end -= from_before;
      cue.start -= from_before;
      CentisecondCue& after = cues[i + 1];
      int from_after = std::clamp(after.length() - kMinimumCue, 0, kMinimumCue - cue.length());
      after.start += from_after;
      cue.end += from_after;
      kept.push_back(cue);
    } else if (kept.back().shape == kClosed) {
      cues[i + 1].start = cue.start;  // a closure is not held into the vowel after it: the next cue starts early
    } else {
      kept.back().end = cue.end;
    }
  }
  return kept;
}

// Rhubarb's time format: seconds with two decimals.
std::string cue_time(int centiseconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%d.%02d", centiseconds / 100, centiseconds % 100);
  return text;
}

int cue_end(const Animation& animation) { return int(std::floor(animation.duration * 100 + 1e-6)); }

}  // namespace

std::vector<MouthCue> mouth_cues(const Animation& animation) {
  const int end = cue_end(animation);
  std::vector<MouthCue> result;
  if (end > 0) {
    CueBuilder builder(animation);
    for (const CentisecondCue& cue : without_flicker(rounded_cues(builder.pieces(), end)))
      result.push_back({cue.start / 100.0, cue.end / 100.0, cue.shape});
  }
  if (result.empty()) result.push_back({0, 0, kIdle});  // Rhubarb writes an empty idle cue for silence
  return result;
}

namespace export_detail {

std::string write_rhubarb_json(const Animation& animation, const ExportOptions& options) {
  // Rhubarb's own layout, to the space: some readers of its files are line-based scripts.
  std::string text = "{\n  \"metadata\": {\n    \"soundFile\": " + nlohmann::json(options.sound_file).dump() +
                     ",\n    \"duration\": " + cue_time(cue_end(animation)) + "\n  },\n  \"mouthCues\": [\n";
  std::vector<MouthCue> cues = mouth_cues(animation);
  for (size_t i = 0; i < cues.size(); ++i) {
    text += "    { \"start\": " + cue_time(centiseconds(cues[i].start)) + ", \"end\": " +
            cue_time(centiseconds(cues[i].end)) + ", \"value\": \"" + cues[i].shape + "\" }";
    text += i + 1 < cues.size() ? ",\n" : "\n";
  }
  text += "  ]\n}\n";
  return text;
}

std::string write_rhubarb_tsv(const Animation& animation) {
  std::string text;
  for (const MouthCue& cue : mouth_cues(animation))
    if (cue.end > cue.start) text += cue_time(centiseconds(cue.start)) + "\t" + cue.shape + "\n";
  // Rhubarb's last line: the end of the recording, with the mouth at rest.
  text += cue_time(cue_end(animation)) + "\t" + kIdle + "\n";
  return text;
}

}  // namespace export_detail
}  // namespace vocalip
