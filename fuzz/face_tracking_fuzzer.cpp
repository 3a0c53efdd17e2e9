// Fuzzes capture's face tracking on a real face that comes and goes: the first kFrames frames of one GRID video (read from
// ../shared/data at start, or $VOCALIP_SHARED_DATA; never copied into the project), each changed as the input's
// bytes say: kept, the face blacked out, shifted sideways, flipped upside down, turned to noise or cut to another
// size. Only vocalip::Error is an expected outcome; the track must have one frame per picture, in time order.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "capture/face_landmarks.h"
#include "capture/media_file.h"
#include "capture/video_capture.h"
#include "core/error.h"

namespace {

using vocalip::capture_detail::GrayFrame;

// A third of a second of the video: instrumented, a search of a whole picture for a face takes about a second (in a
// Release build some 20 ms), and scripts/fuzz.sh gives this fuzzer 60 s an input.
constexpr size_t kFrames = 8;

std::vector<GrayFrame> grid_frames() {
  const char* shared = std::getenv("VOCALIP_SHARED_DATA");
  const std::filesystem::path data = shared ? shared : VOCALIP_SHARED_DATA_DEFAULT;
  vocalip::capture_detail::GrayFrameReader reader(data / "grid/s1/video/bbaf3s.mpg");
  std::vector<GrayFrame> frames;
  for (GrayFrame f; frames.size() < kFrames && reader.next(f);) frames.push_back(f);
  return frames;
}

// Frame k as the input's byte for it says.
GrayFrame changed(const GrayFrame& original, uint8_t op) {
  GrayFrame f = original;
  const int w = f.width, h = f.height;
  switch (op % 6) {
    case 0:
      break;
    case 1:  // the face (the middle of the picture) gone
      for (int y = h / 4; y < 3 * h / 4; ++y)
        for (int x = w / 4; x < 3 * w / 4; ++x) f.pixels[static_cast<size_t>(y * w + x)] = 0;
      break;
    case 2: {  // shifted sideways by up to a quarter of the width
      const int shift = (op / 6) % (w / 4 + 1);
      for (int y = 0; y < h; ++y)
        for (int x = w - 1; x >= 0; --x)
          f.pixels[static_cast<size_t>(y * w + x)] = x >= shift ? original.pixels[static_cast<size_t>(y * w + x - shift)] : 0;
      break;
    }
    case 3:  // upside down
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          f.pixels[static_cast<size_t>(y * w + x)] = original.pixels[static_cast<size_t>((h - 1 - y) * w + x)];
      break;
    case 4:  // noise
      for (size_t i = 0; i < f.pixels.size(); ++i) f.pixels[i] = static_cast<unsigned char>((i * 2654435761u + op) >> 13);
      break;
    default: {  // another size: the top-left crop
      const int cw = std::max(1, w * (1 + op % 4) / 5), ch = std::max(1, h * (1 + op / 4 % 4) / 5);
      f.pixels.clear();
      for (int y = 0; y < ch; ++y)
        for (int x = 0; x < cw; ++x) f.pixels.push_back(original.pixels[static_cast<size_t>(y * w + x)]);
      f.width = cw, f.height = ch;
      break;
    }
  }
  f.damaged = op >= 250;
  return f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::vector<GrayFrame> frames = grid_frames();
  static vocalip::capture_detail::FaceLandmarker landmarker(vocalip::kDefaultLandmarkModel, 128);
  if (size == 0) return 0;
  size_t k = 0;
  const auto next = [&](GrayFrame& frame) {
    if (k == frames.size()) return false;
    frame = changed(frames[k], data[k % size]);
    ++k;
    return true;
  };
  try {
    const vocalip::LipTrack track =
        vocalip::capture_detail::capture_lips(next, landmarker, "fuzz.mpg", vocalip::kDefaultMaxBridgedFrames);
    if (track.frames.size() != frames.size()) std::abort();
    for (size_t i = 1; i < track.frames.size(); ++i)
      if (!(track.frames[i].time > track.frames[i - 1].time)) std::abort();
  } catch (const vocalip::Error&) {
  }
  return 0;
}
