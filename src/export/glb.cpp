// GLB container (glb.h), as the glTF 2.0 specification lays it out: a 12-byte header (magic "glTF", version
// 2, total length), then chunks of (length, type, data), the JSON chunk first and an optional BIN chunk,
// each padded to 4 bytes. All numbers are little-endian.
#include "export/glb.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>

#include "core/error.h"

namespace vocalip {
namespace {

static_assert(std::endian::native == std::endian::little, "GLB numbers are stored in native order");

constexpr uint32_t kMagic = 0x46546C67;      // "glTF"
constexpr uint32_t kVersion = 2;
constexpr uint32_t kJsonChunk = 0x4E4F534A;  // "JSON"
constexpr uint32_t kBinChunk = 0x004E4942;   // "BIN\0"
constexpr size_t kHeaderBytes = 12, kChunkHeaderBytes = 8;
constexpr int kFloat = 5126, kUnsignedShort = 5123, kUnsignedInt = 5125;  // glTF component types
constexpr int kNoTarget = 0, kArrayBuffer = 34962, kElementArrayBuffer = 34963;  // bufferView targets

uint32_t u32_at(std::string_view bytes, size_t offset) {
  uint32_t value;
  std::memcpy(&value, bytes.data() + offset, 4);
  return value;
}

void append_u32(std::string& out, uint32_t value) {
  char bytes[4];
  std::memcpy(bytes, &value, 4);
  out.append(bytes, 4);
}

size_t padded(size_t size) { return (size + 3) / 4 * 4; }

const char* type_of(int components) {
  switch (components) {
    case 1: return "SCALAR";
    case 2: return "VEC2";
    case 3: return "VEC3";
    case 4: return "VEC4";
  }
  throw Error("internal: an accessor element has 1 to 4 components");
}

// Buffer 0, the BIN chunk, made ready to take more bytes at a 4-byte boundary.
void prepare_bin_buffer(Glb& glb) {
  check_appendable(glb);
  auto& buffers = glb.json["buffers"];
  if (buffers.is_null()) buffers = nlohmann::ordered_json::array();
  if (buffers.empty()) buffers.push_back({{"byteLength", 0}});
  glb.bin.resize(padded(glb.bin.size()), '\0');
}

// A bufferView over new bytes, with a target for vertex data (animation data has none).
size_t append_view(Glb& glb, const void* data, size_t bytes, int target) {
  prepare_bin_buffer(glb);
  const size_t offset = glb.bin.size();
  glb.bin.append(static_cast<const char*>(data), bytes);
  glb.json["buffers"][0]["byteLength"] = glb.bin.size();
  nlohmann::ordered_json view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}};
  if (target != kNoTarget) view["target"] = target;
  return append_element(glb.json, "bufferViews", std::move(view));
}

}  // namespace

void check_appendable(const Glb& glb) {
  auto buffers = glb.json.find("buffers");
  if (buffers == glb.json.end()) return;
  if (!buffers->is_array()) throw Error("the glTF property 'buffers' is not an array");
  if (buffers->empty()) return;
  if (!(*buffers)[0].is_object()) throw Error("the glTF buffer 0 is not an object");
  if ((*buffers)[0].contains("uri"))
    throw Error("the model keeps its data outside the GLB (buffer 0 has a uri); re-export it as one self-contained .glb");
}

Glb parse_glb(std::string_view bytes, const std::string& what) {
  if (!bytes.empty() && (bytes.front() == '{' || bytes.front() == ' ' || bytes.front() == '\n'))
    throw Error("'" + what + "' is text (JSON), not a binary glTF; give a .glb or .vrm file (export a .gltf as GLB)");
  if (bytes.size() < kHeaderBytes || u32_at(bytes, 0) != kMagic)
    throw Error("'" + what + "' is not a binary glTF file (.glb, .vrm): it does not start with the GLB header");
  if (u32_at(bytes, 4) != kVersion)
    throw Error("'" + what + "' is GLB version " + std::to_string(u32_at(bytes, 4)) + "; vocalip reads glTF 2.0");
  const size_t length = u32_at(bytes, 8);
  if (length > bytes.size() || length < kHeaderBytes)
    throw Error("'" + what + "' is cut short or corrupt: its header says " + std::to_string(length) +
                " bytes, the file has " + std::to_string(bytes.size()));
  Glb glb;
  bool have_json = false, have_bin = false;
  for (size_t offset = kHeaderBytes; offset < length;) {
    if (offset + kChunkHeaderBytes > length)
      throw Error("'" + what + "' is corrupt: a chunk header runs past the end of the file");
    const size_t chunk_length = u32_at(bytes, offset);
    const uint32_t chunk_type = u32_at(bytes, offset + 4);
    if (chunk_length > length - offset - kChunkHeaderBytes)
      throw Error("'" + what + "' is cut short or corrupt: a chunk of " + std::to_string(chunk_length) +
                  " bytes runs past the end of the file");
    std::string_view data = bytes.substr(offset + kChunkHeaderBytes, chunk_length);
    if (!have_json) {
      if (chunk_type != kJsonChunk) throw Error("'" + what + "' is corrupt: its first chunk is not the JSON chunk");
      while (!data.empty() && (data.back() == ' ' || data.back() == '\0')) data.remove_suffix(1);
      glb.json = nlohmann::ordered_json::parse(data, nullptr, false);
      if (glb.json.is_discarded() || !glb.json.is_object())
        throw Error("'" + what + "' is corrupt: its JSON chunk is not a valid glTF JSON document");
      have_json = true;
    } else if (chunk_type == kBinChunk && !have_bin) {
      glb.bin.assign(data);
      have_bin = true;
    }  // other chunk types: readers must skip them (glTF 2.0, 4.4.3)
    offset += kChunkHeaderBytes + padded(chunk_length);
  }
  if (!have_json) throw Error("'" + what + "' is corrupt: it has no JSON chunk");
  const auto& asset = glb.json.find("asset");
  if (asset == glb.json.end() || !asset->is_object() || !asset->contains("version") ||
      !(*asset)["version"].is_string() || !(*asset)["version"].get<std::string>().starts_with("2."))
    throw Error("'" + what + "' is not a glTF 2.0 asset (asset.version must be \"2.x\")");
  const auto& buffers = glb.json.find("buffers");
  if (buffers != glb.json.end() && buffers->is_array() && !buffers->empty() && (*buffers)[0].is_object() &&
      !(*buffers)[0].contains("uri")) {
    const auto& declared = (*buffers)[0].find("byteLength");
    if (declared == (*buffers)[0].end() || !declared->is_number_unsigned() ||
        declared->get<uint64_t>() > glb.bin.size())
      throw Error("'" + what + "' is cut short or corrupt: buffer 0 declares more bytes than its BIN chunk holds");
  }
  return glb;
}

std::string glb_bytes(const Glb& glb) {
  std::string json = glb.json.dump();
  json.resize(padded(json.size()), ' ');
  std::string bin = glb.bin;
  bin.resize(padded(bin.size()), '\0');
  const size_t total = kHeaderBytes + kChunkHeaderBytes + json.size() + (bin.empty() ? 0 : kChunkHeaderBytes + bin.size());
  if (total > std::numeric_limits<uint32_t>::max())
    throw Error("the glTF file would be " + std::to_string(total) + " bytes; GLB files are limited to 4 GiB");
  std::string out;
  out.reserve(total);
  append_u32(out, kMagic);
  append_u32(out, kVersion);
  append_u32(out, uint32_t(total));
  append_u32(out, uint32_t(json.size()));
  append_u32(out, kJsonChunk);
  out += json;
  if (!bin.empty()) {
    append_u32(out, uint32_t(bin.size()));
    append_u32(out, kBinChunk);
    out += bin;
  }
  return out;
}

size_t append_float_accessor(Glb& glb, const std::vector<float>& values, int components, bool with_bounds,
                             bool vertex_data) {
  const char* type = type_of(components);
  if (values.empty() || values.size() % size_t(components) != 0)
    throw Error("internal: an accessor needs whole elements");
  const size_t view = append_view(glb, values.data(), values.size() * sizeof(float), vertex_data ? kArrayBuffer : kNoTarget);
  nlohmann::ordered_json accessor = {
      {"bufferView", view}, {"componentType", kFloat}, {"count", values.size() / size_t(components)}, {"type", type}};
  if (with_bounds) {
    std::vector<float> low(values.begin(), values.begin() + components), high = low;
    for (size_t i = 0; i < values.size(); ++i) {
      low[i % size_t(components)] = std::min(low[i % size_t(components)], values[i]);
      high[i % size_t(components)] = std::max(high[i % size_t(components)], values[i]);
    }
    accessor["min"] = low;
    accessor["max"] = high;
  }
  return append_element(glb.json, "accessors", std::move(accessor));
}

size_t append_index_accessor(Glb& glb, const std::vector<uint32_t>& indices) {
  if (indices.empty()) throw Error("internal: an index accessor needs indices");
  const bool wide = *std::max_element(indices.begin(), indices.end()) > 0xFFFF;
  size_t view;
  if (wide) {
    view = append_view(glb, indices.data(), indices.size() * 4, kElementArrayBuffer);
  } else {
    std::vector<uint16_t> narrow(indices.begin(), indices.end());
    view = append_view(glb, narrow.data(), narrow.size() * 2, kElementArrayBuffer);
  }
  return append_element(glb.json, "accessors",
                        {{"bufferView", view},
                         {"componentType", wide ? kUnsignedInt : kUnsignedShort},
                         {"count", indices.size()},
                         {"type", "SCALAR"}});
}

size_t append_element(nlohmann::ordered_json& json, const char* key, nlohmann::ordered_json element) {
  auto& array = json[key];
  if (array.is_null()) array = nlohmann::ordered_json::array();
  if (!array.is_array()) throw Error(std::string("the glTF property '") + key + "' is not an array");
  array.push_back(std::move(element));
  return array.size() - 1;
}

}  // namespace vocalip
