// vocalip animate [AUDIO] (--text "..." | --text-file F | --labels FILE) [--lang] [--fps 30] [--model FILE]
//                 [--format NAME] [--vmd-morph a=あ ...] [--live2d-param a=ParamA ...] -o OUT
//                 [--apply-to MODEL.glb|.vrm [--morph a=NAME ...] -o ANIMATED.glb|.vrm]
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "cli/commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "export/exporter.h"
#include "export/gltf_apply.h"
#include "synth/synthesize.h"

namespace vocalip::cli {
namespace {

struct AnimateOptions {
  UtteranceInput input;
  double fps = 30;
  std::string model;
  std::string format;
  std::vector<std::string> vmd_morphs;
  std::vector<std::string> live2d_parameters;
  std::string apply_to;
  std::vector<std::string> morphs;
  std::string output;
};

// "a=あ" pairs of --vmd-morph, --live2d-param and --morph.
std::map<std::string, std::string> target_map(const std::vector<std::string>& pairs, const std::string& option) {
  std::map<std::string, std::string> map;
  for (const std::string& pair : pairs) {
    size_t equals = pair.find('=');
    if (equals == 0 || equals == std::string::npos || equals + 1 == pair.size())
      throw Error(option + " '" + pair + "' must be TARGET=NAME, e.g. " + option + " a=" +
                  (option == "--vmd-morph" ? "あ"
                   : option == "--morph"   ? "Fcl_MTH_A"
                                           : "ParamA"));
    map[pair.substr(0, equals)] = pair.substr(equals + 1);
  }
  return map;
}

bool is_gltf_model_name(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return extension == ".glb" || extension == ".vrm";
}

int run_animate(const AnimateOptions& options) {
  // Everything that can be refused without work is refused first.
  const bool to_stdout = options.output == "-";
  const bool apply = !options.apply_to.empty();
  if (!apply && !options.morphs.empty()) throw Error("--morph names a morph of the --apply-to model; give --apply-to MODEL");
  if (apply && !options.format.empty())
    throw Error("--apply-to writes the animated model, so it takes no --format; -o names the .glb or .vrm to write");
  if (apply && !to_stdout && !is_gltf_model_name(options.output))
    throw Error("with --apply-to, -o is the animated model: give a .glb or .vrm file name (not '" + options.output + "')");
  ExportFormat format =
      ((to_stdout && options.format.empty()) || apply) ? ExportFormat::Json : export_format_for(options.output, options.format);
  if (!(options.fps >= kMinFps && options.fps <= kMaxFps))
    throw Error("--fps " + std::to_string(options.fps) + " is out of range; give " + std::to_string(int(kMinFps)) + " to " +
                std::to_string(int(kMaxFps)));
  ExportOptions export_options;
  export_options.vmd_morph_names = target_map(options.vmd_morphs, "--vmd-morph");
  export_options.live2d_parameters = target_map(options.live2d_parameters, "--live2d-param");
  if (!options.input.audio.empty()) export_options.sound_file = std::filesystem::absolute(options.input.audio).string();
  std::optional<AnimatableModel> rig;
  if (apply) rig = read_animatable_model(options.apply_to, target_map(options.morphs, "--morph"));
  const ChosenModel chosen_model(options.model);
  const UnitModel& model = chosen_model.get();

  Utterance utterance = read_utterance(options.input);
  SynthesisResult result = synthesize(utterance.timeline, model, utterance.synthesis(options.fps));
  Animation animation{utterance.timeline, std::move(result.weights), std::move(result.lip), utterance.duration};
  std::string bytes = rig ? animated_model_bytes(*rig, animation, export_options.keyframe_tolerance)
                          : export_bytes(animation, format, export_options);
  if (to_stdout)
    std::cout << bytes;
  else
    write_file_atomically(options.output, bytes);
  return 0;
}

}  // namespace

Run add_animate_command(CLI::App& app) {
  auto options = std::make_shared<AnimateOptions>();
  CLI::App* command =
      app.add_subcommand("animate", "Lip-sync animation (weights of the a i u e o mouth shapes) for an utterance");
  add_utterance_options(*command, options->input, true);
  command->add_option("--fps", options->fps, "Output frame rate (1 to 240)")->capture_default_str();
  command->add_option("--model", options->model, "Unit model file (default: the built-in model trained on GRID)");
  command->add_option("--format", options->format,
                      "Output format: json csv vmd live2d rhubarb-json rhubarb-tsv lab textgrid vrma (default: by extension)");
  command->add_option("--vmd-morph", options->vmd_morphs, "MMD morph of a target, e.g. --vmd-morph a=あ (repeatable)");
  command->add_option("--live2d-param", options->live2d_parameters, "Live2D parameter for a target's weight, e.g. a=ParamA");
  command->add_option("--apply-to", options->apply_to,
                      "A glTF binary model (.glb, .vrm) to animate: -o writes it with the animation added");
  command->add_option("--morph", options->morphs,
                      "The --apply-to model's morph for a target, e.g. --morph a=Fcl_MTH_A (repeatable)");
  command
      ->add_option(
          "-o,--output", options->output,
          "Output file; the extension picks the format (.json .csv .vmd .motion3.json .vrma .lab .TextGrid); - for stdout")
      ->required();
  return [command, options] { return command->parsed() ? run_animate(*options) : -1; };
}

}  // namespace vocalip::cli
