#pragma once
// Label files of a phone timeline: HTK/Julius .lab (start end phone, seconds or 100 ns units as VOICEVOX and
// CeVIO write them), Praat TextGrid (phones tier, plus words tier on write), and a JSON timeline.
#include <filesystem>
#include <string>
#include <string_view>

#include "core/timeline.h"

namespace vocalip {

enum class LabelFormat { Lab, TextGrid, Json };

// By extension: .lab, .TextGrid (any case), .json. Throws Error naming the supported extensions.
LabelFormat label_format_for(const std::filesystem::path& path);

std::string format_labels(const Timeline& timeline, LabelFormat format);
// Parses labels; the language is taken from the JSON "language" field, or guessed from the phones.
// Throws Error with the line for malformed input, unsorted or overlapping segments, unknown phones.
Timeline parse_labels(std::string_view text, LabelFormat format);

Timeline read_labels(const std::filesystem::path& path);
// Writes atomically: a temporary file next to the target, renamed into place.
void write_labels(const Timeline& timeline, const std::filesystem::path& path);

}  // namespace vocalip
