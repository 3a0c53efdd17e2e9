// Live2D Cubism motion (.motion3.json, format in exporter.h; schema: Live2D/CubismSpecs motion3.json.md).
#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "core/error.h"
#include "export/export_formats.h"
#include "export/keyframes.h"

namespace vocalip::export_detail {
namespace {

using Json = nlohmann::ordered_json;

constexpr int kMotionVersion = 3;
constexpr int kLinearSegment = 0;  // segment identifier: a straight line to the next point
constexpr int kValueDecimals = 4;
constexpr int kTimeDecimals = 6;
// Cubism's standard parameter ids for the mouth.
constexpr const char* kMouthOpen = "ParamMouthOpenY";
constexpr const char* kMouthForm = "ParamMouthForm";

struct Curve {
  std::string id;
  std::vector<double> values;  // at the motion's sample times
};

std::vector<Curve> curves(const Animation& animation, const std::vector<double>& times,
                          const ExportOptions& options) {
  Curve open{kMouthOpen, {}}, form{kMouthForm, {}};
  for (double t : times) {
    LipSample lip = animation.lip.at(t);
    open.values.push_back(std::clamp(lip.height, 0.0, 1.0));
    form.values.push_back(std::clamp(lip.width, -1.0, 1.0));  // wider than neutral is spread (+), narrower rounded
  }
  std::vector<Curve> result{std::move(open), std::move(form)};
  std::set<std::string> ids{kMouthOpen, kMouthForm};
  for (const auto& [target, id] : options.live2d_parameters) {
    std::optional<size_t> n = target_index(animation.weights, target);
    if (!n)
      throw Error("no target '" + target + "' for the Live2D parameter '" + id + "'; the animation's targets are " +
                  target_list(animation.weights));
    if (id.empty()) throw Error("the Live2D parameter id of target '" + target + "' is empty");
    if (!ids.insert(id).second)  // Cubism would apply one curve over the other
      throw Error("the Live2D parameter '" + id + "' is given two curves; name a parameter once (" +
                  kMouthOpen + " and " + kMouthForm + " are written from the lips)");
    Curve curve{id, {}};
    for (double t : times) curve.values.push_back(std::clamp(weight_at(animation.weights, *n, t), 0.0, 1.0));
    result.push_back(std::move(curve));
  }
  return result;
}

}  // namespace

std::string write_live2d_motion(const Animation& animation, const ExportOptions& options) {
  // Every curve spans the whole motion and has at least one segment (Cubism reads a curve as a first point
  // and the segments after it).
  const std::vector<double> times = sample_times(animation.weights.fps, animation.duration);
  // Values are rounded before reduction, and reduced within what rounding values and times leaves of the
  // tolerance (twice the value rounding covers both), so the file's curves are within the tolerance.
  const double rounding_margin = 1.0 / std::pow(10.0, kValueDecimals);
  const double tolerance = std::max(0.0, options.keyframe_tolerance - rounding_margin);
  Json json_curves = Json::array();
  size_t segment_count = 0, point_count = 0;
  for (Curve& curve : curves(animation, times, options)) {
    for (double& value : curve.values) value = rounded(value, kValueDecimals);
    std::vector<size_t> keys = keyframes_within(curve.values, tolerance);
    Json segments = Json::array();
    for (size_t i = 0; i < keys.size(); ++i) {
      if (i > 0) segments.push_back(kLinearSegment);
      segments.push_back(rounded(times[keys[i]], kTimeDecimals));
      segments.push_back(curve.values[keys[i]]);
    }
    // What Cubism's loader allocates: a curve's first point, then one point for each linear segment.
    segment_count += keys.size() - 1;
    point_count += keys.size();
    json_curves.push_back({{"Target", "Parameter"}, {"Id", curve.id}, {"Segments", std::move(segments)}});
  }
  Json document;
  document["Version"] = kMotionVersion;
  document["Meta"] = {{"Duration", rounded(animation.duration, kTimeDecimals)},
                      {"Fps", animation.weights.fps},
                      {"Loop", false},
                      {"AreBeziersRestricted", true},
                      {"CurveCount", json_curves.size()},
                      {"TotalSegmentCount", segment_count},
                      {"TotalPointCount", point_count},
                      {"UserDataCount", 0},
                      {"TotalUserDataSize", 0}};
  document["Curves"] = std::move(json_curves);
  return document.dump() + "\n";
}

}  // namespace vocalip::export_detail
