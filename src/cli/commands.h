#pragma once
// The vocalip commands. Each registers its options on the CLI11 app and returns the function that runs it.
// main.cpp turns every vocalip::Error into one line on stderr and a non-zero exit code.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

#include "core/timeline.h"
#include "text/transcript.h"

namespace vocalip::cli {

using Run = std::function<int()>;

Run add_align_command(CLI::App& app);
Run add_model_command(CLI::App& app);

// Shared by the commands.

// The transcript from --text or --text-file (exactly one of them), read in the language --lang picks.
std::string read_utterance_text(const std::string& text, const std::string& text_file);
Transcript read_transcript(const std::string& text, Language language);

// A progress line on stderr ("vocalip: aligning 42%") for long inputs, unless quiet.
class ProgressLine {
 public:
  ProgressLine(std::string what, bool enabled) : what_(std::move(what)), enabled_(enabled) {}
  ~ProgressLine();
  void operator()(double done);

 private:
  std::string what_;
  bool enabled_;
  int shown_ = -1;
};

}  // namespace vocalip::cli
