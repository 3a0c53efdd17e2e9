#include "model/model_file.h"

#include <array>
#include <bit>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <vector>

#include "core/error.h"
#include "core/input_limits.h"

namespace vocalip {
namespace {

constexpr std::string_view kMagic = "VOCALIPM";
constexpr size_t kHeaderSize = 20;  // magic, version, payload size, CRC-32

uint32_t crc32(std::string_view bytes) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char b : bytes) crc = table[(crc ^ b) & 0xFF] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

void put_u8(std::string& out, uint32_t v) { out.push_back(static_cast<char>(v & 0xFF)); }
void put_u16(std::string& out, uint32_t v) { put_u8(out, v), put_u8(out, v >> 8); }
void put_u32(std::string& out, uint32_t v) { put_u16(out, v & 0xFFFF), put_u16(out, v >> 16); }
void put_f32(std::string& out, float v) { put_u32(out, std::bit_cast<uint32_t>(v)); }

// The body refers to strings by index into a table written before it, in order of first use.
class Writer {
 public:
  std::string body;
  void u8(uint32_t v) { put_u8(body, v); }
  void u16(uint32_t v) { put_u16(body, v); }
  void u32(uint32_t v) { put_u32(body, v); }
  void f32(float v) { put_f32(body, v); }
  void str(const std::string& s) {
    auto [it, added] = index_.emplace(s, static_cast<uint32_t>(strings_.size()));
    if (added) strings_.push_back(s);
    u32(it->second);
  }
  void count(size_t n) { u32(static_cast<uint32_t>(n)); }
  std::string payload() const {
    std::string out;
    put_u32(out, static_cast<uint32_t>(strings_.size()));
    for (const std::string& s : strings_) {
      if (s.size() > 0xFFFF) throw Error("model string too long to store: " + s.substr(0, 40) + "...");
      put_u16(out, static_cast<uint32_t>(s.size()));
      out += s;
    }
    return out + body;
  }

 private:
  std::map<std::string, uint32_t> index_;
  std::vector<std::string> strings_;
};

class Reader {
 public:
  Reader(std::string_view bytes, std::string_view source) : bytes_(bytes), source_(source) {}

  [[noreturn]] void corrupt(const std::string& what) const {
    throw Error(std::string(source_) + ": corrupt model file (" + what + " at byte " + std::to_string(kHeaderSize + pos_) +
                "); retrain it or reinstall the default model");
  }
  uint32_t u8() { return take(1); }
  uint32_t u16() { return take(2); }
  uint32_t u32() { return take(4); }
  float f32() {
    float v = std::bit_cast<float>(take(4));
    if (!std::isfinite(v)) corrupt("a number is not finite");
    return v;
  }
  // A count of items that each take at least min_item_bytes: a corrupt count fails here, before allocation.
  size_t count(size_t min_item_bytes) {
    uint32_t n = u32();
    if (static_cast<uint64_t>(n) * min_item_bytes > bytes_.size() - pos_) corrupt("a count exceeds the file");
    return n;
  }
  void read_strings() {
    size_t n = count(2);
    for (size_t i = 0; i < n; ++i) {
      size_t length = u16();
      if (length > bytes_.size() - pos_) corrupt("a string runs past the end");
      strings_.emplace_back(bytes_.substr(pos_, length));
      pos_ += length;
    }
  }
  const std::string& str() {
    uint32_t i = u32();
    if (i >= strings_.size()) corrupt("a string index is out of range");
    return strings_[i];
  }
  bool at_end() const { return pos_ == bytes_.size(); }

 private:
  uint32_t take(size_t n) {
    if (n > bytes_.size() - pos_) corrupt("unexpected end of data");
    uint32_t v = 0;
    for (size_t i = 0; i < n; ++i) v |= static_cast<uint32_t>(static_cast<unsigned char>(bytes_[pos_ + i])) << (8 * i);
    pos_ += n;
    return v;
  }
  std::string_view bytes_;
  std::string_view source_;
  size_t pos_ = 0;
  std::vector<std::string> strings_;
};

uint32_t read_le32(std::string_view bytes, size_t at) {
  uint32_t v = 0;
  for (size_t i = 0; i < 4; ++i) v |= static_cast<uint32_t>(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
  return v;
}

void write_key(Writer& w, const UnitKey& key) { w.str(key.left), w.str(key.vowel), w.str(key.right); }
UnitKey read_key(Reader& r) {
  UnitKey key;
  key.left = r.str();
  key.vowel = r.str();
  key.right = r.str();
  return key;
}

}  // namespace

std::string serialize_model(const UnitModel& model) {
  Writer w;
  for (uint16_t n : model.samples_per_part) w.u16(n);
  w.count(model.speakers.size());
  for (const SpeakerModel& s : model.speakers) {
    w.str(s.name);
    w.f32(s.neutral_width), w.f32(s.neutral_height), w.f32(s.width_scale), w.f32(s.height_scale);
    w.u32(s.utterances), w.u32(s.units_found), w.u32(s.units_accepted);
    w.count(s.dropped.size());
    for (const auto& [reason, n] : s.dropped) w.str(reason), w.u32(n);
  }
  w.count(model.targets.size());
  for (const TargetShape& t : model.targets) w.str(t.name), w.f32(t.shape.width), w.f32(t.shape.height), w.u32(t.peaks);
  w.count(model.vowel_targets.size());
  for (const VowelTarget& v : model.vowel_targets) {
    if (v.peaks.size() != v.targets.size() || v.learned.size() != v.targets.size())
      throw Error("internal: vowel table entry " + v.phone + " has inconsistent parts");
    w.str(v.phone);
    w.u8(static_cast<uint32_t>(v.targets.size()));
    for (size_t k = 0; k < v.targets.size(); ++k) w.str(v.targets[k]), w.u32(v.peaks[k]), w.u8(v.learned[k] ? 1 : 0);
  }
  w.count(model.units.size());
  for (const Unit& u : model.units) {
    write_key(w, u.key);
    w.str(u.phone);
    w.u8(static_cast<uint32_t>(u.phone_part));
    w.u32(u.speaker);
    w.str(u.utterance);
    w.f32(u.start);
    for (float d : u.durations) w.f32(d);
    for (int part = 0; part < 3; ++part) {
      if (u.parts[part].size() != model.samples_per_part[part])
        throw Error("internal: unit " + u.key.text() + " has the wrong number of samples");
      for (const LipPoint& p : u.parts[part]) w.f32(p.width), w.f32(p.height);
    }
  }
  w.count(model.instances.size());
  for (const auto& [key, inst] : model.instances) {
    write_key(w, key);
    w.u32(inst.pool);
    w.count(inst.units.size());
    for (uint32_t i : inst.units) w.u32(i);
  }
  return frame_model_payload(w.payload());
}

std::string frame_model_payload(std::string_view payload) {
  std::string out(kMagic);
  put_u32(out, kModelFormatVersion);
  put_u32(out, static_cast<uint32_t>(payload.size()));
  put_u32(out, crc32(payload));
  out += payload;
  return out;
}

UnitModel parse_model(std::string_view bytes, std::string_view source_name) {
  const std::string source(source_name);
  if (bytes.size() < kMagic.size() || bytes.substr(0, kMagic.size()) != kMagic)
    throw Error(source + ": not a vocalip model file (no VOCALIPM header)");
  if (bytes.size() < kHeaderSize) throw Error(source + ": truncated model file (" + std::to_string(bytes.size()) + " bytes)");
  uint32_t version = read_le32(bytes, 8);
  if (version != kModelFormatVersion)
    throw Error(source + ": model format version " + std::to_string(version) + " is not supported (this vocalip reads version " +
                std::to_string(kModelFormatVersion) + "); retrain the model with this vocalip");
  uint64_t payload_size = read_le32(bytes, 12);
  if (bytes.size() - kHeaderSize < payload_size)
    throw Error(source + ": truncated model file (" + std::to_string(bytes.size()) + " of " +
                std::to_string(kHeaderSize + payload_size) + " bytes)");
  if (bytes.size() - kHeaderSize > payload_size) throw Error(source + ": corrupt model file (extra bytes after the data)");
  std::string_view payload = bytes.substr(kHeaderSize);
  if (crc32(payload) != read_le32(bytes, 16)) throw Error(source + ": corrupt model file (checksum mismatch)");

  Reader r(payload, source);
  r.read_strings();
  UnitModel model;
  for (uint16_t& n : model.samples_per_part) {
    n = static_cast<uint16_t>(r.u16());
    if (n < 2) r.corrupt("fewer than 2 samples per part");
  }
  for (size_t i = 0, n = r.count(32); i < n; ++i) {
    SpeakerModel s;
    s.name = r.str();
    s.neutral_width = r.f32(), s.neutral_height = r.f32(), s.width_scale = r.f32(), s.height_scale = r.f32();
    s.utterances = r.u32(), s.units_found = r.u32(), s.units_accepted = r.u32();
    for (size_t k = 0, m = r.count(8); k < m; ++k) {
      const std::string& reason = r.str();
      if (!s.dropped.emplace(reason, r.u32()).second) r.corrupt("a drop reason is listed twice");
    }
    model.speakers.push_back(std::move(s));
  }
  std::set<std::string> target_names;
  for (size_t i = 0, n = r.count(16); i < n; ++i) {
    TargetShape t;
    t.name = r.str();
    t.shape.width = r.f32(), t.shape.height = r.f32();
    t.peaks = r.u32();
    if (!target_names.insert(t.name).second) r.corrupt("a target is listed twice");
    model.targets.push_back(std::move(t));
  }
  for (size_t i = 0, n = r.count(5); i < n; ++i) {
    VowelTarget v;
    v.phone = r.str();
    for (uint32_t k = 0, parts = r.u8(); k < parts; ++k) {
      v.targets.push_back(r.str());
      if (!target_names.count(v.targets.back())) r.corrupt("a vowel maps onto an unknown target");
      v.peaks.push_back(r.u32());
      v.learned.push_back(r.u8() != 0);
    }
    model.vowel_targets.push_back(std::move(v));
  }
  const size_t samples = model.samples_per_part[0] + model.samples_per_part[1] + model.samples_per_part[2];
  // Reserved (the count is checked against the data first): the built-in model's 1,072 units are parsed on every
  // run, and growing the vectors moved them and their samples about again and again.
  const size_t unit_count = r.count(41 + 8 * samples);
  model.units.reserve(unit_count);
  for (size_t i = 0, n = unit_count; i < n; ++i) {
    Unit u;
    u.key = read_key(r);
    if (!target_names.count(u.key.vowel)) r.corrupt("a unit has an unknown vowel target");
    u.phone = r.str();
    u.phone_part = static_cast<int>(r.u8());
    u.speaker = r.u32();
    if (u.speaker >= model.speakers.size()) r.corrupt("a unit names an unknown speaker");
    u.utterance = r.str();
    u.start = r.f32();
    for (float& d : u.durations) {
      d = r.f32();
      if (d < 0) r.corrupt("a negative duration");
    }
    for (int part = 0; part < 3; ++part) {
      u.parts[part].reserve(model.samples_per_part[part]);
      for (uint16_t k = 0; k < model.samples_per_part[part]; ++k) {
        LipPoint p;
        p.width = r.f32(), p.height = r.f32();
        u.parts[part].push_back(p);
      }
    }
    model.units.push_back(std::move(u));
  }
  for (size_t i = 0, n = r.count(20); i < n; ++i) {
    UnitKey key = read_key(r);
    KeyInstances inst;
    inst.pool = r.u32();
    for (size_t k = 0, m = r.count(4); k < m; ++k) {
      inst.units.push_back(r.u32());
      if (inst.units.back() >= model.units.size()) r.corrupt("a key refers to a unit that does not exist");
    }
    if (!model.instances.emplace(std::move(key), std::move(inst)).second) r.corrupt("a key is listed twice");
  }
  if (!r.at_end()) r.corrupt("data continues after the key index");
  return model;
}

void save_model(const UnitModel& model, const std::filesystem::path& path) {
  const std::string bytes = serialize_model(model);
  std::filesystem::path temporary = path;
  temporary += ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("cannot write model file '" + path.string() + "'; check that the folder exists and is writable");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out.flush()) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw Error("cannot write model file '" + path.string() + "' (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) throw Error("cannot write model file '" + path.string() + "': " + ec.message());
}

UnitModel load_model(const std::filesystem::path& path) {
  return parse_model(limits::read_limited_file(path, limits::kModelFileBytes, "model file"), path.string());
}

}  // namespace vocalip
