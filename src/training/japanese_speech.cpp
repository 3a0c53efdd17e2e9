#include "training/japanese_speech.h"

#include <algorithm>

#include "core/error.h"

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

}  // namespace vocalip
