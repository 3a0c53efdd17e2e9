// Fuzzes the batch manifest readers: CSV and JSON lines. The first byte picks the reader; the rest is the
// file. Bad lines become InvalidLine; only vocalip::Error is an expected exception.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "batch/manifest.h"
#include "core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    if (data[0] % 2 == 0)
      vocalip::parse_csv_manifest(text, "/base");
    else
      vocalip::parse_json_lines_manifest(text, "/base");
  } catch (const vocalip::Error&) {
  }
  return 0;
}
