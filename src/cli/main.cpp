// vocalip command line: a thin front end over the library. Every error becomes one line on stderr and a
// non-zero exit code; outputs are written atomically or not at all.
#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>
#include <sstream>

#include "align/aligner.h"
#include "audio/audio.h"
#include "core/error.h"
#include "labels/labels.h"
#include "text/english.h"
#include "text/japanese.h"
#include "timing/text_timing.h"

namespace vocalip {
namespace {

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read text file '" + path + "'; check the path");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

Transcript read_transcript(const std::string& text, Language language) {
  if (language == Language::Japanese) return JapaneseFrontEnd().read(text);
  return EnglishFrontEnd().read(text);
}

struct AlignCommand {
  std::string audio;
  std::string text;
  std::string text_file;
  std::string lang = "auto";
  std::string output;
  bool quiet = false;

  int run() const {
    // Refuse a bad output name before any work is done.
    if (output != "-") label_format_for(output);
    std::string utterance = text_file.empty() ? text : read_text_file(text_file);
    Language language = choose_language(lang, utterance);
    Transcript transcript = read_transcript(utterance, language);
    Timeline timeline;
    if (audio.empty()) {
      timeline = timeline_from_text(utterance, transcript);
    } else {
      Audio samples = load_audio(audio);
      Aligner aligner;
      bool show_progress = !quiet && samples.duration() > 30;
      timeline = aligner.align(samples, transcript, [&](double done) {
        if (show_progress) std::cerr << "\rvocalip: aligning " << int(done * 100) << "%" << std::flush;
      });
      if (show_progress) std::cerr << "\n";
      if (timeline.low_confidence && !quiet)
        std::cerr << "vocalip: warning: the audio matches the transcript poorly (mean score " << timeline.confidence
                  << " per frame); check that the text is what is spoken\n";
    }
    if (output == "-") {
      std::cout << format_labels(timeline, LabelFormat::Json);
    } else {
      write_labels(timeline, output);
    }
    return 0;
  }
};

}  // namespace
}  // namespace vocalip

int main(int argc, char** argv) {
  using namespace vocalip;
  CLI::App app{"vocalip: lip-sync animation from voice and text"};
  app.set_version_flag("--version", "vocalip 0.1.0");
  app.require_subcommand(1);

  AlignCommand align;
  CLI::App* align_cmd = app.add_subcommand("align", "Align the phones of a transcript to a recording (or time them from text alone)");
  align_cmd->add_option("audio", align.audio, "Audio file (WAV, FLAC, OGG; any rate). Omit to time phones from text alone");
  auto* text_opt = align_cmd->add_option("--text", align.text, "Transcript");
  auto* file_opt = align_cmd->add_option("--text-file", align.text_file, "Transcript file (UTF-8)");
  text_opt->excludes(file_opt);
  align_cmd->add_option("--lang", align.lang, "Language of the text: en, ja or auto (by script)")
      ->check(CLI::IsMember({"en", "ja", "auto"}));
  align_cmd->add_option("-o,--output", align.output, "Output: .lab, .TextGrid or .json by extension; - for JSON on stdout")
      ->required();
  align_cmd->add_flag("-q,--quiet", align.quiet, "No progress or warnings on stderr");

  try {
    app.parse(argc, argv);
    if (align_cmd->parsed()) {
      if (align.text.empty() && align.text_file.empty()) throw Error("no transcript: give --text \"...\" or --text-file FILE");
      return align.run();
    }
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const Error& e) {
    std::cerr << "vocalip: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "vocalip: internal error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
