#pragma once
// Tab-separated data tables: '#' starts a comment line, blank lines are skipped.
#include <string>
#include <string_view>
#include <vector>

namespace vocalip {

struct TsvRow {
  int line = 0;  // 1-based line number in the source, for error messages
  std::vector<std::string> fields;
};

std::vector<TsvRow> parse_tsv(std::string_view text);

// Splits on runs of ASCII whitespace.
std::vector<std::string> split_words(std::string_view text);

}  // namespace vocalip
