#pragma once
// --apply-to: the animation as a morph-target animation added to a user's glTF binary model (.glb, .vrm).
// The vowel targets are found on the model (VRM 1.0 expressions, VRM 0.x blend shape groups, or mesh target
// names from data/export/gltf_morphs.tsv, or named by hand), and one glTF animation "vocalip" is appended
// with a weights channel for every node whose mesh has them. Everything else in the file is written back as
// it was read (glb.h).
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "export/animation.h"
#include "export/glb.h"

namespace vocalip {

// One morph target a vowel target drives: morph `morph` of mesh `mesh` at weight * the target's weight.
struct MorphBinding {
  std::string target;  // "a" .. "o"
  size_t mesh = 0;
  size_t morph = 0;
  double weight = 1;
};

struct AnimatableModel {
  Glb glb;
  std::string name;                   // the model file, for messages
  std::vector<MorphBinding> bindings;  // at least one
  std::string found_by;                // how: "VRM 1.0 expressions", "VRM 0.x blend shapes", "morph names", "--morph"
};

// The model and its vowel morphs. morph_names ("a" -> a morph name of the model, from --morph) take the
// place of the automatic search for those targets. Throws Error for a file that is not a glTF 2.0 binary,
// and for a model without morphs for any vowel (or without a morph named in morph_names), listing the morph
// names it has.
AnimatableModel animatable_model(std::string_view bytes, const std::string& name,
                                 const std::map<std::string, std::string>& morph_names);
AnimatableModel read_animatable_model(const std::filesystem::path& path,
                                      const std::map<std::string, std::string>& morph_names);

// The model with the animation appended: for each animated mesh one LINEAR weights sampler from 0 to the
// duration (all of the mesh's morph targets, those not bound held at 0), keys reduced so that every bound
// morph is within keyframe_tolerance of the weights. An animation "vocalip" the model already has (from an
// earlier run) is replaced; its key data stays in the buffer, unreferenced.
std::string animated_model_bytes(const AnimatableModel& model, const Animation& animation, double keyframe_tolerance);

}  // namespace vocalip
