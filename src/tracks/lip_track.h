#pragma once
// A measured lip track: per video frame, the mouth measurements that training and evaluation use, whatever
// tracker made them. Importers read the GRID lip CSVs of ../shared/data/grid, a plain (time, width, height)
// CSV, and OpenFace 2.0 landmark CSVs. Importers report the data as measured (failed frames stay invalid);
// bridge_short_gaps() is the one place where missing frames are filled in.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace vocalip {

struct LipFrame {
  double time = 0;          // seconds
  double width = 0;         // mouth width, outer corners p48-p54
  double inner_height = 0;  // inner lip opening, p62-p66 (the height the model learns)
  double outer_height = 0;  // outer lip height, p51-p57 (0 where the source does not measure it)
  double face_scale = 1;    // interocular distance in the same unit as the lips (1 for pre-normalised data)
  bool valid = false;       // false: tracking failed, the values mean nothing
  bool bridged = false;     // valid only because bridge_short_gaps() interpolated it
};

struct LipTrack {
  std::vector<LipFrame> frames;  // strictly increasing time
};

enum class LipTrackFormat { Grid, Plain, OpenFace };

// Each parser throws Error with a one-line message (source name and line number) for malformed rows,
// missing columns, non-increasing times, or a track without a single valid frame.
// `source_name` names the input in those messages.

// GRID lips CSV: frame,time_s,mouth_width,inner_height,outer_height,interocular,face_ok (pixels).
LipTrack parse_grid_lip_csv(std::string_view text, std::string_view source_name);
// Plain CSV: time,width,height per row (seconds; any consistent unit for the lips, already normalised),
// optional header line; "nan" or an empty field marks a frame without measurement.
LipTrack parse_plain_lip_csv(std::string_view text, std::string_view source_name);
// OpenFace 2.0 FeatureExtraction/FaceLandmarkVidMulti CSV: timestamp, success, confidence, x_0..x_67,
// y_0..y_67 (pixels). Multi-face files keep face_id 0. A frame is valid if success is 1 and confidence is at
// least min_confidence.
LipTrack parse_openface_csv(std::string_view text, std::string_view source_name, double min_confidence = 0.8);

// Recognises the format from the header line (GRID and OpenFace have distinctive columns; anything else
// is read as plain).
LipTrackFormat detect_lip_track_format(std::string_view text);

// Reads a file in any of the formats above and bridges short gaps (bridge_short_gaps, default length).
LipTrack read_lip_track(const std::filesystem::path& path);

// Fills runs of at most max_gap_frames invalid frames that have valid frames on both sides by linear
// interpolation in time (marked bridged). Longer runs, and runs at the start or end, stay invalid: a
// tracker that lost the face for a tenth of a second or more says nothing about the lips in between.
inline constexpr int kDefaultMaxBridgedFrames = 3;
LipTrack bridge_short_gaps(LipTrack track, int max_gap_frames = kDefaultMaxBridgedFrames);

}  // namespace vocalip
