#pragma once
// UTF-8 <-> code points, for the text stages and label readers that look at characters rather than bytes.
#include <string>
#include <string_view>

namespace vocalip {

// Code points of UTF-8 text; a stray or truncated byte decodes as U+FFFD and decoding goes on.
std::u32string decode_utf8(std::string_view text);

// Appends the UTF-8 bytes of one code point.
void append_utf8(std::string& out, char32_t code);
std::string encode_utf8(std::u32string_view text);

}  // namespace vocalip
