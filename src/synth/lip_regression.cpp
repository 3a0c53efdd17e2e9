#include "synth/lip_regression.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "core/embedded_data.h"
#include "core/error.h"
#include "core/tsv.h"
#include "phones/phone_set.h"
#include "synth/lip_motion.h"

namespace vocalip {
namespace {

// The features of one frame: the bias, then the tap means.
void features_at(const TapMeans& means, long frame, double* out) {
  *out++ = 1;
  means.at(frame, out);
}

TapMeans tap_means(const FramePosteriors& posteriors, const LipRegression& layout) {
  return TapMeans(posteriors, layout.classes, layout.taps, layout.tap_frames, "the lip regression needs");
}

std::vector<double> numbers(const TsvRow& row, std::string_view source) {
  std::vector<double> out;
  const std::string where = std::string(source) + " line " + std::to_string(row.line);
  for (size_t i = 1; i < row.fields.size(); ++i) out.push_back(tsv_number(row.fields[i], where));
  return out;
}

}  // namespace

std::vector<double> regression_features(const FramePosteriors& posteriors, const LipRegression& layout) {
  const TapMeans means = tap_means(posteriors, layout);
  const size_t width = layout.features();
  std::vector<double> out(posteriors.frames() * width);
  for (size_t f = 0; f < posteriors.frames(); ++f) features_at(means, long(f), &out[f * width]);
  return out;
}

RegressedLips regress_lips(const FramePosteriors& posteriors, const LipRegression& regression, double duration) {
  RegressedLips out;
  out.lips = {0, kLipMotionRate, std::vector<LipSample>(static_cast<size_t>(duration * kLipMotionRate) + 1)};
  out.closed.assign(out.lips.samples.size(), 0.0);
  if (posteriors.frames() == 0) return out;
  const TapMeans means = tap_means(posteriors, regression);
  std::vector<double> x(regression.features());
  const long last = long(posteriors.frames()) - 1;
  for (size_t i = 0; i < out.lips.samples.size(); ++i) {
    const long frame =
        std::clamp(std::lround((out.lips.time(i) - posteriors.first_frame_time) / posteriors.frame_seconds), 0L, last);
    features_at(means, frame, x.data());
    double value[3] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (size_t j = 0; j < x.size(); ++j) value[k] += regression.coefficients[size_t(k)][j] * x[j];
    out.lips.samples[i] = {value[0], value[1]};
    out.closed[i] = value[2];
  }
  return out;
}

std::vector<double> regressed_closures(const Timeline& timeline, const RegressedLips& regressed, double threshold,
                                       double height_weight) {
  std::vector<double> own;  // centres of the timeline's bilabials, in time order
  for (size_t i = 0; i < timeline.segments.size(); ++i)
    if (lip_group(timeline, i) == "bilabial") own.push_back((timeline.segments[i].start + timeline.segments[i].end) / 2);
  auto near_own = [&](double t) {
    auto b = std::upper_bound(own.begin(), own.end(), t - kRegressedClosureSpacingSeconds);
    return b != own.end() && *b < t + kRegressedClosureSpacingSeconds;
  };
  std::vector<double> closed = regressed.closed;
  for (size_t i = 0; i < closed.size(); ++i) closed[i] -= height_weight * regressed.lips.samples[i].height;
  const long reach = std::lround(kRegressedClosureSpacingSeconds / 2 * regressed.lips.sample_rate);
  std::vector<double> added;
  for (long i = 0; i < long(closed.size()); ++i) {
    if (closed[size_t(i)] < threshold) continue;
    bool peak = true;
    for (long j = std::max(0L, i - reach); peak && j <= std::min(long(closed.size()) - 1, i + reach); ++j)
      peak = closed[size_t(j)] < closed[size_t(i)] || (closed[size_t(j)] == closed[size_t(i)] && j >= i);
    const double t = regressed.lips.time(size_t(i));
    if (!peak || (!added.empty() && t - added.back() < kRegressedClosureSpacingSeconds) || near_own(t)) continue;
    added.push_back(t);
  }
  return added;
}

Timeline with_closures(const Timeline& timeline, const std::vector<double>& centres) {
  // The closures' spans, in time order and disjoint (they are further apart than they are long).
  struct Closure {
    double begin, end;
  };
  const double first = timeline.segments.front().start, last = timeline.segments.back().end;
  std::vector<Closure> added;
  for (double t : centres)
    if (t + kRegressedClosureSeconds / 2 > first && t - kRegressedClosureSeconds / 2 < last)
      added.push_back({std::max(first, t - kRegressedClosureSeconds / 2), std::min(last, t + kRegressedClosureSeconds / 2)});
  // One pass: each segment cut around the closures that overlap it.
  Timeline out = timeline;
  out.segments.clear();
  size_t next = 0;  // the first closure that may still overlap a segment
  for (const PhoneSegment& s : timeline.segments) {
    double from = s.start;
    while (next < added.size() && added[next].end <= s.start) ++next;
    for (size_t k = next; k < added.size() && added[k].begin < s.end; ++k) {
      const Closure& c = added[k];
      if (from < c.begin) out.segments.push_back({from, c.begin, s.phone, s.word});
      if (out.segments.empty() || out.segments.back().phone != "M" || out.segments.back().end != c.end)
        out.segments.push_back({c.begin, c.end, "M", ""});
      from = std::max(from, c.end);
    }
    if (from < s.end) out.segments.push_back({from, s.end, s.phone, s.word});
  }
  return out;
}

LipRegression parse_lip_regression(std::string_view tsv, std::string_view source) {
  LipRegression r;
  std::set<std::string> seen;
  int last_line = 0;
  for (const TsvRow& row : parse_tsv(tsv)) {
    auto fail = [&](const std::string& what) {
      throw Error(std::string(source) + " line " + std::to_string(row.line) + ": " + what);
    };
    last_line = row.line;
    const std::string& key = row.fields.front();
    if (!seen.insert(key).second) fail("'" + key + "' is given twice");
    if (key == "classes") {
      r.classes.assign(row.fields.begin() + 1, row.fields.end());
      if (r.classes.empty() || std::set<std::string>(r.classes.begin(), r.classes.end()).size() != r.classes.size())
        fail("classes must be named, each once");
    } else if (key == "taps" || key == "tap_frames") {
      std::vector<double> values = numbers(row, source);
      for (double v : values)
        if (v != std::floor(v) || std::abs(v) > 1000) fail(key + " must be whole numbers of frames, at most 1000");
      if (key == "taps") {
        if (values.empty()) fail("no taps");
        r.taps.assign(values.begin(), values.end());
      } else {
        if (values.size() != 1 || values[0] < 1) fail("tap_frames must be one number of at least 1");
        r.tap_frames = int(values[0]);
      }
    } else if (key == "width" || key == "height" || key == "closed") {
      r.coefficients[key == "width" ? 0 : key == "height" ? 1 : 2] = numbers(row, source);
    } else {
      fail("unknown row '" + key + "' (expected classes, taps, tap_frames, width, height, closed)");
    }
  }
  for (const char* key : {"classes", "taps", "tap_frames", "width", "height", "closed"})
    if (!seen.count(key)) throw Error(std::string(source) + ": no '" + key + "' row");
  for (const auto& c : r.coefficients)
    if (c.size() != r.features())
      throw Error(std::string(source) + " line " + std::to_string(last_line) + ": width, height and closed need " +
                  std::to_string(r.features()) + " coefficients each (1 + taps x classes)");
  return r;
}

std::string lip_regression_tsv(const LipRegression& r, std::string_view comment) {
  std::string out = tsv_comment(comment);
  out += "classes";
  for (const std::string& c : r.classes) out += "\t" + c;
  out += "\ntaps";
  for (int t : r.taps) out += "\t" + std::to_string(t);
  out += "\ntap_frames\t" + std::to_string(r.tap_frames) + "\n";
  for (int k = 0; k < 3; ++k) {
    out += k == 0 ? "width" : k == 1 ? "height" : "closed";
    for (double v : r.coefficients[size_t(k)]) out += "\t" + tsv_number_text(v);
    out += "\n";
  }
  return out;
}

namespace {
LipRegression embedded_lip_regression(const char* name) {
  auto text = embedded_file(name);
  return text ? parse_lip_regression(*text, name) : LipRegression{};
}
}  // namespace

const LipRegression& default_lip_regression() {
  static const LipRegression regression = embedded_lip_regression("recognition/en_lip_regression.tsv");
  return regression;
}

const LipRegression& default_live_lip_regression() {
  static const LipRegression regression = embedded_lip_regression("recognition/en_lip_regression_live.tsv");
  return regression;
}

}  // namespace vocalip
