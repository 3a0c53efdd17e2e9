#include "tracks/labelled_track.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/input_limits.h"
#include "labels/labels.h"

namespace vocalip {
namespace {

using Json = nlohmann::json;
constexpr int kVersion = 1;
constexpr const char* kFormatName = "vocalip-lip-track";

// Lip values to a thousandth of their unit (sub-pixel landmarks carry about that much), times to the microsecond.
// Divided by the power of ten, not multiplied by its reciprocal: the nearest double to 55.931, which JSON writes as
// 55.931, where round(x / 1e-3) * 1e-3 gave 55.931000000000004.
double rounded(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  const double result = std::round(value * scale) / scale;
  return result == 0 ? 0.0 : result;  // no "-0"
}

Json measured(double value, bool valid) { return valid ? Json(rounded(value, 3)) : Json(nullptr); }

// A 0/1 flag column entry (true/false accepted too); anything else is an error, not a number to convert.
bool flag(const Json& value, const char* column, size_t frame) {
  if (value.is_boolean()) return value.get<bool>();
  if (value.is_number() && (value.get<double>() == 0 || value.get<double>() == 1)) return value.get<double>() == 1;
  throw Error(std::string("\"") + column + "\" of frame " + std::to_string(frame) + " must be 0 or 1");
}

}  // namespace

std::string format_labelled_track(const LabelledLipTrack& track) {
  Json time = Json::array(), width = Json::array(), inner = Json::array(), outer = Json::array(),
       scale = Json::array(), valid = Json::array(), bridged = Json::array();
  for (const LipFrame& frame : track.lips.frames) {
    time.push_back(rounded(frame.time, 6));
    width.push_back(measured(frame.width, frame.valid));
    inner.push_back(measured(frame.inner_height, frame.valid));
    outer.push_back(measured(frame.outer_height, frame.valid));
    scale.push_back(measured(frame.face_scale, frame.valid));
    valid.push_back(frame.valid ? 1 : 0);
    bridged.push_back(frame.bridged ? 1 : 0);
  }
  Json document = {{"version", kVersion},
                   {"format", kFormatName},
                   {"speaker", track.speaker},
                   {"utterance", track.utterance},
                   {"source", track.source},
                   {"frames", {{"time", time}, {"width", width}, {"inner_height", inner}, {"outer_height", outer},
                               {"face_scale", scale}, {"valid", valid}, {"bridged", bridged}}},
                   {"timeline", Json::parse(format_labels(track.timeline, LabelFormat::Json))}};
  return document.dump(1, ' ', false, Json::error_handler_t::replace) + "\n";
}

LabelledLipTrack parse_labelled_track(std::string_view text, std::string_view source_name) {
  const std::string where(source_name);
  auto fail = [&](const std::string& what) -> Error { return Error(where + ": " + what); };
  Json document = Json::parse(text, nullptr, false);
  // Json defaults, so that a member of another type compares unequal instead of throwing type_error.
  if (document.is_discarded() || !document.is_object() || document.value("format", Json()) != kFormatName)
    throw fail("not a vocalip lip track (make one with vocalip capture)");
  if (document.value("version", Json(0)) != kVersion)
    throw fail("lip track version " + document.value("version", Json(0)).dump() + " is not supported (this vocalip reads version " +
               std::to_string(kVersion) + ")");
  LabelledLipTrack track;
  try {
    track.speaker = document.at("speaker").get<std::string>();
    track.utterance = document.value("utterance", "");
    track.source = document.value("source", "");
    const Json& frames = document.at("frames");
    const Json& time = frames.at("time");
    const std::vector<const Json*> columns = {&frames.at("width"), &frames.at("inner_height"), &frames.at("outer_height"),
                                              &frames.at("face_scale"), &frames.at("valid"), &frames.at("bridged")};
    for (const Json* column : columns)
      if (!column->is_array() || column->size() != time.size()) throw fail("the frame columns differ in length");
    for (size_t k = 0; k < time.size(); ++k) {
      LipFrame frame;
      frame.time = time[k].get<double>();
      frame.valid = flag((*columns[4])[k], "valid", k);
      frame.bridged = flag((*columns[5])[k], "bridged", k);
      if (frame.valid) {
        frame.width = (*columns[0])[k].get<double>();
        frame.inner_height = (*columns[1])[k].get<double>();
        frame.outer_height = (*columns[2])[k].get<double>();
        frame.face_scale = (*columns[3])[k].get<double>();
      }
      if (k > 0 && !(frame.time > track.lips.frames.back().time)) throw fail("frame times must increase (frame " + std::to_string(k) + ")");
      track.lips.frames.push_back(frame);
    }
    track.timeline = parse_labels(document.at("timeline").dump(), LabelFormat::Json);
  } catch (const Json::exception& e) {
    throw fail(std::string("malformed lip track: ") + e.what());
  } catch (const Error& e) {
    if (std::string_view(e.what()).starts_with(where)) throw;
    throw fail(e.what());
  }
  if (track.speaker.empty()) throw fail("the lip track names no speaker");
  return track;
}

LabelledLipTrack read_labelled_track(const std::filesystem::path& path) {
  return parse_labelled_track(limits::read_limited_file(path, limits::kLipTrackBytes, "lip track"), path.string());
}

void write_labelled_track(const LabelledLipTrack& track, const std::filesystem::path& path) {
  write_file_atomically(path, format_labelled_track(track));
}

}  // namespace vocalip
