// vocalip render [AUDIO] (--text "..." | --text-file F | --labels FILE) [--lang] [--fps 30] [--size 640x480]
//                [--no-strip] [--model FILE] -o preview.mp4
// A video of a face whose mouth follows the weights, with the audio, for watching a result in any player.
// The command runs in the render plugin (src/cli/plugins/render.cpp), which brings cairo.
#include <memory>

#include "cli/plugin_commands.h"

namespace vocalip::cli {

Run add_render_command(CLI::App& app) {
  auto options = std::make_shared<RenderOptions>();
  CLI::App* command =
      app.add_subcommand("render", "Preview video (.mp4): a face whose mouth follows the animation, with the audio");
  add_utterance_options(*command, options->input, true);
  command->add_option("--fps", options->fps, "Video frame rate (1 to 240)")->capture_default_str();
  command->add_option("--size", options->size, "Video size WIDTHxHEIGHT, even numbers")->capture_default_str();
  command->add_flag("--no-strip", options->no_strip, "Only the face: no phone timeline and weight curves under it");
  command->add_option("--model", options->model, "Unit model file (default: the built-in model trained on GRID)");
  command->add_option("-o,--output", options->output, "Output video (.mp4: H.264 and AAC)")->required();
  return [command, options] { return command->parsed() ? run_plugin("render", options.get()) : -1; };
}

}  // namespace vocalip::cli
