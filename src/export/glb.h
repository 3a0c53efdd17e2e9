#pragma once
// glTF 2.0 binary files (GLB: .glb, .vrm, .vrma) as plain data: the JSON chunk as a JSON document, kept in its
// order, and the BIN chunk as bytes. Writers build files with it, and --apply-to edits a user's model through
// it, so that everything the edit does not add (meshes, materials, textures, extensions, extras, unknown
// properties) is written back as it was read.
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace vocalip {

struct Glb {
  nlohmann::ordered_json json = nlohmann::ordered_json::object();
  std::string bin;  // the BIN chunk: buffer 0 (empty: none)
};

// Parses GLB bytes. Throws Error naming `what` (the file) when they are not a GLB, are cut short or corrupt,
// the JSON chunk is not valid JSON, or the asset is not glTF 2.
Glb parse_glb(std::string_view bytes, const std::string& what);

// The GLB file: header, JSON chunk (padded with spaces), BIN chunk (padded with zeros) if bin is not empty.
std::string glb_bytes(const Glb& glb);

// Throws Error unless data can be appended to buffer 0 (a GLB whose buffer 0 is an external file cannot).
void check_appendable(const Glb& glb);

// Appends values (float32, little-endian) to buffer 0 as a new bufferView and accessor of `components`
// floats an element (1 SCALAR, 3 VEC3, 4 VEC4); with_bounds adds the min and max glTF requires of animation
// inputs and vertex positions; vertex_data marks the bufferView as vertex attributes (ARRAY_BUFFER), which
// loaders otherwise infer. Creates buffer 0 if there is none. Returns the accessor's index.
size_t append_float_accessor(Glb& glb, const std::vector<float>& values, int components, bool with_bounds,
                             bool vertex_data = false);

// Appends uint16 (or uint32 when an index exceeds 65535) vertex indices as an ELEMENT_ARRAY_BUFFER accessor.
size_t append_index_accessor(Glb& glb, const std::vector<uint32_t>& indices);

// Index of a new element appended to the array json[key] (created if absent).
size_t append_element(nlohmann::ordered_json& json, const char* key, nlohmann::ordered_json element);

}  // namespace vocalip
