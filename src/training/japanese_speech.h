#pragma once
// Real Japanese speech with its transcripts, as ../shared/data/ja-speech lays it out: each .flac with its transcript
// (.txt) beside it, in a folder per source. The Japanese recognition learns from it (the phone classes' real voices,
// the recogniser's confusions) and its benchmark measures on it.
#include <filesystem>
#include <vector>

#include "align/aligner.h"
#include "audio/audio.h"
#include "core/timeline.h"
#include "text/japanese.h"

namespace vocalip {

// Every .flac under dir (in any folder below it) that has its .txt beside it, sorted by path. Throws Error if dir is
// not a folder.
std::vector<std::filesystem::path> japanese_speech_files(const std::filesystem::path& dir);

struct JapaneseSpeech {
  Audio audio;
  Timeline aligned;  // the forced alignment of its transcript
};

// One utterance of those: its audio and its transcript force-aligned. Throws Error naming the file.
JapaneseSpeech load_japanese_speech(const std::filesystem::path& file, const JapaneseFrontEnd& front_end, Aligner& aligner);

}  // namespace vocalip
