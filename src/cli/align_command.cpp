// vocalip align AUDIO (--text "..." | --text-file FILE) [--lang en|ja|auto] -o OUT
// and, without AUDIO, a timeline from the text alone.
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "labels/labels.h"

namespace vocalip::cli {
namespace {

struct AlignOptions {
  UtteranceInput input;
  std::string output;
};

int run_align(const AlignOptions& options) {
  // Refuse a bad output name before any work is done.
  if (options.output != "-") label_format_for(options.output);
  Timeline timeline = read_utterance(options.input, std::nullopt, false).timeline;
  if (options.output == "-")
    std::cout << format_labels(timeline, LabelFormat::Json);
  else
    write_labels(timeline, options.output);
  return 0;
}

}  // namespace

Run add_align_command(CLI::App& app) {
  auto options = std::make_shared<AlignOptions>();
  CLI::App* command =
      app.add_subcommand("align", "Align the phones of a transcript to a recording (or time them from text alone)");
  add_utterance_options(*command, options->input, false);
  command->add_option("-o,--output", options->output, "Output: .lab, .TextGrid or .json by extension; - for JSON on stdout")
      ->required();
  return [command, options] { return command->parsed() ? run_align(*options) : -1; };
}

}  // namespace vocalip::cli
