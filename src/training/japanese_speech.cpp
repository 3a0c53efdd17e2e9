#include "training/japanese_speech.h"

#include <algorithm>

#include "core/error.h"
#include "core/input_limits.h"

namespace vocalip {

std::vector<std::filesystem::path> japanese_speech_files(const std::filesystem::path& dir) {
  if (!std::filesystem::is_directory(dir)) throw Error(dir.string() + ": not a folder of Japanese speech");
  std::vector<std::filesystem::path> out;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir))
    if (entry.path().extension() == ".flac" &&
        std::filesystem::exists(std::filesystem::path(entry.path()).replace_extension(".txt")))
      out.push_back(entry.path());
  std::sort(out.begin(), out.end());
  return out;
}

JapaneseSpeech load_japanese_speech(const std::filesystem::path& file, const JapaneseFrontEnd& front_end, Aligner& aligner) {
  try {
    JapaneseSpeech out{load_audio(file), {}};
    const std::string text =
        limits::read_limited_file(std::filesystem::path(file).replace_extension(".txt"), limits::kTranscriptBytes, "text file");
    out.aligned = aligner.align(out.audio, front_end.read(text));
    return out;
  } catch (const Error& e) {
    throw Error(file.string() + ": " + e.what());
  }
}

}  // namespace vocalip
