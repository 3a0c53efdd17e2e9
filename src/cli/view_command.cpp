// vocalip view [AUDIO] (--text "..." | --text-file F | --labels FILE | --animation result.json|.vrma) [--lang]
//              [--fps 30] [--model FILE] [--model-vrm head.vrm] [--port 0] [--open | --no-open]
// Serves the web viewer (web/, built by Vite) with one result on 127.0.0.1, so that a user watches and hears
// it in a browser: the face (built-in or a VRM), the audio, and the weight curves with the phones. Prints the
// page's URL as one line on stdout and serves until Ctrl-C or SIGTERM.
// The command runs in the view plugin (src/cli/plugins/view.cpp), which brings cpp-httplib and OpenSSL.
#include <memory>

#include "cli/plugin_commands.h"

namespace vocalip::cli {

Run add_view_command(CLI::App& app) {
  auto options = std::make_shared<ViewOptions>();
  CLI::App* command =
      app.add_subcommand("view", "Watch a result in the browser: serves the web viewer with the face, audio and weight curves");
  add_utterance_options(*command, options->input, true);
  auto* animation = command->add_option("--animation", options->animation,
                                        "Show this result (.json of vocalip animate, or .vrma) instead of animating");
  for (const char* name : {"--text", "--text-file", "--labels"}) animation->excludes(command->get_option(name));
  command->add_option("--fps", options->fps, "Frame rate of the animation (1 to 240)")->capture_default_str();
  command->add_option("--model", options->model, "Unit model file (default: the built-in model trained on GRID)");
  command->add_option("--model-vrm", options->model_vrm, "VRM model to show instead of the built-in head (.vrm)");
  command->add_option("--port", options->port, "Port on 127.0.0.1 (0: a free one)")->capture_default_str();
  command->add_flag("--open,!--no-open", options->open, "Open the page in the desktop's browser (default: yes)");
  return [command, options] { return command->parsed() ? run_plugin("view", options.get()) : -1; };
}

}  // namespace vocalip::cli
