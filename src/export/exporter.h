#pragma once
// The export stage: one interface for every file format that rigs and animation tools read. The format comes
// from the output file's extension or from a format name (the CLI's --format).
//
// Formats (name, extension):
// - json (.json): the animate result, columnar, one value a frame:
//     {"version":1,"fps":F,"duration":S,"targets":["a","i","u","e","o",...],
//      "weights":{"a":[w0,w1,...],...},"lip":{"width":[...],"height":[...]},
//      "phonemes":[{"start":S,"end":S,"phone":"AH","group":"a"},...]}
//   Frame k is at k / fps. weights: each target's blend weight in [0, 1], 4 decimals. lip: the lip trajectory
//   at the same frames in the model's units (displacement from the neutral closed mouth; height 1 is a
//   wide-open vowel), 4 decimals; whole numbers are written as integers (0, 1). phonemes: the timeline, times
//   to the microsecond, group = its lip group.
// - csv (.csv): header "time,a,i,u,e,o,width,height", then any extra targets; one row a frame, time in seconds.
// - vmd (.vmd): MMD motion, Vocaloid Motion Data 0002: the header, the model name (20 bytes), no bone keys,
//   morph keys (name 15 bytes Shift-JIS, frame uint32, weight float32, little-endian) for every target with a
//   morph name, no camera, light, shadow or IK keys. MMD runs at 30 fps: the weights are resampled to frames
//   0 .. duration * 30, and each morph keeps only the keys its linear interpolation needs (keyframe_tolerance),
//   always its first and last frame, so that the motion sets every morph from start to end.
// - live2d (.motion3.json): Live2D Cubism 3+ motion (Version 3), linear segments, at the weights' frame rate:
//   ParamMouthOpenY = lip height clamped to 0..1, ParamMouthForm = lip width clamped to -1..1 (spread +,
//   rounded -), and a curve for each target of live2d_parameters; keys reduced as for vmd, each curve from 0 to
//   the duration. The Meta counts (curves, segments, points) are those Cubism's loader allocates.
// - rhubarb-json, rhubarb-tsv (by name only: .json is vocalip's own): Rhubarb Lip Sync's mouth cues, so that
//   tools reading Rhubarb files read these unchanged; see mouth_cues.h.
// - vrma (.vrma): VRM Animation, a glTF 2.0 binary with the VRMC_vrm_animation extension (specVersion 1.0):
//   for each vowel target a node bound to its VRM 1.0 expression preset (a i u e o -> aa ih ou ee oh,
//   data/export/vrm_expressions.tsv), whose translation.x is the weight, animated by a LINEAR sampler from 0 to
//   the duration at the weights' frame rate with keys reduced as for vmd; a humanoid with only the hips (at
//   1 m, no tracks). Other targets are not written (VRM has no preset for them).
// - lab (.lab), textgrid (.TextGrid): the phoneme timeline as label files (labels/labels.h).
// A user's glTF model with the animation added (--apply-to) is not a format of its own: see gltf_apply.h.
#include <filesystem>
#include <map>
#include <string>
#include <string_view>

#include "export/animation.h"

namespace vocalip {

enum class ExportFormat { Json, Csv, Vmd, Live2dMotion, RhubarbJson, RhubarbTsv, Lab, TextGrid, Vrma };

struct ExportOptions {
  // Keyframe formats (vmd, live2d, vrma, --apply-to) drop keys that linear interpolation of the kept ones reproduces within
  // this tolerance (weights and parameters are 0..1, so 0.01 is 1 % of the range).
  double keyframe_tolerance = 0.01;
  // vmd: the MMD morph of each target, overriding data/export/mmd_morphs.tsv (a i u e o -> あ い う え お).
  // Targets without a morph name (extra rig shapes not named here) are not written.
  std::map<std::string, std::string> vmd_morph_names;
  std::string vmd_model_name = "vocalip";  // the VMD header's model name: MMD shows it, any model can load it
  // live2d: a parameter curve for each named target's weight, e.g. {"a", "ParamA"}, beside the mouth curves.
  std::map<std::string, std::string> live2d_parameters;
  // rhubarb-json: the "soundFile" of the metadata (Rhubarb writes the audio's absolute path; "" without audio).
  std::string sound_file;
};

// The format named (case-insensitive: json csv vmd live2d rhubarb-json rhubarb-tsv lab textgrid vrma), or, with no
// name, the one the extension of path says. Throws Error listing the supported names or extensions.
ExportFormat export_format_for(const std::filesystem::path& path, std::string_view format_name = {});
std::string_view export_format_name(ExportFormat format);

// The file's contents. Throws Error for an inconsistent animation (targets and weight rows that disagree,
// non-finite values, no frames, a duration that is not positive) and for options a format cannot honour
// (a morph name Shift-JIS cannot encode, a target the animation does not have, ...).
std::string export_bytes(const Animation& animation, ExportFormat format, const ExportOptions& options = {});

// Writes export_bytes to path atomically: everything is formatted before the disk is touched, then written to
// a temporary file beside path and renamed into place, so an existing file is replaced whole or not at all.
void write_export(const Animation& animation, ExportFormat format, const std::filesystem::path& path,
                  const ExportOptions& options = {});

}  // namespace vocalip
