#pragma once
// Lip capture from ordinary talking-face video: every decoded frame is tracked with dlib's HOG face detector
// and 68-point landmark model, and measured as the GRID lip CSVs of ../shared/data/grid are (README there,
// "How the CSVs were made"), so that a captured track and the corpus tracks are the same quantity. The audio
// track is extracted on the same clock, for alignment with the text that was read.
#include <filesystem>
#include <functional>

#include "audio/audio.h"
#include "tracks/lip_track.h"

namespace vocalip {

// Debian's libdlib-data.
inline constexpr const char* kDefaultLandmarkModel = "/usr/share/dlib/shape_predictor_68_face_landmarks.dat";

struct CaptureOptions {
  std::filesystem::path landmark_model = kDefaultLandmarkModel;
  // Side of the square resampling of the face box that the landmark model is fitted on (see the README).
  int chip_size = 512;
  // Untracked runs up to this many frames between tracked ones are interpolated (bridge_short_gaps).
  int max_bridged_frames = kDefaultMaxBridgedFrames;
};

struct CaptureProgress {
  int frames_done = 0;
  int frames_expected = 0;  // what the container announces; 0 if unknown, and may differ from the real count
};
using CaptureProgressCallback = std::function<void(const CaptureProgress&)>;

// One LipFrame per decoded video frame at its presentation time (seconds from the start of the file, the
// clock of extract_audio), in pixels of the frame (face_scale = interocular distance) as the GRID CSVs.
// Frames where the face was not found, the fit failed its sanity checks, or the decoder had to conceal damaged
// data are invalid; short runs of them are bridged, longer ones stay invalid (count them with count_frames).
// Throws Error for a missing file,
// a file that is not a readable video, a video without a video stream or without a single intact frame,
// a missing landmark model, and a video with no face in any frame.
LipTrack capture_lips(const std::filesystem::path& video, const CaptureOptions& options = {},
                      const CaptureProgressCallback& progress = {});

namespace capture_detail {
struct GrayFrame;
class FaceLandmarker;
// capture_lips on decoded frames (next_frame fills the next one, false at the end) with a landmark model already
// loaded; video names the source in messages. For callers that load the model once for many videos, as the
// fuzzers do. progress gets 0 for the frames expected.
LipTrack capture_lips(const std::function<bool(GrayFrame&)>& next_frame, FaceLandmarker& landmarker,
                      const std::filesystem::path& video, int max_bridged_frames, const CaptureProgressCallback& progress = {});
}  // namespace capture_detail

struct CaptureCounts {
  int frames = 0;     // all frames
  int measured = 0;   // valid and not bridged: the face was tracked there
  int bridged = 0;    // filled in by bridge_short_gaps
  int untracked = 0;  // invalid: no lip data there
};
CaptureCounts count_frames(const LipTrack& track);

// The video's audio as 16 kHz mono (audio/audio.h), on the clock of capture_lips. Throws Error for a missing
// or unreadable file, a video without an audio track, and audio that is empty, shorter than 0.1 s or silent.
Audio extract_audio(const std::filesystem::path& video);

}  // namespace vocalip
