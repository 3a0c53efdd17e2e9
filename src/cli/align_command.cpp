// vocalip align AUDIO (--text "..." | --text-file FILE) [--lang en|ja|auto] -o OUT
// and, without AUDIO, a timeline from the text alone.
#include <iostream>
#include <memory>

#include "align/aligner.h"
#include "audio/audio.h"
#include "cli/commands.h"
#include "labels/labels.h"
#include "timing/text_timing.h"

namespace vocalip::cli {
namespace {

// Progress is worth showing only when a run takes noticeable time.
constexpr double kProgressFromSeconds = 30;

struct AlignOptions {
  std::string audio;
  std::string text;
  std::string text_file;
  std::string lang = "auto";
  std::string output;
  bool quiet = false;
};

int run_align(const AlignOptions& options) {
  // Refuse a bad output name before any work is done.
  if (options.output != "-") label_format_for(options.output);
  std::string utterance = read_utterance_text(options.text, options.text_file);
  Transcript transcript = read_transcript(utterance, choose_language(options.lang, utterance));
  Timeline timeline;
  if (options.audio.empty()) {
    timeline = timeline_from_text(utterance, transcript);
  } else {
    Audio audio = load_audio(options.audio);
    Aligner aligner;
    ProgressLine progress("aligning", !options.quiet && audio.duration() > kProgressFromSeconds);
    timeline = aligner.align(audio, transcript, std::ref(progress));
  }
  if (timeline.low_confidence && !options.quiet)
    std::cerr << "vocalip: warning: the audio matches the transcript poorly (confidence " << timeline.confidence
              << "); check that the text is what is spoken\n";
  if (options.output == "-")
    std::cout << format_labels(timeline, LabelFormat::Json);
  else
    write_labels(timeline, options.output);
  return 0;
}

}  // namespace

Run add_align_command(CLI::App& app) {
  auto options = std::make_shared<AlignOptions>();
  CLI::App* command = app.add_subcommand("align", "Align the phones of a transcript to a recording (or time them from text alone)");
  command->add_option("audio", options->audio, "Audio file (WAV, FLAC, OGG; any rate). Omit to time phones from text alone");
  auto* text = command->add_option("--text", options->text, "Transcript");
  auto* text_file = command->add_option("--text-file", options->text_file, "Transcript file (UTF-8)");
  text->excludes(text_file);
  command->add_option("--lang", options->lang, "Language of the text: en, ja or auto (by script)")
      ->check(CLI::IsMember({"en", "ja", "auto"}));
  command->add_option("-o,--output", options->output, "Output: .lab, .TextGrid or .json by extension; - for JSON on stdout")
      ->required();
  command->add_flag("-q,--quiet", options->quiet, "No progress or warnings on stderr");
  return [command, options] { return command->parsed() ? run_align(*options) : -1; };
}

}  // namespace vocalip::cli
