#pragma once
// The vocalip commands. Each registers its options on the CLI11 app and returns the function that runs it
// (which returns -1 when its command was not the one given). main.cpp turns every vocalip::Error into one
// line on stderr and a non-zero exit code.
#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>

#include "audio/audio.h"
#include "core/frame_posteriors.h"
#include "core/timeline.h"
#include "model/unit_model.h"
#include "synth/synthesize.h"
#include "text/transcript.h"

namespace vocalip::cli {

using Run = std::function<int()>;

Run add_align_command(CLI::App& app);
Run add_animate_command(CLI::App& app);
Run add_batch_command(CLI::App& app);
Run add_capture_command(CLI::App& app);
Run add_train_command(CLI::App& app);
Run add_model_command(CLI::App& app);
Run add_render_command(CLI::App& app);
Run add_stream_command(CLI::App& app);
Run add_view_command(CLI::App& app);

// What an utterance is given as: audio with its text, text alone, or labels (with or without audio).
struct UtteranceInput {
  std::string audio;
  std::string text;
  std::string text_file;
  std::string labels;
  std::string lang = "auto";
  bool quiet = false;
  bool json_progress = false;  // --progress json
};

// Registers AUDIO, --text, --text-file, --lang, -q and --progress on a command; with_labels adds --labels.
void add_utterance_options(CLI::App& command, UtteranceInput& input, bool with_labels);

struct Utterance {
  Timeline timeline;
  double duration = 0;  // seconds: the audio's length, else the timeline's end
  // English audio (recognised, or aligned when for_synthesis): the phone posteriors that synthesis regresses lips from.
  std::optional<FramePosteriors> posteriors;
  // The synthesis options of the utterance: posteriors, if any, and fps.
  SynthesisOptions synthesis(double fps) const;
};

// The phone timeline of the utterance: read from --labels, aligned to the audio, or timed from the text alone.
// Shows progress on stderr for long audio and warns when the audio matches the text poorly (unless quiet).
// audio: the utterance's audio when it does not come from the file input.audio (a video's sound track).
// for_synthesis: English audio gets its phone posteriors (synthesis regresses lips from them: all of the lips without a
// transcript, a share with one), and recognised English is the phones of a loop over them, which synthesis regresses
// the lips from (align/phone_loop.h); otherwise PocketSphinx's phone decoding (align/phone_recognition.h).
Utterance read_utterance(const UtteranceInput& input, std::optional<Audio> audio = std::nullopt, bool for_synthesis = true);

// --lang's help: what it means with a transcript and without one.
inline constexpr const char* kLanguageHelp =
    "Language: en, ja or auto (by the text's script: Japanese if it has kana or kanji). Without a transcript, the "
    "phones recognised: ja Japanese; en and auto English";

// The language whose phones are recognised without a transcript: --lang's, auto (no script to tell) English.
Language recognition_language(const std::string& lang);

// The transcript of --text or --text-file in the language of --lang, read by its front end.
Transcript transcript_of(const UtteranceInput& input);

// The unit model of --model PATH, or the built-in one when PATH is empty.
class ChosenModel {
 public:
  explicit ChosenModel(const std::string& path);
  const UnitModel& get() const { return own_ ? *own_ : *built_in_; }

 private:
  std::optional<UnitModel> own_;
  const UnitModel* built_in_ = nullptr;
};

// "vocalip: aligning 42%" on one line of stderr, redrawn as it goes; a newline when done. Only on a terminal:
// redrawn lines in a log file are noise. As JSON (--progress json), for programs that drive vocalip (the Blender
// add-on): {"event":"progress","stage":"aligning","done":0.42} a line on stderr at each percent, on any stderr.
class ProgressLine {
 public:
  enum class Style { Terminal, Json };
  ProgressLine(std::string what, bool enabled, Style style = Style::Terminal);
  // As an utterance command's options ask: none with -q, JSON with --progress json, else on a terminal when the
  // run is long enough to be worth_showing.
  ProgressLine(std::string what, const UtteranceInput& input, bool worth_showing);
  ~ProgressLine();
  void operator()(double done);

 private:
  std::string what_;
  bool enabled_;
  Style style_;
  int shown_ = -1;
};

// A warning on stderr: "vocalip: warning: ..." or, with json, {"event":"warning","warning":"..."}; kind "note"
// for a remark that is no warning.
void warn(const std::string& warning, bool json, const std::string& kind = "warning");

}  // namespace vocalip::cli
