// Fuzzes the unit model file reader (parse_model). Only vocalip::Error is an expected outcome.
// Nearly every mutation breaks the file's CRC-32, and parse_model stops there; so each input is parsed as it
// is and, when it starts like a model file, once more with its payload framed anew (right size and
// checksum), which lets the mutations reach the reader of the contents.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "model/model_file.h"

namespace {

constexpr size_t kHeaderSize = 20;  // "VOCALIPM", version, payload size, CRC-32 (docs/model-format.md)

void parse(std::string_view bytes) {
  try {
    vocalip::parse_model(bytes, "fuzz.vocalip");
  } catch (const vocalip::Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  parse(bytes);
  if (size >= kHeaderSize && bytes.starts_with("VOCALIPM")) parse(vocalip::frame_model_payload(bytes.substr(kHeaderSize)));
  return 0;
}
