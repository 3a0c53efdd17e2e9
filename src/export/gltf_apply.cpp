// --apply-to (gltf_apply.h): finding a model's vowel morphs and appending the morph-target animation.
#include "export/gltf_apply.h"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "core/embedded_data.h"
#include "core/error.h"
#include "core/tsv.h"
#include "export/export_formats.h"
#include "export/keyframes.h"

namespace vocalip {
namespace {

using Json = nlohmann::ordered_json;
using export_detail::VrmPreset;

// Keys are stored as float32: reduce within what float rounding leaves of the tolerance.
constexpr double kFloatMargin = 1e-6;
constexpr size_t kListedMorphs = 40;  // morph names an error message lists at most
constexpr const char* kAnimationName = "vocalip";

std::string ascii_lower(std::string_view text) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return lower;
}

// target -> the morph names of data/export/gltf_morphs.tsv, in order of preference.
const std::map<std::string, std::vector<std::string>>& known_morph_names() {
  static const std::map<std::string, std::vector<std::string>> names = [] {
    std::map<std::string, std::vector<std::string>> result;
    for (const TsvRow& row : parse_tsv(embedded_file("export/gltf_morphs.tsv").value())) {
      if (row.fields.size() != 2)
        throw Error("export/gltf_morphs.tsv line " + std::to_string(row.line) + ": expected target and morph name");
      result[row.fields[0]].push_back(row.fields[1]);
    }
    return result;
  }();
  return names;
}

const Json* member(const Json& object, const char* key) {
  if (!object.is_object()) return nullptr;
  auto found = object.find(key);
  return found == object.end() ? nullptr : &*found;
}

const Json& array_of(const Json& json, const char* key) {
  static const Json empty = Json::array();
  const Json* array = member(json, key);
  return array && array->is_array() ? *array : empty;
}

std::optional<size_t> index_in(const Json& object, const char* key) {
  const Json* value = member(object, key);
  if (!value || !value->is_number_integer() || value->get<long long>() < 0) return std::nullopt;
  return size_t(value->get<long long>());
}

size_t morph_count(const Json& mesh) {
  const Json& primitives = array_of(mesh, "primitives");
  return primitives.empty() ? 0 : array_of(primitives[0], "targets").size();
}

// The mesh's morph target names (extras.targetNames, as three.js and Blender read them); "" where unnamed.
std::vector<std::string> morph_names_of(const Json& mesh) {
  std::vector<std::string> names(morph_count(mesh));
  const Json* extras = member(mesh, "extras");
  if (!extras) return names;
  const Json& listed = array_of(*extras, "targetNames");
  for (size_t k = 0; k < names.size() && k < listed.size(); ++k)
    if (listed[k].is_string()) names[k] = listed[k].get<std::string>();
  return names;
}

std::string mesh_label(const Json& meshes, size_t m) {
  const Json* name = member(meshes[m], "name");
  return name && name->is_string() && !name->get<std::string>().empty() ? "'" + name->get<std::string>() + "'"
                                                                         : "mesh " + std::to_string(m);
}

// "'Face': Smile, Blink; 'Mouth': A, I": the morphs a model has, for error messages.
std::string morph_listing(const Json& json) {
  const Json& meshes = array_of(json, "meshes");
  std::string listing;
  size_t listed = 0, total = 0;
  for (size_t m = 0; m < meshes.size(); ++m) {
    std::vector<std::string> names = morph_names_of(meshes[m]);
    if (names.empty()) continue;
    std::string entry;
    for (size_t k = 0; k < names.size(); ++k, ++total) {
      if (listed >= kListedMorphs) continue;
      entry += (entry.empty() ? "" : ", ") + (names[k].empty() ? "#" + std::to_string(k) : names[k]);
      ++listed;
    }
    if (!entry.empty()) listing += (listing.empty() ? "" : "; ") + mesh_label(meshes, m) + ": " + entry;
  }
  if (total == 0) return "it has no morph targets at all";
  if (total > listed) listing += "; and " + std::to_string(total - listed) + " more";
  return "its morphs are " + listing;
}

// A binding if mesh m has morph k.
void add_binding(std::vector<MorphBinding>& out, const Json& json, const std::string& target, std::optional<size_t> mesh,
          std::optional<size_t> morph, double weight) {
  const Json& meshes = array_of(json, "meshes");
  if (mesh && morph && *mesh < meshes.size() && *morph < morph_count(meshes[*mesh]) && weight > 0)
    out.push_back({target, *mesh, *morph, weight});
}

std::vector<MorphBinding> vrm1_bindings(const Json& json, const VrmPreset& preset) {
  std::vector<MorphBinding> result;
  const Json* extensions = member(json, "extensions");
  const Json* vrm = extensions ? member(*extensions, "VRMC_vrm") : nullptr;
  const Json* expressions = vrm ? member(*vrm, "expressions") : nullptr;
  const Json* presets = expressions ? member(*expressions, "preset") : nullptr;
  const Json* expression = presets ? member(*presets, preset.vrm1.c_str()) : nullptr;
  if (!expression) return result;
  const Json& nodes = array_of(json, "nodes");
  for (const Json& binding : array_of(*expression, "morphTargetBinds")) {
    std::optional<size_t> node = index_in(binding, "node");
    if (!node || *node >= nodes.size()) continue;
    const Json* weight = member(binding, "weight");
    add_binding(result, json, preset.target, index_in(nodes[*node], "mesh"), index_in(binding, "index"),
         weight && weight->is_number() ? weight->get<double>() : 1.0);
  }
  return result;
}

std::vector<MorphBinding> vrm0_bindings(const Json& json, const VrmPreset& preset) {
  std::vector<MorphBinding> result;
  const Json* extensions = member(json, "extensions");
  const Json* vrm = extensions ? member(*extensions, "VRM") : nullptr;
  const Json* master = vrm ? member(*vrm, "blendShapeMaster") : nullptr;
  if (!master) return result;
  for (const Json& group : array_of(*master, "blendShapeGroups")) {
    const Json* name = member(group, "presetName");
    if (!name || !name->is_string() || ascii_lower(name->get<std::string>()) != preset.vrm0) continue;
    for (const Json& binding : array_of(group, "binds")) {
      const Json* weight = member(binding, "weight");  // VRM 0.x weights are 0 to 100
      add_binding(result, json, preset.target, index_in(binding, "mesh"), index_in(binding, "index"),
           weight && weight->is_number() ? weight->get<double>() / 100 : 1.0);
    }
  }
  return result;
}

// In each mesh, the morph named by the table's first name for the target that the mesh has.
std::vector<MorphBinding> named_bindings(const Json& json, const std::string& target) {
  std::vector<MorphBinding> result;
  auto known = known_morph_names().find(target);
  if (known == known_morph_names().end()) return result;
  const Json& meshes = array_of(json, "meshes");
  for (size_t m = 0; m < meshes.size(); ++m) {
    std::vector<std::string> names = morph_names_of(meshes[m]);
    for (std::string& name : names) name = ascii_lower(name);
    for (const std::string& wanted : known->second) {
      auto found = std::find(names.begin(), names.end(), ascii_lower(wanted));
      if (found == names.end()) continue;
      add_binding(result, json, target, m, size_t(found - names.begin()), 1.0);
      break;
    }
  }
  return result;
}

// Every mesh's morph with exactly this name (--morph).
std::vector<MorphBinding> bindings_by_name(const Json& json, const std::string& target, const std::string& name) {
  std::vector<MorphBinding> result;
  const Json& meshes = array_of(json, "meshes");
  for (size_t m = 0; m < meshes.size(); ++m) {
    std::vector<std::string> names = morph_names_of(meshes[m]);
    auto found = std::find(names.begin(), names.end(), name);
    if (found != names.end()) add_binding(result, json, target, m, size_t(found - names.begin()), 1.0);
  }
  return result;
}

std::string read_bytes(const std::filesystem::path& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw Error("the model '" + path.string() + "' is a folder; give a .glb or .vrm file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read the model '" + path.string() + "'; check the path");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

void add_method(std::string& found_by, const char* method) {
  if (found_by.find(method) == std::string::npos) found_by += (found_by.empty() ? "" : ", ") + std::string(method);
}

}  // namespace

AnimatableModel animatable_model(std::string_view bytes, const std::string& name,
                                 const std::map<std::string, std::string>& morph_names) {
  AnimatableModel model{parse_glb(bytes, name), name, {}, {}};
  check_appendable(model.glb);
  const Json& json = model.glb.json;
  for (const auto& [target, morph] : morph_names) {
    std::vector<MorphBinding> found = bindings_by_name(json, target, morph);
    if (found.empty())
      throw Error("the model '" + name + "' has no morph target named '" + morph + "' (--morph " + target + "=" +
                  morph + "); " + morph_listing(json));
    model.bindings.insert(model.bindings.end(), found.begin(), found.end());
    add_method(model.found_by, "--morph");
  }
  for (const VrmPreset& preset : export_detail::vrm_presets()) {
    if (morph_names.contains(preset.target)) continue;
    std::vector<MorphBinding> found;
    const char* method = nullptr;
    if (found = vrm1_bindings(json, preset); !found.empty())
      method = "VRM 1.0 expressions";
    else if (found = vrm0_bindings(json, preset); !found.empty())
      method = "VRM 0.x blend shapes";
    else if (found = named_bindings(json, preset.target); !found.empty())
      method = "morph names";
    if (!method) continue;
    model.bindings.insert(model.bindings.end(), found.begin(), found.end());
    add_method(model.found_by, method);
  }
  if (model.bindings.empty()) {
    std::string examples;
    for (const std::string& example : known_morph_names().begin()->second)
      examples += (examples.empty() ? "" : ", ") + example;
    throw Error("the model '" + name + "' has no morph targets for the vowels a i u e o (no VRM expressions aa ih "
                "ou ee oh, no morphs named like " + examples + "); " + morph_listing(json) +
                "; name them with --morph a=NAME --morph i=NAME ...");
  }
  return model;
}

AnimatableModel read_animatable_model(const std::filesystem::path& path,
                                      const std::map<std::string, std::string>& morph_names) {
  return animatable_model(read_bytes(path), path.string(), morph_names);
}

std::string animated_model_bytes(const AnimatableModel& model, const Animation& animation, double keyframe_tolerance) {
  if (!(keyframe_tolerance >= 0)) throw Error("the keyframe tolerance must be 0 or more");
  export_detail::check_animation(animation);
  const std::vector<double> times = export_detail::sample_times(animation.weights.fps, animation.duration);
  const double tolerance = std::max(0.0, keyframe_tolerance - kFloatMargin);
  Glb glb = model.glb;
  const Json& meshes = array_of(glb.json, "meshes");
  const Json& nodes = array_of(glb.json, "nodes");
  std::map<size_t, std::map<size_t, std::vector<double>>> curves;  // mesh -> morph -> values at times
  for (const MorphBinding& binding : model.bindings) {
    std::optional<size_t> target = export_detail::target_index(animation.weights, binding.target);
    if (!target)
      throw Error("no target '" + binding.target + "' to drive the model's morphs; the animation's targets are " +
                  export_detail::target_list(animation.weights));
    std::vector<double>& curve = curves[binding.mesh][binding.morph];
    curve.resize(times.size(), 0.0);
    for (size_t k = 0; k < times.size(); ++k)
      curve[k] += binding.weight * export_detail::weight_at(animation.weights, *target, times[k]);
  }
  Json channels = Json::array(), samplers = Json::array();
  for (auto& [mesh, morphs] : curves) {
    std::vector<std::vector<double>> bound;
    for (auto& [morph, curve] : morphs) {
      for (double& value : curve) value = std::clamp(value, 0.0, 1.0);  // expressions add up, morphs stop at 1
      bound.push_back(curve);
    }
    const std::vector<size_t> keys = shared_keyframes_within(bound, tolerance);  // one sampler: shared keys
    std::vector<size_t> users;
    for (size_t n = 0; n < nodes.size(); ++n)
      if (index_in(nodes[n], "mesh") == mesh) users.push_back(n);
    if (users.empty()) continue;
    const size_t count = morph_count(meshes[mesh]);
    std::vector<float> key_times, key_values;
    for (size_t k : keys) {
      key_times.push_back(float(times[k]));
      for (size_t morph = 0; morph < count; ++morph)
        key_values.push_back(morphs.contains(morph) ? float(morphs.at(morph)[k]) : 0.0f);
    }
    samplers.push_back({{"input", append_float_accessor(glb, key_times, 1, true)},
                        {"interpolation", "LINEAR"},
                        {"output", append_float_accessor(glb, key_values, 1, false)}});
    for (size_t node : users)
      channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", "weights"}}}});
  }
  if (channels.empty())
    throw Error("the vowel morphs of the model '" + model.name + "' are on meshes that no node of it shows");
  // A model animated before (its output given as --apply-to again) gets the new animation in place of the old.
  if (auto animations = glb.json.find("animations"); animations != glb.json.end() && animations->is_array())
    animations->erase(std::remove_if(animations->begin(), animations->end(),
                                     [](const Json& a) { return a.is_object() && a.value("name", Json()) == kAnimationName; }),
                      animations->end());
  append_element(glb.json, "animations", {{"name", kAnimationName}, {"channels", channels}, {"samplers", samplers}});
  return glb_bytes(glb);
}

}  // namespace vocalip
