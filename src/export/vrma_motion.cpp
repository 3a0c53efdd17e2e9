// VRM Animation (.vrma, format in exporter.h): a GLB with the VRMC_vrm_animation extension (specVersion 1.0).
// The extension maps each expression preset to a node of the file, whose translation.x is the expression's
// weight (y and z are 0); a humanoid with only the hips gives the T-pose rest height loaders compare with.
#include <algorithm>
#include <cmath>
#include <optional>

#include "core/error.h"
#include "export/export_formats.h"
#include "export/glb.h"
#include "export/keyframes.h"

namespace vocalip::export_detail {
namespace {

using Json = nlohmann::ordered_json;

// The rest position of the hips, a T-pose standing on the ground; the file animates no bones.
constexpr float kHipsHeight = 1.0f;
// Keys are stored as float32: reduce within what float rounding leaves of the tolerance.
constexpr double kFloatMargin = 1e-6;

}  // namespace

std::string write_vrma(const Animation& animation, const ExportOptions& options) {
  const std::vector<double> times = sample_times(animation.weights.fps, animation.duration);
  const double tolerance = std::max(0.0, options.keyframe_tolerance - kFloatMargin);
  Glb glb;
  Json& json = glb.json;
  json["asset"] = {{"version", "2.0"}, {"generator", "vocalip"}};
  json["extensionsUsed"] = {"VRMC_vrm_animation"};
  const size_t hips = append_element(json, "nodes", {{"name", "hips"}, {"translation", {0.0f, kHipsHeight, 0.0f}}});
  Json scene_nodes = {hips};
  Json presets = Json::object();
  Json channels = Json::array(), samplers = Json::array();
  for (const VrmPreset& preset : vrm_presets()) {
    std::optional<size_t> target = target_index(animation.weights, preset.target);
    if (!target) continue;
    std::vector<double> values;
    for (double t : times) values.push_back(std::clamp(weight_at(animation.weights, *target, t), 0.0, 1.0));
    std::vector<float> key_times, key_values;
    for (size_t k : keyframes_within(values, tolerance)) {
      key_times.push_back(float(times[k]));
      key_values.insert(key_values.end(), {float(values[k]), 0.0f, 0.0f});
    }
    const size_t node = append_element(json, "nodes", {{"name", preset.vrm1}});
    scene_nodes.push_back(node);
    presets[preset.vrm1] = {{"node", node}};
    samplers.push_back({{"input", append_float_accessor(glb, key_times, 1, true)},
                        {"interpolation", "LINEAR"},
                        {"output", append_float_accessor(glb, key_values, 3, false)}});
    channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", "translation"}}}});
  }
  if (channels.empty())
    throw Error("the animation has none of the vowel targets a i u e o, so a .vrma would have no expression tracks");
  json["scenes"] = {{{"nodes", scene_nodes}}};
  json["scene"] = 0;
  json["animations"] = {{{"name", "vocalip"}, {"channels", channels}, {"samplers", samplers}}};
  json["extensions"]["VRMC_vrm_animation"] = {{"specVersion", "1.0"},
                                              {"humanoid", {{"humanBones", {{"hips", {{"node", hips}}}}}}},
                                              {"expressions", {{"preset", presets}}}};
  return glb_bytes(glb);
}

}  // namespace vocalip::export_detail
