#pragma once
// Encoding frames (and the utterance's audio) into an .mp4 that any player plays: H.264 (yuv420p) and AAC,
// by the ffmpeg program, fed raw frames on a pipe. The file appears at its path complete or not at all.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>

namespace vocalip {

struct VideoSettings {
  int width = 640;   // pixels; even (H.264 in yuv420p halves both)
  int height = 480;
  double fps = 30;
  std::filesystem::path audio;  // muxed as AAC; empty: a video without sound
  std::string ffmpeg = "ffmpeg";  // the program, looked up on PATH
};

// Fills frame `frame` as BGRA bytes (width * 4 per row, top row first): cairo's ARGB32 on little-endian hosts.
using FrameSource = std::function<void(size_t frame, std::span<std::uint8_t> bgra)>;

// Writes exactly `frames` video frames at settings.fps, and the whole audio beside them (not cut to the video:
// a preview of N frames covers the audio to within one frame, see preview_frame_count). Throws Error for an
// odd or empty size, an unwritable output, a missing ffmpeg, or an encoding failure (with ffmpeg's message).
void write_video(const std::filesystem::path& output, const VideoSettings& settings, size_t frames, const FrameSource& source);

}  // namespace vocalip
