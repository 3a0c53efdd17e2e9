// Fuzzes the unit model file reader (parse_model). Only vocalip::Error is an expected outcome.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "model/model_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    vocalip::parse_model(bytes, "fuzz.vocalip");
  } catch (const vocalip::Error&) {
  }
  return 0;
}
