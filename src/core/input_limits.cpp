#include "core/input_limits.h"

#include <fstream>

#include "core/error.h"

namespace vocalip::limits {

std::string size_text(uint64_t bytes) {
  if (bytes >= (uint64_t(1) << 30) && bytes % (uint64_t(1) << 30) == 0) return std::to_string(bytes >> 30) + " GB";
  if (bytes >= (uint64_t(1) << 20)) return std::to_string((bytes + (uint64_t(1) << 19)) >> 20) + " MB";
  if (bytes >= 1024) return std::to_string((bytes + 512) >> 10) + " kB";
  return std::to_string(bytes) + " bytes";
}

void check_transcript_bytes(std::string_view text) {
  if (text.size() > kTranscriptBytes)
    throw Error("the transcript is longer than " + size_text(kTranscriptBytes) +
                ", the most vocalip reads; split the recording and its text into shorter lines");
}

void check_transcript_words(size_t words) {
  if (words > kTranscriptWords)
    throw Error("the transcript has " + std::to_string(words) + " words, more than the " +
                std::to_string(kTranscriptWords) + " vocalip reads; split the recording and its text into shorter lines");
}

std::string read_limited_file(const std::filesystem::path& path, size_t max_bytes, std::string_view what) {
  auto too_large = [&] {
    return Error(std::string(what) + " '" + path.string() + "' is larger than " + size_text(max_bytes) +
                 ", the most vocalip reads; check that it is the right file");
  };
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + std::string(what) + " '" + path.string() + "'; check the path");
  std::error_code error;  // a pipe has no size: then only the count below applies
  if (std::filesystem::is_regular_file(path, error) && std::filesystem::file_size(path, error) > max_bytes && !error)
    throw too_large();
  std::string contents;
  char block[65536];
  while (in.read(block, sizeof block) || in.gcount() > 0) {
    if (contents.size() + size_t(in.gcount()) > max_bytes) throw too_large();
    contents.append(block, size_t(in.gcount()));
  }
  if (in.bad()) throw Error("cannot read " + std::string(what) + " '" + path.string() + "' (read error)");
  return contents;
}

}  // namespace vocalip::limits
