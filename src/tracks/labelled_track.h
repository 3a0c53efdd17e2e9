#pragma once
// A labelled lip track: what `vocalip capture` writes and `vocalip train` reads. One JSON file holds a
// speaker's measured lips for one utterance and its phone timeline, so that one command turns a video of
// someone reading into training data.
//
//   {"version": 1, "format": "vocalip-lip-track", "speaker": "anna", "utterance": "take01", "source": "take01.mp4",
//    "frames": {"time": [...], "width": [...], "inner_height": [...], "outer_height": [...],
//               "face_scale": [...], "valid": [1, 1, 0, ...], "bridged": [0, 0, 0, ...]},
//    "timeline": {the JSON timeline of labels/labels.h}}
//
// Lip values are as measured (pixels for a video capture); invalid frames hold null.
#include <filesystem>
#include <string>
#include <string_view>

#include "core/timeline.h"
#include "tracks/lip_track.h"

namespace vocalip {

struct LabelledLipTrack {
  std::string speaker;
  std::string utterance;
  std::string source;  // where the lips came from (a video file name), for the record
  LipTrack lips;
  Timeline timeline;
};

std::string format_labelled_track(const LabelledLipTrack& track);
// Throws Error naming `source_name` for a file that is not a labelled lip track, another version, columns of
// different lengths, non-increasing times, or a timeline that labels/labels.h rejects.
LabelledLipTrack parse_labelled_track(std::string_view text, std::string_view source_name);

LabelledLipTrack read_labelled_track(const std::filesystem::path& path);
void write_labelled_track(const LabelledLipTrack& track, const std::filesystem::path& path);  // atomically

}  // namespace vocalip
