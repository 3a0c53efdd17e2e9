// MMD motion: Vocaloid Motion Data 0002 with morph keys only (format in exporter.h).
#include <iconv.h>

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>

#include "core/embedded_data.h"
#include "core/error.h"
#include "core/tsv.h"
#include "export/export_formats.h"
#include "export/keyframes.h"

namespace vocalip::export_detail {
namespace {

static_assert(std::endian::native == std::endian::little, "the VMD writer stores numbers in native order");

constexpr double kMmdFps = 30;  // MMD's timeline has 30 frames a second
constexpr size_t kSignatureBytes = 30;
constexpr size_t kModelNameBytes = 20;
constexpr size_t kMorphNameBytes = 15;
constexpr const char* kSignature = "Vocaloid Motion Data 0002";
// MMD (Windows) reads names as code page 932, Microsoft's Shift-JIS, which glibc's iconv also knows.
constexpr const char* kMmdEncoding = "CP932";

std::map<std::string, std::string> default_morph_names() {
  std::map<std::string, std::string> names;
  for (const TsvRow& row : parse_tsv(embedded_file("export/mmd_morphs.tsv").value())) {
    if (row.fields.size() != 2)
      throw Error("export/mmd_morphs.tsv line " + std::to_string(row.line) + ": expected target and morph name");
    names[row.fields[0]] = row.fields[1];
  }
  return names;
}

// UTF-8 -> Shift-JIS (CP932). Throws Error naming the text if it has characters Shift-JIS lacks.
std::string shift_jis(const std::string& text, const std::string& what) {
  iconv_t converter = ::iconv_open(kMmdEncoding, "UTF-8");
  if (converter == iconv_t(-1)) throw Error("this system's iconv cannot convert to Shift-JIS (CP932)");
  std::string out(text.size() * 2 + 4, '\0');  // CP932 needs at most 2 bytes for each UTF-8 character
  char* in_pointer = const_cast<char*>(text.data());
  size_t in_left = text.size();
  char* out_pointer = out.data();
  size_t out_left = out.size();
  size_t result = ::iconv(converter, &in_pointer, &in_left, &out_pointer, &out_left);
  int error = errno;
  ::iconv_close(converter);
  if (result == size_t(-1))
    throw Error(what + " '" + text + "' cannot be written in Shift-JIS, the encoding of VMD files" +
                (error == EILSEQ ? ": it has a character Shift-JIS lacks (or is not UTF-8)" : ""));
  out.resize(out.size() - out_left);
  return out;
}

// A fixed-size name field: the Shift-JIS bytes, zero-padded. Throws Error if they do not fit.
std::string name_field(const std::string& name, size_t bytes, const std::string& what) {
  std::string encoded = shift_jis(name, what);
  if (encoded.size() > bytes)
    throw Error(what + " '" + name + "' is " + std::to_string(encoded.size()) + " bytes in Shift-JIS; VMD allows " +
                std::to_string(bytes));
  encoded.resize(bytes, '\0');
  return encoded;
}

void append_u32(std::string& out, uint32_t value) {
  char bytes[4];
  std::memcpy(bytes, &value, 4);
  out.append(bytes, 4);
}

void append_f32(std::string& out, float value) {
  char bytes[4];
  std::memcpy(bytes, &value, 4);
  out.append(bytes, 4);
}

struct MorphTrack {
  std::string name_field;  // 15 bytes
  size_t target = 0;
};

// The morphs to write, in track order: every target with a default or given name.
std::vector<MorphTrack> morph_tracks(const WeightTrack& track, const ExportOptions& options) {
  for (const auto& [target, name] : options.vmd_morph_names)
    if (!target_index(track, target))
      throw Error("no target '" + target + "' to name a VMD morph for; the animation's targets are " +
                  target_list(track));
  std::map<std::string, std::string> names = default_morph_names();
  for (const auto& [target, name] : options.vmd_morph_names) names[target] = name;
  std::vector<MorphTrack> morphs;
  std::map<std::string, std::string> target_of_morph;
  for (size_t n = 0; n < track.targets.size(); ++n) {
    auto named = names.find(track.targets[n]);
    if (named == names.end()) continue;
    const std::string& morph = named->second;
    if (morph.empty()) throw Error("the VMD morph name of target '" + track.targets[n] + "' is empty");
    auto [other, unique] = target_of_morph.emplace(morph, track.targets[n]);
    if (!unique)  // two key sequences for one morph would fight over it
      throw Error("targets '" + other->second + "' and '" + track.targets[n] + "' both name the VMD morph '" +
                  morph + "'; give each its own morph");
    morphs.push_back({name_field(morph, kMorphNameBytes, "morph name"), n});
  }
  return morphs;
}

}  // namespace

std::string write_vmd(const Animation& animation, const ExportOptions& options) {
  const WeightTrack& track = animation.weights;
  std::vector<MorphTrack> morphs = morph_tracks(track, options);
  std::string model_name = name_field(options.vmd_model_name, kModelNameBytes, "model name");

  const size_t frames = size_t(std::floor(animation.duration * kMmdFps + 1e-9)) + 1;
  // float32 keeps weights to about 6e-8; the margin keeps the file within the tolerance, not just the doubles.
  const double tolerance = std::max(0.0, options.keyframe_tolerance - 1e-6);
  std::string keys;
  uint32_t key_count = 0;
  std::vector<double> curve(frames);
  for (const MorphTrack& morph : morphs) {
    for (size_t k = 0; k < frames; ++k)
      curve[k] = std::clamp(weight_at(track, morph.target, double(k) / kMmdFps), 0.0, 1.0);
    for (size_t k : keyframes_within(curve, tolerance)) {
      keys += morph.name_field;
      append_u32(keys, uint32_t(k));
      append_f32(keys, float(curve[k]));
      ++key_count;
    }
  }

  std::string out(kSignature);
  out.resize(kSignatureBytes, '\0');
  out += model_name;
  append_u32(out, 0);  // bone keys
  append_u32(out, key_count);
  out += keys;
  for (int section = 0; section < 4; ++section) append_u32(out, 0);  // camera, light, self-shadow, IK keys
  return out;
}

}  // namespace vocalip::export_detail
