// vocalip animate [AUDIO] (--text "..." | --text-file F | --labels FILE) [--lang] [--fps 30] [--model FILE]
//                 [--format NAME] [--vmd-morph a=あ ...] [--live2d-param a=ParamA ...] -o OUT
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "cli/commands.h"
#include "core/error.h"
#include "export/exporter.h"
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
  std::string output;
};

// "a=あ" pairs of --vmd-morph and --live2d-param.
std::map<std::string, std::string> target_map(const std::vector<std::string>& pairs, const std::string& option) {
  std::map<std::string, std::string> map;
  for (const std::string& pair : pairs) {
    size_t equals = pair.find('=');
    if (equals == 0 || equals == std::string::npos || equals + 1 == pair.size())
      throw Error(option + " '" + pair + "' must be TARGET=NAME, e.g. " + option + " a=" + (option == "--vmd-morph" ? "あ" : "ParamA"));
    map[pair.substr(0, equals)] = pair.substr(equals + 1);
  }
  return map;
}

int run_animate(const AnimateOptions& options) {
  // Everything that can be refused without work is refused first.
  const bool to_stdout = options.output == "-";
  ExportFormat format = to_stdout && options.format.empty() ? ExportFormat::Json : export_format_for(options.output, options.format);
  if (!(options.fps >= kMinFps && options.fps <= kMaxFps))
    throw Error("--fps " + std::to_string(options.fps) + " is out of range; give " + std::to_string(int(kMinFps)) +
                " to " + std::to_string(int(kMaxFps)));
  ExportOptions export_options;
  export_options.vmd_morph_names = target_map(options.vmd_morphs, "--vmd-morph");
  export_options.live2d_parameters = target_map(options.live2d_parameters, "--live2d-param");
  if (!options.input.audio.empty()) export_options.sound_file = std::filesystem::absolute(options.input.audio).string();
  const ChosenModel chosen_model(options.model);
  const UnitModel& model = chosen_model.get();

  Utterance utterance = read_utterance(options.input);
  SynthesisOptions synthesis;
  synthesis.fps = options.fps;
  SynthesisResult result = synthesize(utterance.timeline, model, synthesis);
  Animation animation{utterance.timeline, std::move(result.weights), std::move(result.lip), utterance.duration};
  if (to_stdout)
    std::cout << export_bytes(animation, format, export_options);
  else
    write_export(animation, format, options.output, export_options);
  return 0;
}

}  // namespace

Run add_animate_command(CLI::App& app) {
  auto options = std::make_shared<AnimateOptions>();
  CLI::App* command = app.add_subcommand("animate", "Lip-sync animation (weights of the a i u e o mouth shapes) for an utterance");
  add_utterance_options(*command, options->input, true);
  command->add_option("--fps", options->fps, "Output frame rate (1 to 240)")->capture_default_str();
  command->add_option("--model", options->model, "Unit model file (default: the built-in model trained on GRID)");
  command->add_option("--format", options->format,
                      "Output format: json csv vmd live2d rhubarb-json rhubarb-tsv lab textgrid (default: by extension)");
  command->add_option("--vmd-morph", options->vmd_morphs, "MMD morph of a target, e.g. --vmd-morph a=あ (repeatable)");
  command->add_option("--live2d-param", options->live2d_parameters, "Live2D parameter for a target's weight, e.g. a=ParamA");
  command->add_option("-o,--output", options->output, "Output file; the extension picks the format (.json .csv .vmd .motion3.json .lab .TextGrid); - for stdout")
      ->required();
  return [command, options] { return command->parsed() ? run_animate(*options) : -1; };
}

}  // namespace vocalip::cli
