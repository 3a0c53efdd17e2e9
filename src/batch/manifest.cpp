#include "batch/manifest.h"

#include <algorithm>
#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "core/error.h"
#include "core/input_limits.h"
#include "export/exporter.h"

namespace vocalip {
namespace {

constexpr std::array<const char*, 6> kColumns = {"audio", "text", "text_file", "lang", "output", "format"};
constexpr std::array<const char*, 3> kAudioExtensions = {".wav", ".flac", ".ogg"};

bool is_column(const std::string& name) { return std::find(kColumns.begin(), kColumns.end(), name) != kColumns.end(); }

bool is_blank(std::string_view text) { return text.find_first_not_of(" \t\r\n") == std::string_view::npos; }

std::filesystem::path resolved(const std::string& path, const std::filesystem::path& base_dir) {
  if (path.empty()) return {};
  std::filesystem::path p(path);
  return p.is_absolute() || base_dir.empty() ? p : base_dir / p;
}

// A line's fields by column name -> the line, or the first reason it cannot run. Only what needs no disk is
// checked here; a missing or unreadable audio file is found when the line runs.
std::optional<std::string> line_problem(const BatchLine& line, bool has_text) {
  if (line.output.empty()) return "no output: give the output file";
  // Audio without text is recognised (the phones from the voice alone).
  if (!has_text && line.text_file.empty() && line.audio.empty()) return "no audio and no text: give audio, text or text_file";
  if (has_text && !line.text_file.empty()) return "both text and text_file: give one";
  if (line.lang != "en" && line.lang != "ja" && line.lang != "auto")
    return "unknown language '" + line.lang + "'; give en, ja or auto";
  try {
    export_format_for(line.output, line.format);
  } catch (const Error& e) {
    return std::string(e.what());
  }
  return std::nullopt;
}

class ManifestBuilder {
 public:
  explicit ManifestBuilder(std::filesystem::path base_dir) : base_dir_(std::move(base_dir)) {}

  void add(int line_number, const std::map<std::string, std::string>& fields) {
    auto field = [&](const char* name) {
      auto it = fields.find(name);
      return it == fields.end() ? std::string() : it->second;
    };
    BatchLine line;
    line.line_number = line_number;
    line.audio = resolved(field("audio"), base_dir_);
    line.text = field("text");
    line.text_file = resolved(field("text_file"), base_dir_);
    if (std::string lang = field("lang"); !lang.empty()) line.lang = lang;
    line.output = resolved(field("output"), base_dir_);
    line.format = field("format");
    std::optional<std::string> problem = line_problem(line, !is_blank(line.text));
    if (!problem) {
      auto [first, inserted] = first_line_of_output_.emplace(line.output.lexically_normal().string(), line_number);
      if (!inserted)
        problem = "output '" + line.output.string() + "' is also the output of line " + std::to_string(first->second);
    }
    if (problem)
      invalid(line_number, field("audio"), *problem);
    else
      manifest_.lines.push_back(std::move(line));
  }

  void invalid(int line_number, std::string audio, std::string reason) {
    manifest_.invalid.push_back({line_number, std::move(audio), std::move(reason)});
  }

  Manifest take() { return std::move(manifest_); }

 private:
  std::filesystem::path base_dir_;
  std::map<std::string, int> first_line_of_output_;
  Manifest manifest_;
};

// RFC 4180 records: fields split on commas, "quoted" fields may hold commas, newlines and "" for a quote.
struct CsvRecord {
  int line_number = 0;
  std::vector<std::string> fields;
  bool too_long = false;  // more than limits::kManifestLineBytes: its fields are cut short, the line is invalid
};

std::string too_many_lines() {
  return "the manifest has more than " + std::to_string(limits::kManifestLines) +
         " lines, the most one batch takes; split it into several manifests";
}

std::string too_long_line() {
  return "the line is longer than " + limits::size_text(limits::kManifestLineBytes) + "; give long transcripts as text_file";
}

std::vector<CsvRecord> csv_records(std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // a BOM, as spreadsheet programs write
  std::vector<CsvRecord> records;
  CsvRecord record{1, {}, false};
  std::string field;
  bool quoted = false, field_started = false;
  int line_number = 1;
  size_t record_start = 0;
  auto end_record = [&](size_t next_start) {
    if (field_started || !record.fields.empty()) {
      if (!record.too_long) record.fields.push_back(std::move(field));
      records.push_back(std::move(record));
    }
    field.clear();
    field_started = false;
    record = {line_number, {}, false};
    record_start = next_start;
    if (records.size() > limits::kManifestLines) throw Error(too_many_lines());
  };
  for (size_t i = 0; i < text.size(); ++i) {
    if (i - record_start > limits::kManifestLineBytes && !record.too_long) {
      record.too_long = true;
      record.fields.clear();
      field.clear();
    }
    if (record.too_long) field.clear();  // only the end of the record is still to be found
    char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line_number;
        field += c;
      }
    } else if (c == '"') {
      quoted = field_started = true;
    } else if (c == ',') {
      if (!record.too_long) record.fields.push_back(std::move(field));
      field.clear();
      field_started = true;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      ++line_number;
      end_record(i + 1);
    } else {
      field += c;
      field_started = true;
    }
  }
  if (quoted) throw Error("manifest line " + std::to_string(record.line_number) + ": a quoted field is not closed");
  end_record(text.size());
  return records;
}

std::string read_whole_file(const std::filesystem::path& path) {
  return limits::read_limited_file(path, limits::kManifestBytes, "manifest");
}

Manifest read_folder(const std::filesystem::path& folder, const std::filesystem::path& output_dir) {
  std::vector<std::filesystem::path> audio_files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    std::string extension = entry.path().extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
    if (entry.is_regular_file() &&
        std::find(kAudioExtensions.begin(), kAudioExtensions.end(), extension) != kAudioExtensions.end())
      audio_files.push_back(entry.path());
    if (audio_files.size() > limits::kManifestLines)
      throw Error("the folder holds more than " + std::to_string(limits::kManifestLines) +
                  " audio files, the most one batch takes; split it into several folders");
  }
  std::sort(audio_files.begin(), audio_files.end());
  // The builder resolves relative fields against the folder: the files by their names, the outputs beside them or
  // in output_dir as given (relative to the working directory, so made absolute here).
  const std::filesystem::path outputs = output_dir.empty() ? std::filesystem::path() : std::filesystem::absolute(output_dir);
  ManifestBuilder builder(folder);
  int line_number = 0;
  for (const auto& audio : audio_files) {
    ++line_number;
    // Without its .txt, a file's phones are recognised from the voice alone.
    std::filesystem::path transcript = std::filesystem::path(audio).replace_extension(".txt");
    builder.add(line_number, {{"audio", audio.filename().string()},
                              {"text_file", std::filesystem::exists(transcript) ? transcript.filename().string() : ""},
                              {"output", (outputs / audio.stem()).string() + ".json"}});
  }
  Manifest manifest = builder.take();
  manifest.path = folder;
  return manifest;
}

}  // namespace

Manifest parse_csv_manifest(std::string_view text, const std::filesystem::path& base_dir) {
  std::vector<CsvRecord> records = csv_records(text);
  if (records.empty()) throw Error("the manifest is empty; its first line is the header, e.g. audio,text,output");
  if (records.front().too_long) throw Error("manifest header: " + too_long_line());
  const std::vector<std::string>& header = records.front().fields;
  for (const std::string& name : header)
    if (!is_column(name))
      throw Error("manifest header: unknown column '" + name + "'; columns are audio,text,text_file,lang,output,format");
  if (std::find(header.begin(), header.end(), "output") == header.end()) throw Error("manifest header has no output column");
  ManifestBuilder builder(base_dir);
  for (size_t r = 1; r < records.size(); ++r) {
    const CsvRecord& record = records[r];
    if (record.too_long) {
      builder.invalid(record.line_number, "", too_long_line());
      continue;
    }
    if (record.fields.size() != header.size()) {
      builder.invalid(record.line_number, "",
                      std::to_string(record.fields.size()) + " fields where the header has " + std::to_string(header.size()) +
                          "; quote fields that hold commas");
      continue;
    }
    std::map<std::string, std::string> fields;
    for (size_t c = 0; c < header.size(); ++c) fields[header[c]] = record.fields[c];
    builder.add(record.line_number, fields);
  }
  return builder.take();
}

Manifest parse_json_lines_manifest(std::string_view text, const std::filesystem::path& base_dir) {
  ManifestBuilder builder(base_dir);
  int line_number = 0;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    if (size_t(++line_number) > limits::kManifestLines) throw Error(too_many_lines());
    if (is_blank(line)) continue;
    if (line.size() > limits::kManifestLineBytes) {
      builder.invalid(line_number, "", too_long_line());
      continue;
    }
    nlohmann::json object = nlohmann::json::parse(line, nullptr, false);
    if (!object.is_object()) {
      builder.invalid(line_number, "", "not a JSON object");
      continue;
    }
    std::map<std::string, std::string> fields;
    std::optional<std::string> problem;
    for (const auto& [key, value] : object.items()) {
      if (!is_column(key))
        problem = "unknown key '" + key + "'; keys are audio,text,text_file,lang,output,format";
      else if (!value.is_string())
        problem = "'" + key + "' must be a string";
      else
        fields[key] = value.get<std::string>();
    }
    if (problem)
      builder.invalid(line_number, fields.count("audio") ? fields["audio"] : "", *problem);
    else
      builder.add(line_number, fields);
  }
  return builder.take();
}

Manifest read_manifest(const std::filesystem::path& path, const std::filesystem::path& output_dir) {
  if (std::filesystem::is_directory(path)) return read_folder(path, output_dir);
  std::string text = read_whole_file(path);
  std::string extension = path.extension().string();
  size_t first = text.find_first_not_of(" \t\r\n");
  bool json_lines = extension == ".jsonl" || extension == ".ndjson" ||
                    (extension != ".csv" && first != std::string::npos && text[first] == '{');
  Manifest manifest =
      json_lines ? parse_json_lines_manifest(text, path.parent_path()) : parse_csv_manifest(text, path.parent_path());
  manifest.path = path;
  return manifest;
}

}  // namespace vocalip
