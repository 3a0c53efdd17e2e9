#include "labels/labels.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "core/error.h"
#include "labels/label_formats.h"

namespace vocalip {
namespace {

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

std::string lower_case_extension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return extension;
}

// Error messages of the parsers start with "line N" or a phrase; either reads well after the path.
Error with_path(const std::filesystem::path& path, const Error& error) {
  std::string message = error.what();
  bool names_a_place = message.starts_with("line ") || message.starts_with("phonemes[");
  return Error(quoted(path) + (names_a_place ? " " : ": ") + message);
}

std::string file_contents(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw Error("label file not found: " + quoted(path) + "; check the path");
  if (std::filesystem::is_directory(path, error)) throw Error("label path is a folder, not a file: " + quoted(path));
  std::ifstream in(path, std::ios::binary);
  std::stringstream contents;
  contents << in.rdbuf();
  if (!in) throw Error("cannot read label file " + quoted(path) + ": " + std::strerror(errno));
  return contents.str();
}

class TemporaryFile {
 public:
  // Creates a new file beside target, named after it, with the permissions a new file normally gets.
  explicit TemporaryFile(const std::filesystem::path& target) {
    std::random_device random;
    std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : ".";
    for (int attempt = 0; attempt < 100 && descriptor_ < 0; ++attempt) {
      std::string hidden_name = ".";  // appended piecewise: GCC 12 warns falsely on "." + std::string
      hidden_name += target.filename().string();
      hidden_name += ".tmp-" + std::to_string(random());
      path_ = folder / hidden_name;
      descriptor_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (descriptor_ < 0 && errno != EEXIST)
        throw Error("cannot write to folder " + quoted(folder) + " (" + std::strerror(errno) +
                    "); choose a writable folder for the output");
    }
    if (descriptor_ < 0) throw Error("cannot create a temporary file in " + quoted(folder));
  }

  ~TemporaryFile() {
    if (descriptor_ >= 0) ::close(descriptor_);
    if (!path_.empty()) ::unlink(path_.c_str());
  }

  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  void write(std::string_view contents) {
    while (!contents.empty()) {
      ssize_t written = ::write(descriptor_, contents.data(), contents.size());
      if (written < 0 && errno == EINTR) continue;
      if (written < 0) fail("write");
      contents.remove_prefix(size_t(written));
    }
  }

  // Flushes to disk and renames over target, so that readers see the old file or the whole new one.
  void replace(const std::filesystem::path& target) {
    if (::fsync(descriptor_) != 0) fail("write");
    int closed = ::close(descriptor_);
    descriptor_ = -1;
    if (closed != 0) fail("write");
    if (::rename(path_.c_str(), target.c_str()) != 0)
      throw Error("cannot write " + quoted(target) + " (" + std::strerror(errno) + ")");
    path_.clear();  // renamed: nothing left to remove
  }

 private:
  [[noreturn]] void fail(const char* action) {
    throw Error("cannot " + std::string(action) + " " + quoted(path_) + " (" + std::strerror(errno) + ")");
  }

  std::filesystem::path path_;
  int descriptor_ = -1;
};

}  // namespace

LabelFormat label_format_for(const std::filesystem::path& path) {
  std::string extension = lower_case_extension(path);
  if (extension == ".lab") return LabelFormat::Lab;
  if (extension == ".textgrid") return LabelFormat::TextGrid;
  if (extension == ".json") return LabelFormat::Json;
  throw Error("cannot tell the label format of " + quoted(path) + " from its extension; use .lab, .TextGrid or .json");
}

std::string format_labels(const Timeline& timeline, LabelFormat format) {
  if (timeline.segments.empty()) throw Error("the timeline is empty: there are no labels to write");
  switch (format) {
    case LabelFormat::Lab: return label_detail::write_lab(timeline);
    case LabelFormat::TextGrid: return label_detail::write_textgrid(timeline);
    case LabelFormat::Json: return label_detail::write_json_timeline(timeline);
  }
  throw Error("internal: unknown label format");
}

Timeline parse_labels(std::string_view text, LabelFormat format) {
  switch (format) {
    case LabelFormat::Lab: return label_detail::timeline_from_intervals(label_detail::read_lab(text), std::nullopt);
    case LabelFormat::TextGrid: return label_detail::read_textgrid(text);
    case LabelFormat::Json: return label_detail::read_json_timeline(text);
  }
  throw Error("internal: unknown label format");
}

Timeline read_labels(const std::filesystem::path& path) {
  LabelFormat format = label_format_for(path);
  std::string text = file_contents(path);
  try {
    return parse_labels(text, format);
  } catch (const Error& error) {
    throw with_path(path, error);
  }
}

void write_labels(const Timeline& timeline, const std::filesystem::path& path) {
  LabelFormat format = label_format_for(path);
  std::string text = format_labels(timeline, format);  // before touching the disk: a bad timeline writes nothing
  std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  std::error_code error;
  if (!std::filesystem::is_directory(folder, error))
    throw Error("output folder does not exist: " + quoted(folder) + "; create it first");
  TemporaryFile temporary(path);
  temporary.write(text);
  temporary.replace(path);
}

std::vector<LabelInterval> parse_lab_intervals(std::string_view text) {
  std::vector<LabelInterval> intervals;
  for (auto& sourced : label_detail::read_lab(text)) intervals.push_back(std::move(sourced.interval));
  return intervals;
}

std::vector<TextGridTier> parse_textgrid(std::string_view text) {
  std::vector<TextGridTier> tiers;
  for (auto& sourced : label_detail::read_textgrid_tiers(text)) tiers.push_back(std::move(sourced.tier));
  return tiers;
}

std::vector<LabelInterval> parse_textgrid_tier(std::string_view text, std::string_view tier_name) {
  std::vector<TextGridTier> tiers = parse_textgrid(text);
  std::string names;
  for (TextGridTier& tier : tiers) {
    if (tier.name == tier_name) return std::move(tier.intervals);
    names += (names.empty() ? "" : ", ") + ("'" + tier.name + "'");
  }
  throw Error("the TextGrid has no tier '" + std::string(tier_name) + "' (its tiers: " +
              (names.empty() ? "none" : names) + ")");
}

}  // namespace vocalip
