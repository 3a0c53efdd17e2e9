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

// For the derived tables (data/recognition/): a field as a finite number, else Error "<where>: 'x' is not a number";
// a number written back (%.6g); a comment as '#' lines, one per line of it (nothing for an empty one).
double tsv_number(std::string_view field, std::string_view where);
std::string tsv_number_text(double value);
std::string tsv_comment(std::string_view comment);

}  // namespace vocalip
