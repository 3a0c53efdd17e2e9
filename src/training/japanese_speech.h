#pragma once
// Real Japanese speech with its transcripts, as ../shared/data/ja-speech lays it out: each .flac with its transcript
// (.txt) beside it, in a folder per source. The Japanese recognition learns from it (the phone classes' real voices,
// the recogniser's confusions) and its benchmark measures on it.
#include <filesystem>
#include <vector>

namespace vocalip {

// Every .flac under dir (in any folder below it) that has its .txt beside it, sorted by path. Throws Error if dir is
// not a folder.
std::vector<std::filesystem::path> japanese_speech_files(const std::filesystem::path& dir);

}  // namespace vocalip
