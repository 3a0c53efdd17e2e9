// Fuzzes the unit model file reader (parse_model). Only vocalip::Error is an expected outcome.
// Nearly every mutation breaks the file's CRC-32, and parse_model stops there; so each input is parsed as it
// is and, when it starts like a model file, once more with its payload size and checksum made right, which
// lets the mutations reach the reader of the contents.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"
#include "model/model_file.h"

namespace {

constexpr size_t kHeaderSize = 20;  // "VOCALIPM", version, payload size, CRC-32 (docs/model-format.md)

uint32_t crc32(std::string_view bytes) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char b : bytes) crc = table[(crc ^ b) & 0xFF] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

void put_le32(std::string& bytes, size_t at, uint32_t v) {
  for (size_t i = 0; i < 4; ++i) bytes[at + i] = static_cast<char>((v >> (8 * i)) & 0xFF);
}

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
  if (size >= kHeaderSize && bytes.starts_with("VOCALIPM")) {
    std::string repaired(bytes);
    put_le32(repaired, 12, static_cast<uint32_t>(size - kHeaderSize));
    put_le32(repaired, 16, crc32(std::string_view(repaired).substr(kHeaderSize)));
    parse(repaired);
  }
  return 0;
}
