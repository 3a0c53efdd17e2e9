// Fuzzes the audio reader (load_audio: libsndfile's decoders, downmix, resampling, the size limits) on
// arbitrary file contents. The bytes go into an in-memory file (memfd) read through its /proc path, so the
// real entry point runs without touching the disk. Only vocalip::Error is an expected outcome.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "audio/audio.h"
#include "core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const int fd = memfd_create("audio_fuzzer", 0);
  static const std::string path = "/proc/self/fd/" + std::to_string(fd);
  if (fd < 0 || ftruncate(fd, 0) != 0) std::abort();
  for (size_t written = 0; written < size;) {
    const ssize_t n = pwrite(fd, data + written, size - written, off_t(written));
    if (n <= 0) std::abort();
    written += size_t(n);
  }
  try {
    vocalip::load_audio(path);
  } catch (const vocalip::Error&) {
  }
  return 0;
}
