#pragma once
// Data files from the repository's data/ folder, compiled into the library (see cmake/embed.cmake).
#include <optional>
#include <string_view>

namespace vocalip {
// Contents of data/<name>, e.g. embedded_file("phones/en.tsv"); nullopt if no such file was embedded.
std::optional<std::string_view> embedded_file(std::string_view name);
}  // namespace vocalip
