#pragma once
// The model file: a small binary format with a version and a CRC-32, specified in docs/model-format.md.
// The same model always gives the same bytes (no unordered iteration, floats stored as IEEE binary32).
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "model/unit_model.h"

namespace vocalip {

inline constexpr uint32_t kModelFormatVersion = 1;

std::string serialize_model(const UnitModel& model);
// The file around a payload: header (magic, this format version, payload size, CRC-32), then the payload.
// serialize_model's framing; also what lets the model fuzzer reach the reader of the contents.
std::string frame_model_payload(std::string_view payload);
// Throws Error naming `source_name` for a file that is not a vocalip model, has another format version, is
// truncated, fails its checksum, or holds inconsistent contents.
UnitModel parse_model(std::string_view bytes, std::string_view source_name);

// Writes atomically (a temporary file beside the target, renamed into place). Throws Error.
void save_model(const UnitModel& model, const std::filesystem::path& path);
UnitModel load_model(const std::filesystem::path& path);

}  // namespace vocalip
