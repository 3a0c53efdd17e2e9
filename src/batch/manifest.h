#pragma once
// A batch manifest: the lines of `vocalip batch`, each one utterance to animate into one output file.
//
// Three forms:
// - CSV with a header naming some of the columns audio,text,text_file,lang,output,format (any order; output is
//   required). Fields may be empty or quoted ("a, b" and "say ""hi""", newlines inside quotes too). UTF-8.
// - JSON lines (.jsonl, .ndjson, or a file whose first character is '{'): one object a line with the same keys,
//   string values.
// - A folder: every audio file (.wav .flac .ogg) with its same-named .txt transcript; output <name>.json in
//   output_dir (default: the folder itself).
// Relative paths are relative to the manifest's folder. Each line is checked on its own: a bad line becomes an
// InvalidLine naming its line number and reason, and the others are still read. A file that cannot be read at
// all, or a CSV header with an unknown column, throws Error.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace vocalip {

struct BatchLine {
  int line_number = 0;              // the manifest line it starts on (folder form: position in name order)
  std::filesystem::path audio;      // empty: timed from the text alone
  std::string text;                 // the transcript, or empty with text_file
  std::filesystem::path text_file;  // UTF-8 transcript file, or empty with text
  std::string lang = "auto";        // en, ja or auto
  std::filesystem::path output;
  std::string format;  // export format name; empty: by the output's extension
};

struct InvalidLine {
  int line_number = 0;
  std::string audio;   // as written, to identify the line in reports
  std::string reason;  // one line
};

struct Manifest {
  std::vector<BatchLine> lines;
  std::vector<InvalidLine> invalid;
  std::filesystem::path path;  // the manifest file or folder
  size_t size() const { return lines.size() + invalid.size(); }
};

// output_dir is used by the folder form only (empty: the folder itself).
Manifest read_manifest(const std::filesystem::path& path, const std::filesystem::path& output_dir = {});

// The same from text, for tests; base_dir resolves relative paths (empty: they stay as written).
Manifest parse_csv_manifest(std::string_view text, const std::filesystem::path& base_dir);
Manifest parse_json_lines_manifest(std::string_view text, const std::filesystem::path& base_dir);

}  // namespace vocalip
