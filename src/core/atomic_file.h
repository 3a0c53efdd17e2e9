#pragma once
// Writing output files so that no reader ever sees a half-written one (DESIGN.md: "never leaves a
// half-written output file").
#include <filesystem>
#include <string_view>

namespace vocalip {

// Writes contents to a temporary file beside path, flushes it to disk and renames it over path. On any
// failure the temporary file is removed, an existing file at path is left untouched, and Error says why
// (missing or unwritable folder, disk full).
void write_file_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace vocalip
