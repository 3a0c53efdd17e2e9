// Fuzzes the Japanese front end (MeCab with the Open JTalk dictionary, kana to phonemes) on arbitrary text.
// The front end is loaded once. Only vocalip::Error ("no readable word") is an expected outcome.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "text/japanese.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const vocalip::JapaneseFrontEnd front_end;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    std::vector<std::string> notes;
    front_end.read(text, &notes);
  } catch (const vocalip::Error&) {
  }
  return 0;
}
