// Fuzzes the video path of `vocalip capture`: container and stream headers through the ffmpeg libraries, frame
// sizes, decoding, face finding and tracking on whatever pictures come out, and the audio track. Only
// vocalip::Error is an expected outcome. The input is handed to ffmpeg as a file without touching the disk (a
// memfd, /proc/self/fd/N); the landmark model is loaded once for the whole run (it takes about a second).
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "capture/face_landmarks.h"
#include "capture/media_file.h"
#include "capture/video_capture.h"
#include "core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static vocalip::capture_detail::FaceLandmarker landmarker(vocalip::kDefaultLandmarkModel, 128);
  const int fd = memfd_create("video_fuzzer", 0);
  if (fd < 0) return 0;
  for (size_t done = 0; done < size;) {
    const ssize_t n = write(fd, data + done, size - done);
    if (n <= 0) break;
    done += static_cast<size_t>(n);
  }
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  try {
    vocalip::capture_detail::GrayFrameReader reader(path);
    vocalip::capture_detail::capture_lips([&reader](vocalip::capture_detail::GrayFrame& f) { return reader.next(f); }, landmarker,
                                          path, vocalip::kDefaultMaxBridgedFrames);
  } catch (const vocalip::Error&) {
  }
  try {
    vocalip::extract_audio(path);
  } catch (const vocalip::Error&) {
  }
  close(fd);
  return 0;
}
