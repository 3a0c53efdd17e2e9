// Fuzzes the reader of the user's avatar behind --apply-to (export/gltf_apply.h: GLB, glTF JSON, VRM 0.x and 1.0
// expressions, morph names, buffers and accessors) and, for a model it accepts, the writer that appends the
// animation. Only vocalip::Error is an expected outcome.
// Most mutations break the GLB's chunk lengths, where the reader stops; so each input is read as it is and, when
// it is not a GLB, once more framed as one: the bytes up to the first NUL as the JSON chunk, the rest as the BIN
// chunk, which lets the mutations reach the JSON and the accessors.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "core/error.h"
#include "export/gltf_apply.h"

namespace {

void put_u32(std::string& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
}

// A GLB container around the two chunks (each padded to 4 bytes), lengths right.
std::string framed(std::string_view json, std::string_view bin) {
  std::string json_chunk(json), bin_chunk(bin);
  while (json_chunk.size() % 4) json_chunk += ' ';
  while (bin_chunk.size() % 4) bin_chunk += '\0';
  std::string out = "glTF";
  put_u32(out, 2);
  put_u32(out, static_cast<uint32_t>(12 + 8 + json_chunk.size() + (bin_chunk.empty() ? 0 : 8 + bin_chunk.size())));
  put_u32(out, static_cast<uint32_t>(json_chunk.size()));
  out += "JSON" + json_chunk;
  if (!bin_chunk.empty()) {
    put_u32(out, static_cast<uint32_t>(bin_chunk.size()));
    out += "BIN";
    out += '\0';
    out += bin_chunk;
  }
  return out;
}

void apply(std::string_view bytes) {
  try {
    const vocalip::AnimatableModel model = vocalip::animatable_model(bytes, "fuzz.vrm", {});
    vocalip::Animation animation;
    animation.duration = 0.1;
    animation.weights.targets = {"a", "i", "u", "e", "o"};
    animation.weights.weights = {{0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}, {1, 0, 0, 0}, {0, 0.5, 0.5, 0}};
    vocalip::animated_model_bytes(model, animation, 0.01);
  } catch (const vocalip::Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  apply(bytes);
  if (!bytes.starts_with("glTF")) {
    const size_t nul = bytes.find('\0');
    apply(framed(bytes.substr(0, nul), nul == std::string_view::npos ? std::string_view() : bytes.substr(nul + 1)));
  }
  return 0;
}
