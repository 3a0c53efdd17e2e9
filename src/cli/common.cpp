#include <unistd.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "align/aligner.h"
#include "align/phone_posteriors.h"
#include "align/voice_only_phones.h"
#include "audio/audio.h"
#include "cli/commands.h"
#include "core/error.h"
#include "core/input_limits.h"
#include "labels/labels.h"
#include "model/default_model.h"
#include "model/model_file.h"
#include "text/english.h"
#include "text/japanese.h"
#include "timing/text_timing.h"

namespace vocalip::cli {
namespace {

// Progress is worth showing only when a run takes noticeable time.
constexpr double kProgressFromSeconds = 30;

std::string utterance_text(const UtteranceInput& input) {
  if (input.text_file.empty()) {
    if (input.text.empty())
      throw Error("no transcript and no audio: give the audio, --text \"...\" or --text-file FILE (or --labels FILE)");
    return input.text;
  }
  return limits::read_limited_file(input.text_file, limits::kTranscriptBytes, "text file");
}

Transcript read_transcript(const std::string& text, Language language) {
  if (language == Language::Japanese) return JapaneseFrontEnd().read(text);
  return EnglishFrontEnd().read(text);
}

}  // namespace

Language recognition_language(const std::string& lang) { return choose_language(lang, ""); }

Transcript transcript_of(const UtteranceInput& input) {
  const std::string text = utterance_text(input);
  return read_transcript(text, choose_language(input.lang, text));
}

ChosenModel::ChosenModel(const std::string& path) {
  if (path.empty())
    built_in_ = &default_model();
  else
    own_ = load_model(path);
}

ProgressLine::ProgressLine(std::string what, bool enabled, Style style)
    : what_(std::move(what)), enabled_(enabled && (style == Style::Json || isatty(STDERR_FILENO))), style_(style) {}

ProgressLine::ProgressLine(std::string what, const UtteranceInput& input, bool worth_showing)
    : ProgressLine(std::move(what), !input.quiet && (input.json_progress || worth_showing),
                   input.json_progress ? Style::Json : Style::Terminal) {}

ProgressLine::~ProgressLine() {
  if (enabled_ && style_ == Style::Terminal && shown_ >= 0) std::cerr << "\n";
}

void ProgressLine::operator()(double done) {
  int percent = int(done * 100);
  if (!enabled_ || percent == shown_) return;
  shown_ = percent;
  if (style_ == Style::Json)
    std::cerr << nlohmann::ordered_json{{"event", "progress"}, {"stage", what_}, {"done", percent / 100.0}}.dump() << "\n"
              << std::flush;
  else
    std::cerr << "\rvocalip: " << what_ << " " << percent << "%" << std::flush;
}

void warn(const std::string& warning, bool json, const std::string& kind) {
  if (json)
    std::cerr << nlohmann::ordered_json{{"event", kind}, {kind, warning}}.dump() << "\n" << std::flush;
  else
    std::cerr << "vocalip: " << kind << ": " << warning << "\n";
}

void add_utterance_options(CLI::App& command, UtteranceInput& input, bool with_labels) {
  command.add_option("audio", input.audio, "Audio file (WAV, FLAC, OGG; any rate). Omit to time phones from text alone");
  auto* text = command.add_option("--text", input.text, "Transcript");
  auto* text_file = command.add_option("--text-file", input.text_file, "Transcript file (UTF-8)");
  text->excludes(text_file);
  if (with_labels) {
    auto* labels = command.add_option("--labels", input.labels, "Phone labels (.lab, .TextGrid, .json) instead of alignment");
    labels->excludes(text)->excludes(text_file);
  }
  command.add_option("--lang", input.lang, kLanguageHelp)->check(CLI::IsMember({"en", "ja", "auto"}));
  command.add_flag("-q,--quiet", input.quiet, "No progress or warnings on stderr");
  command
      .add_option_function<std::string>(
          "--progress", [&input](const std::string&) { input.json_progress = true; },
          "json: progress and warnings as one JSON event a line on stderr, for programs that drive vocalip")
      ->check(CLI::IsMember({"json"}));
}

SynthesisOptions Utterance::synthesis(double fps) const {
  SynthesisOptions options;
  options.fps = fps;
  if (posteriors) options.posteriors = &*posteriors;
  return options;
}

Utterance read_utterance(const UtteranceInput& input, std::optional<Audio> audio, bool for_synthesis) {
  if (!audio && !input.audio.empty()) audio = load_audio(input.audio);
  Utterance utterance;
  if (!input.labels.empty()) {
    utterance.timeline = read_labels(input.labels);
    utterance.duration = std::max(utterance.timeline.segments.back().end, audio ? audio->duration() : 0.0);
    return utterance;
  }
  if (audio && input.text.empty() && input.text_file.empty()) {
    // No transcript: the phones are recognised from the voice, in the language of --lang (auto has no script
    // to tell it by: English).
    const Language language = recognition_language(input.lang);
    if (!input.quiet)
      warn(std::string("no transcript, so ") + (language == Language::Japanese ? "Japanese" : "English") +
               " phones are recognised from the voice alone" +
               (input.lang == "ja" || input.lang == "en" ? "" : " (--lang ja for Japanese)") +
               "; a transcript (--text, --text-file) gives better lips",
           input.json_progress, "note");
    utterance.duration = audio->duration();
    ProgressLine progress("recognising", input, audio->duration() > kProgressFromSeconds);
    VoiceOnlyPhones phones = voice_only_phones(*audio, language, for_synthesis, std::ref(progress));
    utterance.timeline = std::move(phones.timeline);
    utterance.posteriors = std::move(phones.posteriors);
    if (!input.quiet)
      for (const std::string& warning : phones.warnings) warn(warning, input.json_progress);
    return utterance;
  }
  std::string text = utterance_text(input);
  Transcript transcript = read_transcript(text, choose_language(input.lang, text));
  if (!audio) {
    utterance.timeline = timeline_from_text(text, transcript);
    utterance.duration = utterance.timeline.segments.back().end;
    return utterance;
  }
  utterance.duration = audio->duration();
  {
    ProgressLine progress("aligning", input, audio->duration() > kProgressFromSeconds);
    utterance.timeline = Aligner().align(*audio, transcript, std::ref(progress));
  }
  if (for_synthesis) utterance.posteriors = transcript_lip_posteriors(*audio, transcript.language);
  if (utterance.timeline.low_confidence && !input.quiet) {
    std::ostringstream warning;
    warning << "the audio matches the transcript poorly (confidence " << utterance.timeline.confidence
            << "); check that the text is what is spoken";
    warn(warning.str(), input.json_progress);
  }
  return utterance;
}

}  // namespace vocalip::cli
