#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/commands.h"
#include "core/error.h"
#include "text/english.h"
#include "text/japanese.h"

namespace vocalip::cli {

std::string read_utterance_text(const std::string& text, const std::string& text_file) {
  if (text_file.empty()) {
    if (text.empty()) throw Error("no transcript: give --text \"...\" or --text-file FILE");
    return text;
  }
  std::ifstream in(text_file, std::ios::binary);
  if (!in) throw Error("cannot read text file '" + text_file + "'; check the path");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

Transcript read_transcript(const std::string& text, Language language) {
  if (language == Language::Japanese) return JapaneseFrontEnd().read(text);
  return EnglishFrontEnd().read(text);
}

void ProgressLine::operator()(double done) {
  int percent = int(done * 100);
  if (!enabled_ || percent == shown_) return;
  shown_ = percent;
  std::cerr << "\rvocalip: " << what_ << " " << percent << "%" << std::flush;
}

ProgressLine::~ProgressLine() {
  if (enabled_ && shown_ >= 0) std::cerr << "\n";
}

}  // namespace vocalip::cli
