#pragma once
// Decoding of video files with ffmpeg's libraries (private to capture/): every decoded picture of the video
// stream as 8-bit grayscale with its presentation time, and the audio track as samples. Both use one clock:
// seconds from the start of the file (the earliest stream start), the clock of the audio and so of its
// word or phone timings. Errors are vocalip::Error naming the path.
#include <filesystem>
#include <memory>
#include <vector>

#include "audio/audio.h"

namespace vocalip::capture_detail {

struct GrayFrame {
  double time = 0;  // seconds from the start of the file
  int width = 0;
  int height = 0;
  std::vector<unsigned char> pixels;  // row-major luma, width * height, no padding
  bool damaged = false;  // the decoder concealed missing or broken data in this picture
};

// Reads the first video stream frame by frame. Throws for a missing file, a file that is not a video
// ffmpeg can read, a file without a video stream, and beyond core/input_limits.h: a video (declared or
// decoded) longer than 4 hours or pictures more than 8192 pixels a side.
class GrayFrameReader {
 public:
  explicit GrayFrameReader(const std::filesystem::path& video);
  ~GrayFrameReader();
  GrayFrameReader(const GrayFrameReader&) = delete;
  GrayFrameReader& operator=(const GrayFrameReader&) = delete;

  // Frames the container announces (from its frame count or duration; 0 if it says nothing): for progress
  // only, never trusted as the real count.
  int expected_frames() const;
  // The next decoded frame in presentation order; false at the end. Packets the decoder rejects (damaged
  // data) are skipped: what they would have shown is simply absent, as in ffmpeg's own output.
  bool next(GrayFrame& frame);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The best audio stream of a video file as 16 kHz mono (the alignment format of audio/audio.h), on the clock
// above: silence is prepended where the audio starts after the file does. Throws for a missing or unreadable
// file, a file without an audio stream, audio that cannot be decoded, and audio (or a start) beyond 4 hours.
Audio decode_audio_track(const std::filesystem::path& video);

}  // namespace vocalip::capture_detail
