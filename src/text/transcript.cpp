#include "text/transcript.h"

#include "core/error.h"

namespace vocalip {

namespace {
// True if the UTF-8 text holds a hiragana, katakana or CJK ideograph code point.
bool has_japanese_script(std::string_view text) {
  for (size_t i = 0; i < text.size();) {
    unsigned char c = text[i];
    size_t length = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 1;
    if (length == 3 && i + 2 < text.size()) {
      char32_t cp = ((c & 0x0F) << 12) | ((text[i + 1] & 0x3F) << 6) | (text[i + 2] & 0x3F);
      if ((cp >= 0x3040 && cp <= 0x30FF) || (cp >= 0x4E00 && cp <= 0x9FFF) || (cp >= 0x3400 && cp <= 0x4DBF) ||
          (cp >= 0xFF66 && cp <= 0xFF9F))
        return true;
    }
    i += length;
  }
  return false;
}
}  // namespace

Language choose_language(std::string_view lang_option, std::string_view text) {
  if (lang_option == "en") return Language::English;
  if (lang_option == "ja") return Language::Japanese;
  if (lang_option == "auto" || lang_option.empty()) return has_japanese_script(text) ? Language::Japanese : Language::English;
  throw Error("unknown language '" + std::string(lang_option) + "'; use --lang en, ja or auto");
}

}  // namespace vocalip
