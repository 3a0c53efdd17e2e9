// The JSON timeline (format in labels.h, at format_labels).
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "labels/label_formats.h"
#include "phones/phone_set.h"

namespace vocalip::label_detail {
namespace {

constexpr int kJsonVersion = 1;
// How far the stated duration may fall short of the last phone's end before the file contradicts itself.
constexpr double kDurationTolerance = 0.001;

using Json = nlohmann::ordered_json;

const char* language_code(Language language) { return language == Language::English ? "en" : "ja"; }

Language language_from_code(const Json& code) {
  if (code == "en") return Language::English;
  if (code == "ja") return Language::Japanese;
  throw Error("JSON timeline: \"language\" must be \"en\" or \"ja\", found " + code.dump());
}

// nlohmann's messages start with "[json.exception.parse_error.101] "; the rest says where and what.
std::string without_exception_tag(const std::string& message) {
  size_t tag_end = message.find("] ");
  return tag_end == std::string::npos ? message : message.substr(tag_end + 2);
}

Json parse_json(std::string_view text) {
  try {
    return Json::parse(text);
  } catch (const Json::exception& error) {  // parse_error, and out_of_range for a number beyond a double
    throw Error("not a valid JSON timeline: " + without_exception_tag(error.what()));
  }
}

void check_version(const Json& document) {
  if (!document.contains("version"))
    throw Error("JSON timeline has no \"version\"; expected \"version\": " + std::to_string(kJsonVersion));
  const Json& version = document["version"];
  if (version != kJsonVersion)
    throw Error("JSON timeline version " + version.dump() + " is not supported; this vocalip reads version " +
                std::to_string(kJsonVersion));
}

// The member as a number, or Error naming where and what is wrong.
double number_field(const Json& object, const char* key, const std::string& where) {
  if (!object.contains(key) || !object[key].is_number())
    throw Error(where + ": \"" + key + "\" must be a number of seconds");
  return object[key].get<double>();
}

std::string text_field(const Json& object, const char* key, const std::string& where, bool required) {
  if (!object.contains(key)) {
    if (required) throw Error(where + ": \"" + key + "\" is missing");
    return "";
  }
  if (!object[key].is_string()) throw Error(where + ": \"" + key + "\" must be a string");
  return object[key].get<std::string>();
}

std::vector<SourcedInterval> phoneme_intervals(const Json& document) {
  if (!document.contains("phonemes") || !document["phonemes"].is_array())
    throw Error("JSON timeline: \"phonemes\" must be an array of {\"start\", \"end\", \"phone\"} objects");
  std::vector<SourcedInterval> intervals;
  const Json& phonemes = document["phonemes"];
  for (size_t i = 0; i < phonemes.size(); ++i) {
    std::string where = "phonemes[" + std::to_string(i) + "]";
    const Json& entry = phonemes[i];
    if (!entry.is_object()) throw Error(where + ": must be an object with \"start\", \"end\" and \"phone\"");
    intervals.push_back({{number_field(entry, "start", where), number_field(entry, "end", where),
                          text_field(entry, "phone", where, true)},
                         where,
                         text_field(entry, "word", where, false)});
  }
  return intervals;
}

void read_confidence(const Json& document, Timeline& timeline) {
  if (document.contains("confidence")) timeline.confidence = number_field(document, "confidence", "JSON timeline");
  if (document.contains("low_confidence")) {
    if (!document["low_confidence"].is_boolean()) throw Error("JSON timeline: \"low_confidence\" must be true or false");
    timeline.low_confidence = document["low_confidence"].get<bool>();
  }
  if (document.contains("recognised")) {
    if (!document["recognised"].is_boolean()) throw Error("JSON timeline: \"recognised\" must be true or false");
    timeline.recognised = document["recognised"].get<bool>();
  }
}

void check_duration(const Json& document, const Timeline& timeline) {
  if (!document.contains("duration")) return;
  double duration = number_field(document, "duration", "JSON timeline");
  double last_end = timeline.segments.back().end;
  if (duration < last_end - kDurationTolerance)
    throw Error("JSON timeline: \"duration\" " + number_text(duration) + " s is shorter than the last phoneme's end " +
                number_text(last_end) + " s");
}

}  // namespace

Timeline read_json_timeline(std::string_view text) {
  Json document = parse_json(text);
  if (!document.is_object()) throw Error("JSON timeline must be an object with \"version\" and \"phonemes\"");
  check_version(document);
  std::optional<Language> language;
  if (document.contains("language")) language = language_from_code(document["language"]);
  std::vector<SourcedInterval> intervals = phoneme_intervals(document);
  if (intervals.empty()) throw Error("JSON timeline: \"phonemes\" is empty");
  Timeline timeline = timeline_from_intervals(intervals, language);
  read_confidence(document, timeline);
  check_duration(document, timeline);
  return timeline;
}

// Times to the microsecond: finer than any frame rate, and it keeps binary noise such as
// 1.1378125000000001 out of files people read and diff.
namespace {
double microseconds(double seconds) { return std::round(seconds * 1e6) / 1e6; }
}  // namespace

std::string write_json_timeline(const Timeline& timeline) {
  Json phonemes = Json::array();
  for (size_t i = 0; i < timeline.segments.size(); ++i) {
    const PhoneSegment& segment = timeline.segments[i];
    phonemes.push_back({{"start", microseconds(segment.start)},
                        {"end", microseconds(segment.end)},
                        {"phone", segment.phone},
                        {"group", lip_group(timeline, i)},
                        {"word", segment.word}});
  }
  Json document = {{"version", kJsonVersion},
                   {"language", language_code(timeline.language)},
                   {"duration", microseconds(timeline.segments.back().end)},
                   {"confidence", std::round(timeline.confidence * 1e4) / 1e4},
                   {"low_confidence", timeline.low_confidence},
                   {"phonemes", std::move(phonemes)}};
  if (timeline.recognised) document["recognised"] = true;  // no transcript: the phones came from the voice alone
  // Invalid UTF-8 in a word (from a foreign label file) is replaced, not a reason to fail the whole output.
  return document.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace vocalip::label_detail
