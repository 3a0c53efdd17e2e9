// make_vrm_head OUTPUT.vrm: the project's own test avatar, a VRM 1.0 head that speaks the five vowels.
//
// A toy head (an ellipsoid with two eyes) on the minimal skeleton three-vrm requires, and a mouth mesh
// ("Mouth": the dark inside and a ring of lips) whose five morph targets, named aa ih ou ee oh, open, spread
// and round it. The VRMC_vrm extension binds the expression presets aa ih ou ee oh to those targets. The
// web viewer and the browser tests load it; the --apply-to tests animate it. VRM 1.0 axes: Y up, the face
// looks along +Z, the avatar's left is +X, metres.
#include <array>
#include <cmath>
#include <iostream>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "export/glb.h"

namespace {

using vocalip::Glb;
using Json = nlohmann::ordered_json;

// The head, an ellipsoid about the head bone (head-local coordinates).
constexpr float kHeadCentreY = 0.10f;
constexpr float kRadiusX = 0.085f, kRadiusY = 0.115f, kRadiusZ = 0.10f;
// The mouth sits on the face this far below the head's centre, just in front of its surface.
constexpr float kMouthY = kHeadCentreY - 0.055f;
constexpr float kMouthLift = 0.003f;
constexpr float kLipThickness = 0.006f;
constexpr int kMouthPoints = 32;  // points around each ellipse of the mouth

// A mouth shape: the half-width and half-height of the opening between the lips, how far its centre drops
// (the jaw) and how far the lips push forward (rounding).
struct MouthShape {
  const char* name;
  float half_width, half_height, drop, protrusion;
};
constexpr MouthShape kClosed{"closed", 0.026f, 0.0012f, 0.0f, 0.0f};
constexpr std::array<MouthShape, 5> kVowels{{
    {"aa", 0.028f, 0.026f, 0.010f, 0.000f},  // a: wide open
    {"ih", 0.036f, 0.005f, 0.002f, 0.000f},  // i: spread, nearly closed
    {"ou", 0.011f, 0.008f, 0.002f, 0.014f},  // u: small and round, pushed forward
    {"ee", 0.032f, 0.014f, 0.005f, 0.000f},  // e: spread, half open
    {"oh", 0.017f, 0.020f, 0.007f, 0.009f},  // o: round and open
}};

struct Vec3 {
  float x, y, z;
};

// The point of the face in front of (x, y), lifted off the surface so the mouth never sinks into it.
Vec3 on_face(float x, float y, float forward) {
  const float dx = x / kRadiusX, dy = (y - kHeadCentreY) / kRadiusY;
  const float inside = std::max(0.05f, 1 - dx * dx - dy * dy);
  return {x, y, kRadiusZ * std::sqrt(inside) + kMouthLift + forward};
}

// Vertices of the mouth in one shape: the centre, the inner ellipse (edge of the opening), the outer ellipse
// (edge of the lips). The inside primitive uses the centre and the inner ring, the lips both rings.
struct MouthVertices {
  Vec3 centre;
  std::vector<Vec3> inner, outer;
};

MouthVertices mouth(const MouthShape& shape) {
  MouthVertices result;
  const float cy = kMouthY - shape.drop;
  result.centre = on_face(0, cy, shape.protrusion + 0.002f);  // clear of the face where it bulges
  for (int k = 0; k < kMouthPoints; ++k) {
    const float angle = 2 * std::numbers::pi_v<float> * float(k) / kMouthPoints;
    const float c = std::cos(angle), s = std::sin(angle);
    result.inner.push_back(on_face(shape.half_width * c, cy + shape.half_height * s, shape.protrusion));
    result.outer.push_back(on_face((shape.half_width + kLipThickness) * c,
                                   cy + (shape.half_height + kLipThickness) * s, shape.protrusion * 0.6f));
  }
  return result;
}

std::vector<float> flat(const std::vector<Vec3>& points) {
  std::vector<float> values;
  for (const Vec3& p : points) values.insert(values.end(), {p.x, p.y, p.z});
  return values;
}

std::vector<float> difference(const std::vector<Vec3>& to, const std::vector<Vec3>& from) {
  std::vector<float> values;
  for (size_t i = 0; i < to.size(); ++i)
    values.insert(values.end(), {to[i].x - from[i].x, to[i].y - from[i].y, to[i].z - from[i].z});
  return values;
}

std::vector<Vec3> inside_points(const MouthVertices& m) {
  std::vector<Vec3> points{m.centre};
  points.insert(points.end(), m.inner.begin(), m.inner.end());
  return points;
}

std::vector<Vec3> lip_points(const MouthVertices& m) {
  std::vector<Vec3> points = m.inner;
  points.insert(points.end(), m.outer.begin(), m.outer.end());
  return points;
}

// Normals all facing forward (+Z): the mouth is nearly flat.
std::vector<float> forward_normals(size_t count) {
  std::vector<float> values;
  for (size_t i = 0; i < count; ++i) values.insert(values.end(), {0, 0, 1});
  return values;
}

Json primitive(Glb& glb, const std::vector<Vec3>& points, const std::vector<float>& normals,
               const std::vector<uint32_t>& indices, size_t material) {
  Json result;
  result["attributes"] = {{"POSITION", vocalip::append_float_accessor(glb, flat(points), 3, true, true)},
                          {"NORMAL", vocalip::append_float_accessor(glb, normals, 3, false, true)}};
  result["indices"] = vocalip::append_index_accessor(glb, indices);
  result["material"] = material;
  result["mode"] = 4;  // triangles
  return result;
}

// An ellipsoid (or sphere) as latitude-longitude triangles, centred at c.
Json ellipsoid(Glb& glb, Vec3 c, Vec3 radius, size_t material, int rings, int segments) {
  std::vector<Vec3> points;
  std::vector<float> normals;
  for (int r = 0; r <= rings; ++r) {
    const float theta = std::numbers::pi_v<float> * float(r) / float(rings);
    for (int s = 0; s <= segments; ++s) {
      const float phi = 2 * std::numbers::pi_v<float> * float(s) / float(segments);
      const Vec3 unit{std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi)};
      points.push_back({c.x + radius.x * unit.x, c.y + radius.y * unit.y, c.z + radius.z * unit.z});
      Vec3 n{unit.x / radius.x, unit.y / radius.y, unit.z / radius.z};
      const float length = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
      normals.insert(normals.end(), {n.x / length, n.y / length, n.z / length});
    }
  }
  std::vector<uint32_t> indices;
  const uint32_t row = uint32_t(segments) + 1;
  for (uint32_t r = 0; r < uint32_t(rings); ++r)
    for (uint32_t s = 0; s < uint32_t(segments); ++s) {
      const uint32_t a = r * row + s, b = a + row;
      indices.insert(indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  return primitive(glb, points, normals, indices, material);
}

Json material(const char* name, std::array<float, 3> colour) {
  return {{"name", name},
          {"pbrMetallicRoughness",
           {{"baseColorFactor", {colour[0], colour[1], colour[2], 1.0f}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.9}}},
          {"doubleSided", true}};
}

// The mouth mesh: primitive "inside" (a fan from the centre) and "lips" (a band between the two rings), both
// with the five vowel targets (glTF wants every primitive of a mesh to have the same targets).
Json mouth_mesh(Glb& glb, size_t inside_material, size_t lip_material) {
  const MouthVertices rest = mouth(kClosed);
  std::vector<uint32_t> fan, band;
  const uint32_t n = kMouthPoints;
  for (uint32_t k = 0; k < n; ++k) {
    fan.insert(fan.end(), {0, 1 + k, 1 + (k + 1) % n});
    const uint32_t i0 = k, i1 = (k + 1) % n, o0 = n + k, o1 = n + (k + 1) % n;
    band.insert(band.end(), {i0, o0, i1, i1, o0, o1});
  }
  Json inside = primitive(glb, inside_points(rest), forward_normals(n + 1), fan, inside_material);
  Json lips = primitive(glb, lip_points(rest), forward_normals(2 * n), band, lip_material);
  Json names = Json::array();
  for (const MouthShape& vowel : kVowels) {
    const MouthVertices shape = mouth(vowel);
    inside["targets"].push_back(
        {{"POSITION", vocalip::append_float_accessor(glb, difference(inside_points(shape), inside_points(rest)), 3, true, true)}});
    lips["targets"].push_back(
        {{"POSITION", vocalip::append_float_accessor(glb, difference(lip_points(shape), lip_points(rest)), 3, true, true)}});
    names.push_back(vowel.name);
  }
  return {{"name", "Mouth"},
          {"primitives", {inside, lips}},
          {"weights", std::vector<float>(kVowels.size(), 0.0f)},
          {"extras", {{"targetNames", names}}}};
}

// The humanoid bones three-vrm requires (VRMRequiredHumanBoneName), plus the chest and neck, as
// (bone, parent bone, translation from the parent). The hips stand 0.95 m above the ground.
struct Bone {
  const char* name;
  const char* parent;
  Vec3 offset;
};
constexpr Bone kBones[] = {
    {"hips", nullptr, {0, 0.95f, 0}},
    {"spine", "hips", {0, 0.10f, 0}},
    {"chest", "spine", {0, 0.15f, 0}},
    {"neck", "chest", {0, 0.22f, 0}},
    {"head", "neck", {0, 0.08f, 0}},
    {"leftUpperArm", "chest", {0.17f, 0.18f, 0}},
    {"leftLowerArm", "leftUpperArm", {0.28f, 0, 0}},
    {"leftHand", "leftLowerArm", {0.25f, 0, 0}},
    {"rightUpperArm", "chest", {-0.17f, 0.18f, 0}},
    {"rightLowerArm", "rightUpperArm", {-0.28f, 0, 0}},
    {"rightHand", "rightLowerArm", {-0.25f, 0, 0}},
    {"leftUpperLeg", "hips", {0.09f, -0.05f, 0}},
    {"leftLowerLeg", "leftUpperLeg", {0, -0.42f, 0}},
    {"leftFoot", "leftLowerLeg", {0, -0.40f, 0}},
    {"rightUpperLeg", "hips", {-0.09f, -0.05f, 0}},
    {"rightLowerLeg", "rightUpperLeg", {0, -0.42f, 0}},
    {"rightFoot", "rightLowerLeg", {0, -0.40f, 0}},
};

Glb head_model() {
  Glb glb;
  Json& json = glb.json;
  json["asset"] = {{"version", "2.0"}, {"generator", "vocalip make_vrm_head"}};
  json["extensionsUsed"] = {"VRMC_vrm"};
  const size_t skin = vocalip::append_element(json, "materials", material("Skin", {0.93f, 0.72f, 0.60f}));
  const size_t eye = vocalip::append_element(json, "materials", material("Eye", {0.04f, 0.04f, 0.05f}));
  const size_t inside = vocalip::append_element(json, "materials", material("MouthInside", {0.18f, 0.03f, 0.05f}));
  const size_t lips = vocalip::append_element(json, "materials", material("Lips", {0.72f, 0.25f, 0.28f}));

  Json face_primitives = Json::array();
  face_primitives.push_back(ellipsoid(glb, {0, kHeadCentreY, 0}, {kRadiusX, kRadiusY, kRadiusZ}, skin, 24, 32));
  for (float side : {1.0f, -1.0f}) {
    const Vec3 at = on_face(side * 0.033f, kHeadCentreY + 0.025f, -0.004f);
    face_primitives.push_back(ellipsoid(glb, at, {0.011f, 0.014f, 0.006f}, eye, 8, 12));
  }
  const size_t face_mesh = vocalip::append_element(json, "meshes", {{"name", "Face"}, {"primitives", face_primitives}});
  const size_t mouth = vocalip::append_element(json, "meshes", mouth_mesh(glb, inside, lips));

  Json human_bones = Json::object();
  std::map<std::string, size_t> node_of;
  for (const Bone& bone : kBones) {
    const size_t node = vocalip::append_element(
        json, "nodes", {{"name", bone.name}, {"translation", {bone.offset.x, bone.offset.y, bone.offset.z}}});
    node_of[bone.name] = node;
    human_bones[bone.name] = {{"node", node}};
    if (bone.parent) json["nodes"][node_of[bone.parent]]["children"].push_back(node);
  }
  const size_t face_node = vocalip::append_element(json, "nodes", {{"name", "Face"}, {"mesh", face_mesh}});
  const size_t mouth_node = vocalip::append_element(json, "nodes", {{"name", "Mouth"}, {"mesh", mouth}});
  json["nodes"][node_of["head"]]["children"].push_back(face_node);
  json["nodes"][node_of["head"]]["children"].push_back(mouth_node);
  json["scenes"] = {{{"name", "vocalip head"}, {"nodes", {node_of["hips"]}}}};
  json["scene"] = 0;

  Json presets = Json::object();
  for (size_t k = 0; k < kVowels.size(); ++k)
    presets[kVowels[k].name] = {{"morphTargetBinds", {{{"node", mouth_node}, {"index", k}, {"weight", 1.0}}}},
                                {"isBinary", false},
                                {"overrideBlink", "none"},
                                {"overrideLookAt", "none"},
                                {"overrideMouth", "none"}};
  json["extensions"]["VRMC_vrm"] = {
      {"specVersion", "1.0"},
      {"meta",
       {{"name", "vocalip head"},
        {"version", "1"},
        {"authors", {"vocalip"}},
        {"copyrightInformation", "Generated by vocalip's tools/make_vrm_head.cpp"},
        {"licenseUrl", "https://vrm.dev/licenses/1.0/"},
        {"avatarPermission", "everyone"},
        {"allowExcessivelyViolentUsage", false},
        {"allowExcessivelySexualUsage", false},
        {"commercialUsage", "corporation"},
        {"allowPoliticalOrReligiousUsage", false},
        {"allowAntisocialOrHateUsage", false},
        {"creditNotation", "unnecessary"},
        {"allowRedistribution", true},
        {"modification", "allowModificationRedistribution"}}},
      {"humanoid", {{"humanBones", human_bones}}},
      {"expressions", {{"preset", presets}}}};
  return glb;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_vrm_head OUTPUT.vrm\n";
    return 2;
  }
  try {
    vocalip::write_file_atomically(argv[1], vocalip::glb_bytes(head_model()));
  } catch (const vocalip::Error& error) {
    std::cerr << "make_vrm_head: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
