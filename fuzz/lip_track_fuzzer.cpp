// Fuzzes the lip track readers: GRID, plain and OpenFace CSV, and the labelled lip track JSON. The first byte
// picks the reader; the rest is the file. Only vocalip::Error is an expected outcome.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "tracks/labelled_track.h"
#include "tracks/lip_track.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 4) {
      case 0: vocalip::parse_grid_lip_csv(text, "fuzz.csv"); break;
      case 1: vocalip::parse_plain_lip_csv(text, "fuzz.csv"); break;
      case 2: vocalip::parse_openface_csv(text, "fuzz.csv"); break;
      default: vocalip::parse_labelled_track(text, "fuzz.json"); break;
    }
  } catch (const vocalip::Error&) {
  }
  return 0;
}
