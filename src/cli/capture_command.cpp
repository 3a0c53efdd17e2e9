// vocalip capture VIDEO (--text "..." | --text-file F | --labels FILE) [--speaker NAME] -o TRACK.json
// Lips from every frame of a talking-face video, and the phones of its audio aligned with the text: one
// labelled lip track that `vocalip train` learns from.
// The command runs in the capture plugin (src/cli/plugins/capture.cpp), which brings ffmpeg and dlib.
#include <memory>

#include "cli/plugin_commands.h"

namespace vocalip::cli {

Run add_capture_command(CLI::App& app) {
  auto options = std::make_shared<CaptureOptions>();
  CLI::App* command = app.add_subcommand(
      "capture", "Measure the lips in a talking-face video and align its speech: a labelled lip track for training");
  add_utterance_options(*command, options->input, true);
  command->get_option("audio")->description("Video file (any format ffmpeg reads) of one face speaking")->required();
  command->add_option("--speaker", options->speaker, "Speaker name recorded in the track (training normalises per speaker)");
  command->add_option("-o,--output", options->output, "Labelled lip track (.json)")->required();
  return [command, options] { return command->parsed() ? run_plugin("capture", options.get()) : -1; };
}

}  // namespace vocalip::cli
