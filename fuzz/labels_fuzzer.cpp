// Fuzzes the label readers: parse_labels as Lab, TextGrid and JSON timeline, and parse_textgrid. The first
// byte picks the reader; the rest is the file. Only vocalip::Error is an expected outcome.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "labels/labels.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    switch (data[0] % 4) {
      case 0: vocalip::parse_labels(text, vocalip::LabelFormat::Lab); break;
      case 1: vocalip::parse_labels(text, vocalip::LabelFormat::TextGrid); break;
      case 2: vocalip::parse_labels(text, vocalip::LabelFormat::Json); break;
      default: vocalip::parse_textgrid(text); break;
    }
  } catch (const vocalip::Error&) {
  }
  return 0;
}
