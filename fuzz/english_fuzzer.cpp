// Fuzzes the English front end (normalisation, dictionary, espeak-ng fallback) on arbitrary text. The front
// end is loaded once. Only vocalip::Error ("no speakable word") is an expected outcome.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "text/english.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const vocalip::EnglishFrontEnd front_end;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    front_end.read(text);
  } catch (const vocalip::Error&) {
  }
  return 0;
}
