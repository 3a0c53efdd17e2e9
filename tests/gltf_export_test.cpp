// The glTF outputs (.vrma, --apply-to) read back by tinygltf, an independent glTF reader (and writer of the
// test models), and the errors of --apply-to: models without the morphs, files that are not glTF, corrupt
// GLBs, unwritable outputs; Japanese paths and morph names; a 10-minute line at 60 fps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <numbers>
#include <random>
#include <sstream>

#include "core/error.h"
#include "export/exporter.h"
#include "export/gltf_apply.h"
#include "export/keyframes.h"
#include "test_support.h"

// After the project's headers, so that nlohmann::json keeps its default visibility (tinygltf hides it).
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

namespace vocalip {
namespace {

using testing::TempDir;
using testing::error_of;
using testing::read_file;
using testing::run_cli;
using testing::write_file;

constexpr double kTolerance = 0.01;  // ExportOptions::keyframe_tolerance
const char* const kVowels[] = {"a", "i", "u", "e", "o"};

// Speech-like weights: every 0.2 s one vowel rises and falls, with a second of silence every 3 seconds.
Animation speech_like(double duration, double fps) {
  Animation animation;
  animation.duration = duration;
  animation.weights.fps = fps;
  animation.weights.targets = {"a", "i", "u", "e", "o"};
  const size_t frames = size_t(std::ceil(duration * fps)) + 1;
  animation.weights.weights.assign(5, std::vector<double>(frames, 0.0));
  for (size_t k = 0; k < frames; ++k) {
    const double t = double(k) / fps;
    if (std::fmod(t, 3.0) > 2.0) continue;  // the pause
    const size_t syllable = size_t(t / 0.2);
    const double phase = std::fmod(t, 0.2) / 0.2;
    animation.weights.weights[(syllable * 3) % 5][k] = 0.9 * std::pow(std::sin(std::numbers::pi * phase), 2);
  }
  return animation;
}

tinygltf::Model load(const std::string& bytes) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string error, warning;
  const bool loaded = loader.LoadBinaryFromMemory(&model, &error, &warning,
                                                  reinterpret_cast<const unsigned char*>(bytes.data()), unsigned(bytes.size()));
  EXPECT_TRUE(loaded) << error;
  EXPECT_EQ(warning, "");
  return model;
}

std::vector<float> floats(const tinygltf::Model& model, int accessor_index) {
  const tinygltf::Accessor& accessor = model.accessors.at(size_t(accessor_index));
  EXPECT_EQ(accessor.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
  const tinygltf::BufferView& view = model.bufferViews.at(size_t(accessor.bufferView));
  const size_t components = size_t(tinygltf::GetNumComponentsInType(uint32_t(accessor.type)));
  std::vector<float> values(accessor.count * components);
  const unsigned char* data = model.buffers.at(size_t(view.buffer)).data.data() + view.byteOffset + accessor.byteOffset;
  std::memcpy(values.data(), data, values.size() * sizeof(float));
  return values;
}

// Linear interpolation of keys (times, one value each `stride` floats at `offset`) at time t.
double sampled(const std::vector<float>& times, const std::vector<float>& values, size_t stride, size_t offset, double t) {
  if (t <= times.front()) return values[offset];
  for (size_t k = 1; k < times.size(); ++k)
    if (t <= times[k]) {
      const double f = (t - times[k - 1]) / (times[k] - times[k - 1]);
      return values[(k - 1) * stride + offset] + f * (values[k * stride + offset] - values[(k - 1) * stride + offset]);
    }
  return values[(times.size() - 1) * stride + offset];
}

// A model written by tinygltf: a triangle mesh "Head" with the given morph targets and a mesh "Body" with
// none, a material with an extension, nodes for both meshes.
std::string model_with_morphs(const std::vector<std::string>& morph_names) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "tinygltf (vocalip test)";
  const float positions[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  tinygltf::Buffer buffer;
  auto append = [&](const void* data, size_t bytes) {
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buffer.data.size();
    view.byteLength = bytes;
    buffer.data.insert(buffer.data.end(), static_cast<const unsigned char*>(data), static_cast<const unsigned char*>(data) + bytes);
    model.bufferViews.push_back(view);
    tinygltf::Accessor accessor;
    accessor.bufferView = int(model.bufferViews.size() - 1);
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    accessor.count = 3;
    accessor.type = TINYGLTF_TYPE_VEC3;
    accessor.minValues = {0, 0, 0};
    accessor.maxValues = {1, 1, 0};
    model.accessors.push_back(accessor);
    return int(model.accessors.size() - 1);
  };
  tinygltf::Material material;
  material.name = "Skin";
  material.extensions["KHR_materials_emissive_strength"] =
      tinygltf::Value(tinygltf::Value::Object{{"emissiveStrength", tinygltf::Value(2.5)}});
  model.materials.push_back(material);
  model.extensionsUsed = {"KHR_materials_emissive_strength"};
  for (const char* name : {"Head", "Body"}) {
    tinygltf::Primitive primitive;
    primitive.attributes["POSITION"] = append(positions, sizeof positions);
    primitive.material = 0;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Mesh mesh;
    mesh.name = name;
    if (std::string(name) == "Head") {
      std::vector<tinygltf::Value> names;
      for (const std::string& morph : morph_names) {
        float moved[] = {0, 0, 0, 0.1f, 0, 0, 0, 0.2f, 0};
        primitive.targets.push_back({{"POSITION", append(moved, sizeof moved)}});
        names.emplace_back(morph);
      }
      if (!names.empty()) mesh.extras = tinygltf::Value(tinygltf::Value::Object{{"targetNames", tinygltf::Value(names)}});
    }
    mesh.primitives.push_back(primitive);
    model.meshes.push_back(mesh);
    tinygltf::Node node;
    node.name = name;
    node.mesh = int(model.meshes.size() - 1);
    model.nodes.push_back(node);
  }
  model.buffers.push_back(buffer);
  tinygltf::Scene scene;
  scene.nodes = {0, 1};
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  std::ostringstream out;
  EXPECT_TRUE(tinygltf::TinyGLTF().WriteGltfSceneToStream(&model, out, false, true));
  return out.str();
}

TEST(VrmaExport, TinyGltfReadsTheExpressionTracksAndTheyReproduceTheWeights) {
  Animation animation = speech_like(4.0, 30);
  const std::string bytes = export_bytes(animation, export_format_for("line.vrma"));
  tinygltf::Model model = load(bytes);
  ASSERT_EQ(model.extensionsUsed, std::vector<std::string>{"VRMC_vrm_animation"});
  const tinygltf::Value& extension = model.extensions.at("VRMC_vrm_animation");
  EXPECT_EQ(extension.Get("specVersion").Get<std::string>(), "1.0");
  const tinygltf::Value& presets = extension.Get("expressions").Get("preset");
  const int hips = extension.Get("humanoid").Get("humanBones").Get("hips").Get("node").GetNumberAsInt();
  EXPECT_GT(model.nodes.at(size_t(hips)).translation.at(1), 0.5);  // a T-pose rest height
  ASSERT_EQ(model.animations.size(), 1u);
  const tinygltf::Animation& clip = model.animations[0];
  ASSERT_EQ(clip.channels.size(), 5u);
  const char* const vrm_presets[] = {"aa", "ih", "ou", "ee", "oh"};
  for (size_t n = 0; n < 5; ++n) {
    SCOPED_TRACE(vrm_presets[n]);
    ASSERT_TRUE(presets.Has(vrm_presets[n]));
    const int node = presets.Get(vrm_presets[n]).Get("node").GetNumberAsInt();
    auto channel = std::find_if(clip.channels.begin(), clip.channels.end(),
                                [&](const tinygltf::AnimationChannel& c) { return c.target_node == node; });
    ASSERT_NE(channel, clip.channels.end());
    EXPECT_EQ(channel->target_path, "translation");
    const tinygltf::AnimationSampler& sampler = clip.samplers.at(size_t(channel->sampler));
    EXPECT_EQ(sampler.interpolation, "LINEAR");
    std::vector<float> times = floats(model, sampler.input), values = floats(model, sampler.output);
    ASSERT_EQ(values.size(), times.size() * 3);
    EXPECT_EQ(times.front(), 0.0f);
    EXPECT_FLOAT_EQ(times.back(), float(animation.duration));
    EXPECT_LT(times.size(), animation.weights.frames() / 2) << "keys are reduced";
    for (size_t k = 0; k < animation.weights.frames(); ++k) {
      const double t = double(k) / animation.weights.fps;
      EXPECT_NEAR(sampled(times, values, 3, 0, t), animation.weights.weights[n][k], kTolerance + 1e-6) << "frame " << k;
      EXPECT_EQ(sampled(times, values, 3, 1, t), 0.0);
    }
  }
}

TEST(SharedKeyframes, EveryCurveIsWithinToleranceBetweenTheSharedKeys) {
  std::vector<std::vector<double>> curves(3);
  for (size_t k = 0; k < 600; ++k) {
    curves[0].push_back(std::sin(double(k) / 20));
    curves[1].push_back(k % 100 < 50 ? 0.0 : 1.0);  // steps
    curves[2].push_back(0.3);
  }
  std::vector<size_t> keys = shared_keyframes_within(curves, kTolerance);
  ASSERT_GE(keys.size(), 2u);
  EXPECT_EQ(keys.front(), 0u);
  EXPECT_EQ(keys.back(), 599u);
  EXPECT_LT(keys.size(), 300u);
  for (const std::vector<double>& curve : curves)
    for (size_t n = 1; n < keys.size(); ++n)
      for (size_t k = keys[n - 1]; k <= keys[n]; ++k) {
        const double f = double(k - keys[n - 1]) / double(keys[n] - keys[n - 1]);
        ASSERT_NEAR(curve[keys[n - 1]] + f * (curve[keys[n]] - curve[keys[n - 1]]), curve[k], kTolerance + 1e-12);
      }
  EXPECT_EQ(shared_keyframes_within({curves[0]}, kTolerance), keyframes_within(curves[0], kTolerance));
}

TEST(VrmaExport, NeedsAVowelTarget) {
  Animation animation = speech_like(1.0, 30);
  animation.weights.targets = {"smile", "b", "c", "d", "f"};
  EXPECT_NE(error_of([&] { export_bytes(animation, ExportFormat::Vrma); }).find("none of the vowel targets"),
            std::string::npos);
}

TEST(GltfApply, NamedMorphsAreAnimatedOthersHeldAtZeroAndTheModelKept) {
  const std::string original = model_with_morphs({"Blink", "あ", "い", "う", "え", "お"});
  AnimatableModel rig = animatable_model(original, "model.glb", {});
  EXPECT_EQ(rig.found_by, "morph names");
  EXPECT_EQ(rig.bindings.size(), 5u);
  Animation animation = speech_like(3.0, 60);
  tinygltf::Model model = load(animated_model_bytes(rig, animation, kTolerance));
  tinygltf::Model before = load(original);
  EXPECT_EQ(model.meshes, before.meshes);
  EXPECT_EQ(model.materials, before.materials);
  EXPECT_EQ(model.nodes, before.nodes);
  EXPECT_EQ(model.extensionsUsed, before.extensionsUsed);
  ASSERT_EQ(model.animations.size(), 1u);
  const tinygltf::Animation& clip = model.animations[0];
  EXPECT_EQ(clip.name, "vocalip");
  ASSERT_EQ(clip.channels.size(), 1u);  // the Head node only: Body has no morphs
  EXPECT_EQ(clip.channels[0].target_node, 0);
  EXPECT_EQ(clip.channels[0].target_path, "weights");
  const tinygltf::AnimationSampler& sampler = clip.samplers.at(size_t(clip.channels[0].sampler));
  std::vector<float> times = floats(model, sampler.input), values = floats(model, sampler.output);
  ASSERT_EQ(values.size(), times.size() * 6);  // every morph of the mesh, in each key
  EXPECT_FLOAT_EQ(times.back(), 3.0f);
  for (size_t k = 0; k < animation.weights.frames(); ++k) {
    const double t = double(k) / animation.weights.fps;
    EXPECT_EQ(sampled(times, values, 6, 0, t), 0.0) << "Blink stays at 0";
    for (size_t n = 0; n < 5; ++n)
      EXPECT_NEAR(sampled(times, values, 6, n + 1, t), animation.weights.weights[n][k], kTolerance + 1e-6)
          << kVowels[n] << " at frame " << k;
  }
}

TEST(GltfApply, AnimatingAnAnimatedModelAgainReplacesItsAnimation) {
  AnimatableModel rig = animatable_model(model_with_morphs({"A", "I", "U", "E", "O"}), "model.glb", {});
  const std::string once = animated_model_bytes(rig, speech_like(2.0, 30), kTolerance);
  const std::string twice = animated_model_bytes(animatable_model(once, "animated.glb", {}), speech_like(5.0, 30), kTolerance);
  tinygltf::Model model = load(twice);
  ASSERT_EQ(model.animations.size(), 1u);
  EXPECT_FLOAT_EQ(floats(model, model.animations[0].samplers.at(0).input).back(), 5.0f);
}

TEST(GltfApply, VrmExpressionsAreFoundWithTheirBindWeights) {
  // A VRM 0.x blend shape group binds 'a' to morph 1 at 50 (of 100); VRM 1.0 would win where both exist.
  Glb glb = parse_glb(model_with_morphs({"Foo", "Bar"}), "model.glb");
  glb.json["extensions"]["VRM"]["blendShapeMaster"]["blendShapeGroups"] = {
      {{"presetName", "a"}, {"binds", {{{"mesh", 0}, {"index", 1}, {"weight", 50}}}}}};
  AnimatableModel v0 = animatable_model(glb_bytes(glb), "model.vrm", {});
  ASSERT_EQ(v0.bindings.size(), 1u);
  EXPECT_EQ(v0.found_by, "VRM 0.x blend shapes");
  EXPECT_EQ(v0.bindings[0].morph, 1u);
  EXPECT_DOUBLE_EQ(v0.bindings[0].weight, 0.5);
  glb.json["extensions"]["VRMC_vrm"]["expressions"]["preset"]["aa"]["morphTargetBinds"] = {
      {{"node", 0}, {"index", 0}, {"weight", 1.0}}};
  AnimatableModel v1 = animatable_model(glb_bytes(glb), "model.vrm", {});
  ASSERT_EQ(v1.bindings.size(), 1u);
  EXPECT_EQ(v1.found_by, "VRM 1.0 expressions");
  EXPECT_EQ(v1.bindings[0].morph, 0u);
}

TEST(GltfApply, ModelWithoutTheMorphsListsTheMorphsItHas) {
  const std::string message =
      error_of([] { animatable_model(model_with_morphs({"Smile", "Blink_L", "口角"}), "face.glb", {}); });
  EXPECT_NE(message.find("face.glb"), std::string::npos) << message;
  EXPECT_NE(message.find("no morph targets for the vowels"), std::string::npos) << message;
  EXPECT_NE(message.find("'Head': Smile, Blink_L, 口角"), std::string::npos) << message;
  EXPECT_NE(message.find("--morph a=NAME"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
  EXPECT_NE(error_of([] { animatable_model(model_with_morphs({}), "rigid.glb", {}); }).find("no morph targets at all"),
            std::string::npos);
  const std::string wrong_name =
      error_of([] { animatable_model(model_with_morphs({"Smile"}), "face.glb", {{"a", "Open"}}); });
  EXPECT_NE(wrong_name.find("no morph target named 'Open' (--morph a=Open)"), std::string::npos) << wrong_name;
  EXPECT_NE(wrong_name.find("'Head': Smile"), std::string::npos) << wrong_name;
}

TEST(GltfApply, FilesThatAreNotGlbAreRefused) {
  const std::string glb = model_with_morphs({"A"});
  EXPECT_NE(error_of([] { animatable_model("RIFF....WAVEfmt ", "voice.wav", {}); }).find("'voice.wav' is not a binary glTF"),
            std::string::npos);
  EXPECT_NE(error_of([] { animatable_model("{\"asset\":{\"version\":\"2.0\"}}", "model.gltf", {}); }).find("text (JSON)"),
            std::string::npos);
  EXPECT_NE(error_of([&] { animatable_model(glb.substr(0, glb.size() / 2), "cut.glb", {}); }).find("cut short"),
            std::string::npos);
  std::string bad_json = glb;
  bad_json[20] = '[';  // the JSON chunk's first byte
  bad_json[21] = '}';
  EXPECT_NE(error_of([&] { animatable_model(bad_json, "bad.glb", {}); }).find("not a valid glTF JSON document"),
            std::string::npos);
  std::string bad_chunk = glb;
  bad_chunk[12] = '\xff';  // the JSON chunk's length now runs past the end
  bad_chunk[13] = '\xff';
  bad_chunk[14] = '\xff';
  EXPECT_NE(error_of([&] { animatable_model(bad_chunk, "bad.glb", {}); }).find("corrupt"), std::string::npos);
  Glb external = parse_glb(glb, "model.glb");
  external.json["buffers"][0]["uri"] = "model.bin";
  EXPECT_NE(error_of([&] { animatable_model(glb_bytes(external), "split.glb", {}); }).find("outside the GLB"),
            std::string::npos);
  Glb version_one = parse_glb(glb, "model.glb");
  version_one.json["asset"]["version"] = "1.0";
  EXPECT_NE(error_of([&] { animatable_model(glb_bytes(version_one), "old.glb", {}); }).find("not a glTF 2.0 asset"),
            std::string::npos);
}

TEST(GltfApply, DamagedModelsGiveErrorsNotCrashes) {
  // Byte flips, cut files and JSON with wrong types, each either read (and animated) or refused with Error.
  const std::string glb = model_with_morphs({"A", "I", "U", "E", "O"});
  const Animation animation = speech_like(1.0, 30);
  std::mt19937 random(5);
  size_t refused = 0, cases = 0;
  auto attempt = [&](const std::string& bytes) {
    ++cases;
    try {
      AnimatableModel rig = animatable_model(bytes, "damaged.glb", {});
      animated_model_bytes(rig, animation, kTolerance);
    } catch (const Error&) {
      ++refused;
    }
  };
  for (int n = 0; n < 3000; ++n) {
    std::string bytes = glb;
    for (int flips = 1 + int(random() % 4); flips > 0; --flips) bytes[random() % bytes.size()] = char(random());
    attempt(bytes);
    attempt(glb.substr(0, random() % glb.size()));
  }
  Glb parsed = parse_glb(glb, "model.glb");
  for (const char* key : {"buffers", "bufferViews", "accessors", "meshes", "nodes", "animations", "extensions"})
    for (const nlohmann::ordered_json& wrong : {nlohmann::ordered_json(7), nlohmann::ordered_json("x"),
                                                nlohmann::ordered_json::array({7}), nlohmann::ordered_json::object()}) {
      Glb changed = parsed;
      changed.json[key] = wrong;
      attempt(glb_bytes(changed));
    }
  EXPECT_GT(refused, cases / 4) << "most damage is noticed";
}

TEST(GltfApplyCli, JapanesePathsAndMorphNames) {
  TempDir dir;
  write_file(dir / "モデル.glb", model_with_morphs({"口_あ", "口_い", "口_う", "口_え", "口_お"}));
  const std::string line = "animate --text 'Hello there, how are you?' --quiet ";
  // Unknown names: the error lists them.
  testing::CommandResult refused = run_cli(line + "--apply-to '" + (dir / "モデル.glb").string() + "' -o '" +
                                           (dir / "動く.glb").string() + "'");
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.err.find("'Head': 口_あ, 口_い, 口_う, 口_え, 口_お"), std::string::npos) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "動く.glb"));
  // Named by hand.
  testing::CommandResult done = run_cli(line + "--apply-to '" + (dir / "モデル.glb").string() +
                                        "' --morph a=口_あ --morph i=口_い --morph u=口_う --morph e=口_え --morph o=口_お -o '" +
                                        (dir / "動く.glb").string() + "'");
  ASSERT_EQ(done.exit_code, 0) << done.err;
  tinygltf::Model model = load(read_file(dir / "動く.glb"));
  ASSERT_EQ(model.animations.size(), 1u);
  const tinygltf::AnimationSampler& sampler = model.animations[0].samplers.at(0);
  std::vector<float> values = floats(model, sampler.output);
  EXPECT_GT(*std::max_element(values.begin(), values.end()), 0.3f) << "the mouth opens";
  EXPECT_EQ(values.size(), floats(model, sampler.input).size() * 5);
}

TEST(GltfApplyCli, BadOutputsAndOptionsAreOneLineErrors) {
  TempDir dir;
  write_file(dir / "model.glb", model_with_morphs({"A", "I", "U", "E", "O"}));
  const std::string line = "animate --text 'Hello there' --quiet --apply-to '" + (dir / "model.glb").string() + "' ";
  struct Case {
    std::string args, error;
  };
  const Case cases[] = {
      {"-o '" + (dir / "missing" / "out.glb").string() + "'", "does not exist"},
      {"-o '" + (dir / "model.glb" / "out.glb").string() + "'", "does not exist"},  // under a file
      {"-o '" + (dir / "folder.glb").string() + "'", "cannot write"},
      {"-o '" + (dir / "out.json").string() + "'", "give a .glb or .vrm file name"},
      {"--format json -o '" + (dir / "out.glb").string() + "'", "takes no --format"},
      {"--morph a -o '" + (dir / "out.glb").string() + "'", "must be TARGET=NAME"},
  };
  std::filesystem::create_directory(dir / "folder.glb");
  for (const Case& c : cases) {
    testing::CommandResult result = run_cli(line + c.args);
    EXPECT_NE(result.exit_code, 0) << c.args;
    EXPECT_TRUE(result.err.starts_with("vocalip: ")) << result.err;
    EXPECT_NE(result.err.find(c.error), std::string::npos) << c.args << ": " << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  }
  testing::CommandResult no_model = run_cli("animate --text 'Hello' --morph a=A -o '" + (dir / "out.glb").string() + "'");
  EXPECT_NE(no_model.err.find("give --apply-to MODEL"), std::string::npos) << no_model.err;
}

TEST(GltfExport, TenMinutesAtSixtyFramesStayValidAndSmall) {
  Animation animation = speech_like(600.0, 60);
  const size_t frames = animation.weights.frames();
  const std::string vrma = export_bytes(animation, ExportFormat::Vrma);
  tinygltf::Model model = load(vrma);
  ASSERT_EQ(model.animations.size(), 1u);
  size_t keys = 0;
  for (const tinygltf::AnimationSampler& sampler : model.animations[0].samplers) {
    std::vector<float> times = floats(model, sampler.input);
    EXPECT_FLOAT_EQ(times.back(), 600.0f);
    EXPECT_TRUE(std::is_sorted(times.begin(), times.end()));
    keys += times.size();
  }
  // Unreduced, five tracks of (time + vec3) floats would be 16 bytes a frame each.
  EXPECT_LT(vrma.size(), frames * 5 * 16 / 2) << keys << " keys";
  AnimatableModel rig = animatable_model(model_with_morphs({"A", "I", "U", "E", "O"}), "model.glb", {});
  const std::string animated = animated_model_bytes(rig, animation, kTolerance);
  tinygltf::Model applied = load(animated);
  ASSERT_EQ(applied.animations.size(), 1u);
  // Unreduced: a time and five weights a frame.
  EXPECT_LT(animated.size(), frames * (1 + 5) * 4 * 3 / 4);
  std::cout << "10 min at 60 fps (" << frames << " frames): .vrma " << vrma.size() << " bytes, " << keys
            << " keys in 5 tracks; --apply-to adds " << animated.size() - rig.glb.bin.size() << " bytes\n";
}

}  // namespace
}  // namespace vocalip
