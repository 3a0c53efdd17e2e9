#include "export/exporter.h"

#include <gtest/gtest.h>
#include <iconv.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "export/keyframes.h"
#include "export/mouth_cues.h"
#include "labels/labels.h"
#include "test_support.h"

namespace vocalip {
namespace {

using testing::TempDir;
using Json = nlohmann::json;

// --- Hand-made animations: a timeline, weights that rise and fall over each vowel, the lips they show. ---

struct TargetShapeForTest {
  const char* name;
  double width;
  double height;
};
// Roughly the five Japanese vowels' lips (model units): a open, i spread, u rounded, e half open, o round.
constexpr TargetShapeForTest kShapes[] = {{"a", 0.1, 1.0}, {"i", 0.6, 0.3}, {"u", -0.7, 0.35},
                                          {"e", 0.4, 0.6}, {"o", -0.5, 0.7}};

// A raised cosine over [start - 0.06, end + 0.06], 1 in the middle of the segment.
double bump(double t, double start, double end) {
  double from = start - 0.06, to = end + 0.06;
  if (t <= from || t >= to) return 0;
  return 0.5 - 0.5 * std::cos(2 * std::numbers::pi * (t - from) / (to - from));
}

// Builds weights (at fps) and lips (at 100 Hz, another rate than the weights on purpose) for a timeline
// whose vowels name their target in `vowel_targets` (phone -> target).
Animation animate(Timeline timeline, double duration, double fps, const std::map<std::string, std::string>& vowel_targets,
                  const std::vector<std::string>& extra_targets = {}) {
  Animation animation;
  animation.timeline = std::move(timeline);
  animation.duration = duration;
  WeightTrack& track = animation.weights;
  track.fps = fps;
  for (const auto& shape : kShapes) track.targets.push_back(shape.name);
  for (const auto& extra : extra_targets) track.targets.push_back(extra);
  const std::vector<PhoneSegment>& segments = animation.timeline.segments;
  auto weight = [&](size_t n, double t) {
    double w = 0;
    // Bumps reach 0.06 s beyond their segment: only the segments around t can contribute.
    auto first = std::lower_bound(segments.begin(), segments.end(), t - 0.06,
                                  [](const PhoneSegment& segment, double time) { return segment.end <= time; });
    for (auto segment = first; segment != segments.end() && segment->start < t + 0.06; ++segment) {
      auto target = vowel_targets.find(segment->phone);
      if (target != vowel_targets.end() && target->second == track.targets[n])
        w = std::max(w, bump(t, segment->start, segment->end));
    }
    return w;
  };
  const size_t frames = size_t(std::floor(duration * fps)) + 1;
  track.weights.assign(track.targets.size(), std::vector<double>(frames));
  for (size_t n = 0; n < track.targets.size(); ++n)
    for (size_t k = 0; k < frames; ++k) track.weights[n][k] = weight(n, double(k) / fps);
  animation.lip = {0, 100, {}};
  for (size_t k = 0; k <= size_t(duration * 100); ++k) {
    LipSample sample;
    for (size_t n = 0; n < 5; ++n) {
      sample.width += kShapes[n].width * weight(n, k / 100.0);
      sample.height += kShapes[n].height * weight(n, k / 100.0);
    }
    animation.lip.samples.push_back(sample);
  }
  return animation;
}

const std::map<std::string, std::string> kEnglishVowels = {{"AA", "a"}, {"IY", "i"}, {"UW", "u"},
                                                           {"EH", "e"}, {"AO", "o"}};

// "ma, fee, lou": a closure, a wide vowel, f, a spread vowel, l, a rounded vowel, pauses around.
Animation english_animation(double fps = 60) {
  Timeline timeline;
  timeline.language = Language::English;
  timeline.segments = {{0.00, 0.30, "sil", ""}, {0.30, 0.38, "M", "ma"},  {0.38, 0.62, "AA", "ma"},
                       {0.62, 0.70, "F", "fee"}, {0.70, 0.90, "IY", "fee"}, {0.90, 1.02, "L", "lou"},
                       {1.02, 1.25, "UW", "lou"}, {1.25, 1.60, "sil", ""}};
  return animate(timeline, 1.6, fps, kEnglishVowels);
}

// The test's own reading of a track: linear between frames, ends held.
double track_value(const WeightTrack& track, size_t target, double t) {
  const auto& w = track.weights[target];
  double position = std::clamp(t * track.fps, 0.0, double(w.size() - 1));
  size_t i = std::min(size_t(position), w.size() - 1), j = std::min(i + 1, w.size() - 1);
  return w[i] + (position - double(i)) * (w[j] - w[i]);
}

// Linear interpolation through keys (time, value), ends held.
double interpolate(const std::vector<std::pair<double, double>>& keys, double t) {
  if (t <= keys.front().first) return keys.front().second;
  for (size_t i = 1; i < keys.size(); ++i)
    if (t <= keys[i].first) {
      auto [t0, v0] = keys[i - 1];
      auto [t1, v1] = keys[i];
      return t1 == t0 ? v1 : v0 + (t - t0) / (t1 - t0) * (v1 - v0);
    }
  return keys.back().second;
}

using ::vocalip::testing::error_of;

// --- An independent VMD reader, from the format description (Vocaloid Motion Data 0002). ---

std::string utf8_from_shift_jis(std::string bytes) {
  bytes = bytes.substr(0, bytes.find('\0'));
  iconv_t converter = iconv_open("UTF-8", "SHIFT_JIS");
  std::string out(bytes.size() * 3 + 4, '\0');
  char* in = bytes.data();
  size_t in_left = bytes.size(), out_left = out.size();
  char* out_pointer = out.data();
  size_t result = iconv(converter, &in, &in_left, &out_pointer, &out_left);
  iconv_close(converter);
  if (result == size_t(-1)) return "<not Shift-JIS>";
  out.resize(out.size() - out_left);
  return out;
}

struct VmdMorphKey {
  std::string name;  // UTF-8
  uint32_t frame = 0;
  float weight = 0;
};

struct VmdFile {
  std::string signature;
  std::string model_name;
  uint32_t bone_keys = 0;
  std::vector<VmdMorphKey> morph_keys;
  uint32_t camera_keys = 0, light_keys = 0, shadow_keys = 0;
  bool has_ik_section = false;
  uint32_t ik_keys = 0;
};

class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  std::string take(size_t n) {
    if (position_ + n > bytes_.size()) throw std::runtime_error("VMD ends early at byte " + std::to_string(position_));
    std::string out = bytes_.substr(position_, n);
    position_ += n;
    return out;
  }
  uint32_t u32() {
    std::string b = take(4);
    return uint32_t(uint8_t(b[0])) | uint32_t(uint8_t(b[1])) << 8 | uint32_t(uint8_t(b[2])) << 16 |
           uint32_t(uint8_t(b[3])) << 24;
  }
  float f32() {
    uint32_t bits = u32();
    float value;
    std::memcpy(&value, &bits, 4);
    return value;
  }
  size_t left() const { return bytes_.size() - position_; }

 private:
  const std::string& bytes_;
  size_t position_ = 0;
};

VmdFile read_vmd(const std::string& bytes) {
  ByteReader in(bytes);
  VmdFile vmd;
  std::string signature = in.take(30);
  vmd.signature = signature.substr(0, signature.find('\0'));
  vmd.model_name = utf8_from_shift_jis(in.take(20));
  vmd.bone_keys = in.u32();
  in.take(size_t(vmd.bone_keys) * 111);  // name 15, frame 4, position 12, rotation 16, interpolation 64
  uint32_t morphs = in.u32();
  for (uint32_t i = 0; i < morphs; ++i) {
    VmdMorphKey key;
    key.name = utf8_from_shift_jis(in.take(15));
    key.frame = in.u32();
    key.weight = in.f32();
    vmd.morph_keys.push_back(key);
  }
  vmd.camera_keys = in.u32();
  in.take(size_t(vmd.camera_keys) * 61);
  vmd.light_keys = in.u32();
  in.take(size_t(vmd.light_keys) * 28);
  vmd.shadow_keys = in.u32();
  in.take(size_t(vmd.shadow_keys) * 9);
  if (in.left() > 0) {  // the IK / visibility section is optional
    vmd.has_ik_section = true;
    vmd.ik_keys = in.u32();
  }
  if (in.left() != 0) throw std::runtime_error("bytes after the last VMD section");
  return vmd;
}

std::map<std::string, std::vector<std::pair<double, double>>> keys_by_morph(const VmdFile& vmd) {
  std::map<std::string, std::vector<std::pair<double, double>>> keys;
  for (const VmdMorphKey& key : vmd.morph_keys) keys[key.name].push_back({double(key.frame), double(key.weight)});
  return keys;
}

// --- Format selection ---

TEST(ExportFormat, ComesFromTheExtensionAnyCase) {
  EXPECT_EQ(export_format_for("out.json"), ExportFormat::Json);
  EXPECT_EQ(export_format_for("OUT.JSON"), ExportFormat::Json);
  EXPECT_EQ(export_format_for("dir/take 1.csv"), ExportFormat::Csv);
  EXPECT_EQ(export_format_for("lips.vmd"), ExportFormat::Vmd);
  EXPECT_EQ(export_format_for("mouth.motion3.json"), ExportFormat::Live2dMotion);
  EXPECT_EQ(export_format_for("Mouth.Motion3.Json"), ExportFormat::Live2dMotion);
  EXPECT_EQ(export_format_for("a.lab"), ExportFormat::Lab);
  EXPECT_EQ(export_format_for("a.TextGrid"), ExportFormat::TextGrid);
  EXPECT_EQ(export_format_for("a.textgrid"), ExportFormat::TextGrid);
  EXPECT_EQ(export_format_for("口パク.vmd"), ExportFormat::Vmd);
}

TEST(ExportFormat, ANameOverridesTheExtension) {
  EXPECT_EQ(export_format_for("cues.json", "rhubarb-json"), ExportFormat::RhubarbJson);
  EXPECT_EQ(export_format_for("cues.txt", "Rhubarb-TSV"), ExportFormat::RhubarbTsv);
  EXPECT_EQ(export_format_for("x", "live2d"), ExportFormat::Live2dMotion);
  for (ExportFormat format : {ExportFormat::Json, ExportFormat::Csv, ExportFormat::Vmd, ExportFormat::Live2dMotion,
                              ExportFormat::RhubarbJson, ExportFormat::RhubarbTsv, ExportFormat::Lab,
                              ExportFormat::TextGrid})
    EXPECT_EQ(export_format_for("any", export_format_name(format)), format);
}

TEST(ExportFormat, UnknownExtensionOrNameSaysWhatIsSupported) {
  std::string message = error_of([] { export_format_for("out.mp4"); });
  for (const char* fragment : {"out.mp4", ".vmd", ".motion3.json", ".csv", ".TextGrid", "rhubarb-json"})
    EXPECT_NE(message.find(fragment), std::string::npos) << message;
  message = error_of([] { export_format_for("out.json", "rhubarb"); });
  EXPECT_NE(message.find("'rhubarb'"), std::string::npos) << message;
  EXPECT_NE(message.find("rhubarb-tsv"), std::string::npos) << message;
  EXPECT_FALSE(error_of([] { export_format_for("no_extension"); }).empty());
}

// --- Keyframe reduction ---

TEST(Keyframes, KeepOnlyWhatLinearInterpolationNeeds) {
  EXPECT_EQ(keyframes_within({}, 0.01), std::vector<size_t>{});
  EXPECT_EQ(keyframes_within({0.5}, 0.01), std::vector<size_t>{0});
  EXPECT_EQ(keyframes_within(std::vector<double>(100, 0.0), 0.01), (std::vector<size_t>{0, 99}));
  std::vector<double> ramp, triangle;  // whole numbers: exact slopes, so that even tolerance 0 merges lines
  for (int k = 0; k <= 20; ++k) ramp.push_back(3 * k), triangle.push_back(10 - std::abs(k - 10));
  EXPECT_EQ(keyframes_within(ramp, 0.001), (std::vector<size_t>{0, 20}));
  EXPECT_EQ(keyframes_within(triangle, 0.001), (std::vector<size_t>{0, 10, 20}));
  EXPECT_EQ(keyframes_within(triangle, 0).size(), 3u);
  EXPECT_EQ(keyframes_within(triangle, 10).size(), 2u);  // a flat line at 0 is within 10 of the peak
}

TEST(Keyframes, ReproduceTheCurveWithinTheTolerance) {
  std::vector<double> curve;
  for (int k = 0; k < 2000; ++k) curve.push_back(0.5 + 0.4 * std::sin(k * 0.05) * std::cos(k * 0.013));
  for (double tolerance : {0.001, 0.01, 0.05}) {
    std::vector<size_t> kept = keyframes_within(curve, tolerance);
    ASSERT_EQ(kept.front(), 0u);
    ASSERT_EQ(kept.back(), curve.size() - 1);
    std::vector<std::pair<double, double>> keys;
    for (size_t k : kept) keys.push_back({double(k), curve[k]});
    for (size_t k = 0; k < curve.size(); ++k) ASSERT_NEAR(interpolate(keys, double(k)), curve[k], tolerance) << k;
    if (tolerance >= 0.01) EXPECT_LT(kept.size(), curve.size() / 4) << tolerance;
  }
}

// --- JSON and CSV ---

TEST(AnimationJson, IsColumnarWithOneValueAFrame) {
  Animation animation = english_animation(60);
  Json document = Json::parse(export_bytes(animation, ExportFormat::Json));
  EXPECT_EQ(document["version"], 1);
  EXPECT_EQ(document["fps"], 60.0);
  EXPECT_DOUBLE_EQ(document["duration"].get<double>(), 1.6);
  EXPECT_EQ(document["targets"], Json({"a", "i", "u", "e", "o"}));
  const size_t frames = animation.weights.frames();
  ASSERT_EQ(frames, 97u);
  for (size_t n = 0; n < 5; ++n) {
    const Json& weights = document["weights"][animation.weights.targets[n]];
    ASSERT_EQ(weights.size(), frames);
    for (size_t k = 0; k < frames; ++k) ASSERT_NEAR(weights[k].get<double>(), animation.weights.weights[n][k], 0.5e-4);
  }
  ASSERT_EQ(document["lip"]["width"].size(), frames);
  ASSERT_EQ(document["lip"]["height"].size(), frames);
  for (size_t k = 0; k < frames; ++k)
    ASSERT_NEAR(document["lip"]["height"][k].get<double>(), animation.lip.at(k / 60.0).height, 0.5e-4) << k;
  const Json& phonemes = document["phonemes"];
  ASSERT_EQ(phonemes.size(), animation.timeline.segments.size());
  EXPECT_EQ(phonemes[1], Json({{"start", 0.3}, {"end", 0.38}, {"phone", "M"}, {"group", "bilabial"}}));
  EXPECT_EQ(phonemes[2]["group"], "a");
}

TEST(AnimationJson, RoundsValuesToKeepFilesSmall) {
  Animation animation = english_animation(60);
  animation.weights.weights[0][10] = 0.123456789;
  std::string text = export_bytes(animation, ExportFormat::Json);
  EXPECT_NE(text.find("0.1235"), std::string::npos);
  EXPECT_EQ(text.find("0.12345"), std::string::npos);
  std::string values = text.substr(text.find("\"weights\""), text.find("\"phonemes\"") - text.find("\"weights\""));
  EXPECT_FALSE(std::regex_search(values, std::regex(R"(\d\.\d{5})"))) << "more than 4 decimals";
}

TEST(AnimationCsv, HasAHeaderAndOneRowAFrame) {
  Animation animation = english_animation(30);
  std::string text = export_bytes(animation, ExportFormat::Csv);
  std::istringstream lines(text);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "time,a,i,u,e,o,width,height");
  size_t rows = 0;
  while (std::getline(lines, line)) {
    std::vector<double> fields;
    std::stringstream row(line);
    for (std::string field; std::getline(row, field, ',');) fields.push_back(std::stod(field));
    ASSERT_EQ(fields.size(), 8u) << line;
    EXPECT_NEAR(fields[0], rows / 30.0, 1e-6);
    EXPECT_NEAR(fields[1], animation.weights.weights[0][rows], 0.5e-4);
    EXPECT_NEAR(fields[7], animation.lip.at(rows / 30.0).height, 0.5e-4);
    ++rows;
  }
  EXPECT_EQ(rows, animation.weights.frames());
}

TEST(AnimationCsv, ExtraTargetsFollowTheDocumentedColumns) {
  Timeline timeline = english_animation().timeline;
  Animation animation = animate(timeline, 1.6, 30, kEnglishVowels, {"closed"});
  animation.weights.weights[5].assign(animation.weights.frames(), 0.25);
  std::string text = export_bytes(animation, ExportFormat::Csv);
  EXPECT_TRUE(text.starts_with("time,a,i,u,e,o,width,height,closed\n")) << text.substr(0, 80);
  EXPECT_NE(text.find(",0.25\n"), std::string::npos);
  Json document = Json::parse(export_bytes(animation, ExportFormat::Json));
  EXPECT_EQ(document["targets"].back(), "closed");
  EXPECT_EQ(document["weights"]["closed"].size(), animation.weights.frames());
}

// --- VMD ---

TEST(Vmd, ReadsBackWithTheDefaultMorphsAt30Fps) {
  Animation animation = english_animation(60);  // resampled from 60 to MMD's 30 fps
  VmdFile vmd = read_vmd(export_bytes(animation, ExportFormat::Vmd));
  EXPECT_EQ(vmd.signature, "Vocaloid Motion Data 0002");
  EXPECT_EQ(vmd.model_name, "vocalip");
  EXPECT_EQ(vmd.bone_keys, 0u);
  EXPECT_EQ(vmd.camera_keys, 0u);
  EXPECT_EQ(vmd.light_keys, 0u);
  EXPECT_EQ(vmd.shadow_keys, 0u);
  EXPECT_EQ(vmd.ik_keys, 0u);
  auto keys = keys_by_morph(vmd);
  const std::map<std::string, size_t> morphs = {{"あ", 0}, {"い", 1}, {"う", 2}, {"え", 3}, {"お", 4}};
  ASSERT_EQ(keys.size(), 5u);
  const uint32_t last_frame = 48;  // 1.6 s at 30 fps
  for (const auto& [morph, target] : morphs) {
    ASSERT_TRUE(keys.count(morph)) << morph;
    const auto& morph_keys = keys[morph];
    EXPECT_EQ(morph_keys.front().first, 0);
    EXPECT_EQ(morph_keys.back().first, last_frame);
    for (size_t i = 1; i < morph_keys.size(); ++i) EXPECT_LT(morph_keys[i - 1].first, morph_keys[i].first);
    for (uint32_t frame = 0; frame <= last_frame; ++frame)
      ASSERT_NEAR(interpolate(morph_keys, frame), track_value(animation.weights, target, frame / 30.0), 0.01)
          << morph << " frame " << frame;
  }
  // Silent targets need only their two end keys; the reduction keeps far fewer than a key a frame.
  EXPECT_EQ(keys["え"].size(), 2u);
  EXPECT_EQ(keys["え"].front().second, 0.0f);
  EXPECT_LT(vmd.morph_keys.size(), 5u * (last_frame + 1) / 3);
}

TEST(Vmd, WritesConfiguredJapaneseMorphAndModelNames) {
  Animation animation = english_animation(30);
  ExportOptions options;
  options.vmd_morph_names = {{"a", "口あ"}, {"o", "おー"}};
  options.vmd_model_name = "初音ミク";
  VmdFile vmd = read_vmd(export_bytes(animation, ExportFormat::Vmd, options));
  EXPECT_EQ(vmd.model_name, "初音ミク");
  auto keys = keys_by_morph(vmd);
  EXPECT_TRUE(keys.count("口あ"));
  EXPECT_TRUE(keys.count("おー"));
  EXPECT_TRUE(keys.count("い"));
  EXPECT_FALSE(keys.count("あ"));
  for (uint32_t frame = 0; frame <= 48; ++frame)
    ASSERT_NEAR(interpolate(keys["口あ"], frame), track_value(animation.weights, 0, frame / 30.0), 0.01);
}

TEST(Vmd, ExtraTargetsAreWrittenOnlyWhenNamed) {
  Animation animation = animate(english_animation().timeline, 1.6, 30, kEnglishVowels, {"closed"});
  EXPECT_EQ(keys_by_morph(read_vmd(export_bytes(animation, ExportFormat::Vmd))).size(), 5u);
  ExportOptions options;
  options.vmd_morph_names = {{"closed", "ん"}};
  EXPECT_TRUE(keys_by_morph(read_vmd(export_bytes(animation, ExportFormat::Vmd, options))).count("ん"));
}

TEST(Vmd, NamesItCannotWriteAreClearErrors) {
  Animation animation = english_animation(30);
  auto error_for = [&](std::map<std::string, std::string> names) {
    ExportOptions options;
    options.vmd_morph_names = std::move(names);
    return error_of([&] { export_bytes(animation, ExportFormat::Vmd, options); });
  };
  std::string message = error_for({{"a", "😀"}});
  EXPECT_NE(message.find("Shift-JIS"), std::string::npos) << message;
  EXPECT_NE(message.find("😀"), std::string::npos) << message;
  message = error_for({{"a", "あいうえおかきくけ"}});  // 18 bytes in Shift-JIS
  EXPECT_NE(message.find("18 bytes"), std::string::npos) << message;
  EXPECT_NE(message.find("15"), std::string::npos) << message;
  EXPECT_TRUE(error_for({{"a", "あいうえおかき"}}).empty()) << "14 bytes fit";
  message = error_for({{"x", "あ"}});
  EXPECT_NE(message.find("'x'"), std::string::npos) << message;
  EXPECT_NE(message.find("'a', 'i', 'u', 'e', 'o'"), std::string::npos) << message;
  message = error_for({{"i", "あ"}});  // あ is already a's
  EXPECT_NE(message.find("both"), std::string::npos) << message;
}

// --- Rhubarb ---

const std::string kRhubarbShapes = "ABCDEFGHX";

char shape_at(const std::vector<MouthCue>& cues, double t) {
  for (const MouthCue& cue : cues)
    if (t >= cue.start && t < cue.end) return cue.shape;
  return '?';
}

TEST(MouthCues, FollowThePhonesAndTheOpening) {
  std::vector<MouthCue> cues = mouth_cues(english_animation(60));
  EXPECT_EQ(shape_at(cues, 0.10), 'X');  // pause
  EXPECT_EQ(shape_at(cues, 0.34), 'A');  // M: lips closed
  EXPECT_EQ(shape_at(cues, 0.50), 'D');  // AA at its widest
  EXPECT_EQ(shape_at(cues, 0.66), 'G');  // F: teeth on lip
  EXPECT_EQ(shape_at(cues, 0.80), 'B');  // IY
  EXPECT_EQ(shape_at(cues, 0.96), 'H');  // L: tongue
  EXPECT_EQ(shape_at(cues, 1.14), 'F');  // UW: puckered
  EXPECT_EQ(shape_at(cues, 1.50), 'X');
}

TEST(MouthCues, AreContiguousWholeCentisecondsWithoutFlicker) {
  for (double fps : {24.0, 30.0, 60.0}) {
    std::vector<MouthCue> cues = mouth_cues(english_animation(fps));
    ASSERT_FALSE(cues.empty());
    EXPECT_EQ(cues.front().start, 0);
    EXPECT_EQ(cues.front().shape, 'X');
    EXPECT_DOUBLE_EQ(cues.back().end, 1.6);
    EXPECT_EQ(cues.back().shape, 'X');
    for (size_t i = 0; i < cues.size(); ++i) {
      EXPECT_NE(kRhubarbShapes.find(cues[i].shape), std::string::npos);
      EXPECT_NEAR(cues[i].start * 100, std::round(cues[i].start * 100), 1e-9);
      if (i > 0) {
        EXPECT_EQ(cues[i].start, cues[i - 1].end) << i;
        EXPECT_NE(cues[i].shape, cues[i - 1].shape) << i;
      }
      if (i > 0 && i + 1 < cues.size() && cues[i].shape != 'A')
        EXPECT_GE(cues[i].end - cues[i].start, kMinimumCueSeconds - 1e-9) << fps << " cue " << i;
    }
  }
}

TEST(MouthCues, AShortClosureStillShowsLongEnoughToSee) {
  Timeline timeline;
  timeline.segments = {{0, 0.2, "sil", ""}, {0.2, 0.6, "AA", "ama"}, {0.6, 0.63, "M", "ama"},
                       {0.63, 1.0, "AA", "ama"}, {1.0, 1.4, "sil", ""}};
  std::vector<MouthCue> cues = mouth_cues(animate(timeline, 1.4, 30, kEnglishVowels));
  auto closure = std::find_if(cues.begin(), cues.end(), [](const MouthCue& cue) { return cue.shape == 'A'; });
  ASSERT_NE(closure, cues.end());
  EXPECT_NEAR(closure->end - closure->start, kMinimumCueSeconds, 1e-9);  // 3 cs, lengthened into the vowels
  EXPECT_LE(closure->start, 0.6 + 1e-9);
  EXPECT_GE(closure->end, 0.63 - 1e-9);
  EXPECT_EQ(std::count_if(cues.begin(), cues.end(), [](const MouthCue& cue) { return cue.shape == 'A'; }), 1);
}

TEST(MouthCues, AShortCueAfterAClosureGoesToTheVowelNotTheClosure) {
  Timeline timeline;
  timeline.segments = {{0, 0.3, "sil", ""},     {0.3, 0.4, "M", "mka"}, {0.4, 0.44, "K", "mka"},
                       {0.44, 0.8, "AA", "mka"}, {0.8, 1.2, "sil", ""}};
  std::vector<MouthCue> cues = mouth_cues(animate(timeline, 1.2, 30, kEnglishVowels));
  auto closure = std::find_if(cues.begin(), cues.end(), [](const MouthCue& cue) { return cue.shape == 'A'; });
  ASSERT_NE(closure, cues.end());
  ASSERT_NE(closure + 1, cues.end());
  EXPECT_NEAR(closure->end, 0.40, 1e-9);  // the 4 cs of K went to the opening vowel
  EXPECT_EQ((closure + 1)->shape, 'C');
}

TEST(MouthCues, JapaneseGeminateClosureTakesTheNextConsonantsShape) {
  Timeline timeline;
  timeline.language = Language::Japanese;
  timeline.segments = {{0, 0.2, "sil", ""},     {0.2, 0.4, "a", "appa"}, {0.4, 0.52, "cl", "appa"},
                       {0.52, 0.58, "p", "appa"}, {0.58, 0.8, "a", "appa"}, {0.8, 1.1, "sil", ""}};
  std::vector<MouthCue> cues = mouth_cues(animate(timeline, 1.1, 30, {{"a", "a"}}));
  EXPECT_EQ(shape_at(cues, 0.46), 'A');
  EXPECT_EQ(shape_at(cues, 0.30), 'D');
}

TEST(MouthCues, ATinyDurationIsOneEmptyIdleCue) {
  Animation animation = english_animation(30);
  animation.duration = 0.004;
  EXPECT_EQ(mouth_cues(animation), (std::vector<MouthCue>{{0, 0, 'X'}}));
}

TEST(RhubarbJson, MatchesRhubarbsSchemaAndLayout) {
  Animation animation = english_animation(60);
  ExportOptions options;
  options.sound_file = "/home/user/声/hello \"take\".wav";
  std::string text = export_bytes(animation, ExportFormat::RhubarbJson, options);
  Json document = Json::parse(text);
  ASSERT_EQ(document.size(), 2u);
  EXPECT_EQ(document["metadata"]["soundFile"], options.sound_file);
  EXPECT_TRUE(document["metadata"]["duration"].is_number());
  EXPECT_DOUBLE_EQ(document["metadata"]["duration"].get<double>(), 1.6);
  const Json& cues = document["mouthCues"];
  ASSERT_TRUE(cues.is_array());
  ASSERT_GT(cues.size(), 5u);
  for (size_t i = 0; i < cues.size(); ++i) {
    ASSERT_EQ(cues[i].size(), 3u);
    ASSERT_TRUE(cues[i]["start"].is_number() && cues[i]["end"].is_number() && cues[i]["value"].is_string());
    std::string value = cues[i]["value"];
    ASSERT_EQ(value.size(), 1u);
    EXPECT_NE(kRhubarbShapes.find(value), std::string::npos);
    EXPECT_LT(cues[i]["start"].get<double>(), cues[i]["end"].get<double>());
    if (i > 0) EXPECT_EQ(cues[i]["start"], cues[i - 1]["end"]);
  }
  EXPECT_EQ(cues.front()["start"], 0.0);
  EXPECT_EQ(cues.front()["value"], "X");
  EXPECT_EQ(cues.back()["value"], "X");
  EXPECT_EQ(cues.back()["end"], 1.6);
  // Rhubarb's layout: two-decimal times, one cue a line.
  EXPECT_TRUE(text.starts_with("{\n  \"metadata\": {\n    \"soundFile\": \"")) << text;
  EXPECT_NE(text.find("\n    \"duration\": 1.60\n  },\n  \"mouthCues\": [\n"), std::string::npos) << text;
  EXPECT_NE(text.find("    { \"start\": 0.00, \"end\": 0."), std::string::npos) << text;
  std::regex cue_line(R"(    \{ "start": \d+\.\d\d, "end": \d+\.\d\d, "value": "[A-HX]" \},?)");
  std::istringstream lines(text);
  size_t cue_lines = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.find("\"start\"") == std::string::npos) continue;
    EXPECT_TRUE(std::regex_match(line, cue_line)) << line;
    ++cue_lines;
  }
  EXPECT_EQ(cue_lines, cues.size());
}

TEST(RhubarbTsv, StartTimesThenTheEndAtRest) {
  Animation animation = english_animation(30);
  animation.duration = 1.609;  // Rhubarb truncates the end to centiseconds
  std::string text = export_bytes(animation, ExportFormat::RhubarbTsv);
  std::vector<MouthCue> cues = mouth_cues(animation);
  std::istringstream lines(text);
  std::vector<std::string> rows;
  for (std::string line; std::getline(lines, line);) rows.push_back(line);
  ASSERT_EQ(rows.size(), cues.size() + 1);
  EXPECT_EQ(rows.front(), "0.00\tX");
  EXPECT_EQ(rows.back(), "1.60\tX");
  std::regex row(R"(\d+\.\d\d\t[A-HX])");
  double previous = -1;
  for (const std::string& line : rows) {
    EXPECT_TRUE(std::regex_match(line, row)) << line;
    double time = std::stod(line);
    EXPECT_GT(time, previous) << line;
    previous = time;
  }
}

// --- Live2D ---

struct MotionCurve {
  std::string id;
  std::vector<std::pair<double, double>> points;
};

// Walks Segments as the Cubism format describes them, counting what Cubism's loader allocates.
std::vector<MotionCurve> read_motion_curves(const Json& motion, size_t& segments, size_t& points) {
  std::vector<MotionCurve> curves;
  segments = points = 0;
  for (const Json& curve : motion["Curves"]) {
    EXPECT_EQ(curve["Target"], "Parameter");
    const Json& s = curve["Segments"];
    MotionCurve read{curve["Id"].get<std::string>(), {{s[0].get<double>(), s[1].get<double>()}}};
    ++points;
    for (size_t i = 2; i < s.size();) {
      int type = s[i].get<int>();
      EXPECT_EQ(type, 0) << "linear segments only";
      size_t segment_points = type == 1 ? 3 : 1;
      for (size_t p = 0; p < segment_points; ++p)
        read.points.push_back({s[i + 1 + 2 * p].get<double>(), s[i + 2 + 2 * p].get<double>()});
      i += 1 + 2 * segment_points;
      EXPECT_LE(i, s.size());
      ++segments;
      points += segment_points;
    }
    curves.push_back(read);
  }
  return curves;
}

TEST(Live2dMotion, MetaCountsMatchTheCurves) {
  Animation animation = english_animation(60);
  ExportOptions options;
  options.live2d_parameters = {{"a", "ParamA"}, {"u", "ParamU"}};
  Json motion = Json::parse(export_bytes(animation, ExportFormat::Live2dMotion, options));
  EXPECT_EQ(motion["Version"], 3);
  const Json& meta = motion["Meta"];
  EXPECT_DOUBLE_EQ(meta["Duration"].get<double>(), 1.6);
  EXPECT_EQ(meta["Fps"], 60.0);
  EXPECT_EQ(meta["Loop"], false);
  EXPECT_TRUE(meta["AreBeziersRestricted"].is_boolean());
  size_t segments = 0, points = 0;
  std::vector<MotionCurve> curves = read_motion_curves(motion, segments, points);
  EXPECT_EQ(meta["CurveCount"], curves.size());
  EXPECT_EQ(meta["TotalSegmentCount"], segments);
  EXPECT_EQ(meta["TotalPointCount"], points);
  EXPECT_EQ(meta["UserDataCount"], 0);
  EXPECT_EQ(meta["TotalUserDataSize"], 0);
  EXPECT_FALSE(motion.contains("UserData"));
  ASSERT_EQ(curves.size(), 4u);
  EXPECT_EQ(curves[0].id, "ParamMouthOpenY");
  EXPECT_EQ(curves[1].id, "ParamMouthForm");
  EXPECT_EQ(curves[2].id, "ParamA");
  EXPECT_EQ(curves[3].id, "ParamU");
  for (const MotionCurve& curve : curves) {
    EXPECT_EQ(curve.points.front().first, 0) << curve.id;
    EXPECT_DOUBLE_EQ(curve.points.back().first, 1.6) << curve.id;
    for (size_t i = 1; i < curve.points.size(); ++i) EXPECT_LT(curve.points[i - 1].first, curve.points[i].first);
    EXPECT_LT(curve.points.size(), animation.weights.frames() / 2) << curve.id << ": keys were reduced";
  }
}

TEST(Live2dMotion, CurvesFollowTheLipsAndWeightsWithinTheTolerance) {
  Animation animation = english_animation(30);
  ExportOptions options;
  options.live2d_parameters = {{"i", "ParamI"}};
  size_t segments = 0, points = 0;
  std::vector<MotionCurve> curves = read_motion_curves(
      Json::parse(export_bytes(animation, ExportFormat::Live2dMotion, options)), segments, points);
  ASSERT_EQ(curves.size(), 3u);
  double widest = 0, most_rounded = 0;
  for (size_t k = 0; k < animation.weights.frames(); ++k) {
    double t = k / 30.0;
    LipSample lip = animation.lip.at(t);
    ASSERT_NEAR(interpolate(curves[0].points, t), std::clamp(lip.height, 0.0, 1.0), 0.01) << t;
    ASSERT_NEAR(interpolate(curves[1].points, t), std::clamp(lip.width, -1.0, 1.0), 0.01) << t;
    ASSERT_NEAR(interpolate(curves[2].points, t), track_value(animation.weights, 1, t), 0.01) << t;
    widest = std::max(widest, interpolate(curves[1].points, t));
    most_rounded = std::min(most_rounded, interpolate(curves[1].points, t));
  }
  EXPECT_GT(widest, 0.5);          // i spreads
  EXPECT_LT(most_rounded, -0.5);  // u rounds
}

TEST(Live2dMotion, ParameterErrorsNameTheProblem) {
  Animation animation = english_animation(30);
  ExportOptions options;
  options.live2d_parameters = {{"x", "ParamX"}};
  std::string message = error_of([&] { export_bytes(animation, ExportFormat::Live2dMotion, options); });
  EXPECT_NE(message.find("'x'"), std::string::npos) << message;
  options.live2d_parameters = {{"a", "ParamMouthOpenY"}};
  message = error_of([&] { export_bytes(animation, ExportFormat::Live2dMotion, options); });
  EXPECT_NE(message.find("ParamMouthOpenY"), std::string::npos) << message;
}

// --- Labels ---

TEST(LabelExport, WritesTheTimelineAsLabelFiles) {
  Animation animation = english_animation(30);
  EXPECT_EQ(export_bytes(animation, ExportFormat::Lab), format_labels(animation.timeline, LabelFormat::Lab));
  EXPECT_EQ(export_bytes(animation, ExportFormat::TextGrid), format_labels(animation.timeline, LabelFormat::TextGrid));
  TempDir dir;
  write_export(animation, ExportFormat::TextGrid, dir / "こんにちは.TextGrid");
  EXPECT_EQ(read_labels(dir / "こんにちは.TextGrid").segments.size(), animation.timeline.segments.size());
}

// --- Checks, files, errors ---

TEST(ExportChecks, InconsistentAnimationsAreErrors) {
  Animation good = english_animation(30);
  auto message_for = [](const Animation& animation) {
    return error_of([&] { export_bytes(animation, ExportFormat::Json); });
  };
  Animation bad = good;
  bad.weights.weights[2].pop_back();
  EXPECT_NE(message_for(bad).find("'u'"), std::string::npos) << message_for(bad);
  bad = good;
  bad.weights.weights[0][3] = std::nan("");
  EXPECT_NE(message_for(bad).find("not a number"), std::string::npos);
  bad = good;
  bad.duration = 0;
  EXPECT_NE(message_for(bad).find("duration"), std::string::npos);
  bad = good;
  bad.weights.targets.pop_back();
  EXPECT_FALSE(message_for(bad).empty());
  bad = good;
  for (auto& row : bad.weights.weights) row.clear();
  EXPECT_NE(message_for(bad).find("no frames"), std::string::npos);
  ExportOptions negative;
  negative.keyframe_tolerance = -1;
  EXPECT_FALSE(error_of([&] { export_bytes(good, ExportFormat::Vmd, negative); }).empty());
}

TEST(WriteExport, WritesJapaneseFileNames) {
  TempDir dir;
  Animation animation = english_animation(30);
  for (const char* name : {"口パク.vmd", "あいさつ.motion3.json", "リップ.json", "リップ.csv"}) {
    std::filesystem::path path = dir / name;
    write_export(animation, export_format_for(path), path);
    EXPECT_EQ(testing::read_file(path), export_bytes(animation, export_format_for(path))) << name;
  }
  EXPECT_FALSE(read_vmd(testing::read_file(dir / "口パク.vmd")).morph_keys.empty());
}

TEST(WriteExport, AFailedExportLeavesTheExistingFileUntouched) {
  TempDir dir;
  std::filesystem::path path = dir / "lips.vmd";
  testing::write_file(path, "previous take");
  ExportOptions options;
  options.vmd_morph_names = {{"a", "😀"}};
  EXPECT_THROW(write_export(english_animation(30), ExportFormat::Vmd, path, options), Error);
  EXPECT_EQ(testing::read_file(path), "previous take");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1) << "no temporary file left";
}

TEST(WriteExport, MissingOrUnwritableFoldersAreClearErrors) {
  TempDir dir;
  Animation animation = english_animation(30);
  std::string message = error_of([&] { write_export(animation, ExportFormat::Json, dir / "missing" / "out.json"); });
  EXPECT_NE(message.find("does not exist"), std::string::npos) << message;
  if (geteuid() == 0) {  // root writes into read-only folders; /proc takes no new files from anyone
    message = error_of([&] { write_export(animation, ExportFormat::Json, "/proc/vocalip-export-test.json"); });
    EXPECT_NE(message.find("cannot write to folder '/proc'"), std::string::npos) << message;
    return;
  }
  std::filesystem::path locked = dir / "locked";
  std::filesystem::create_directory(locked);
  testing::write_file(locked / "out.json", "old");
  chmod(locked.c_str(), 0555);
  message = error_of([&] { write_export(animation, ExportFormat::Json, locked / "out.json"); });
  chmod(locked.c_str(), 0755);
  EXPECT_NE(message.find("cannot write to folder"), std::string::npos) << message;
  EXPECT_EQ(testing::read_file(locked / "out.json"), "old");
}

// Ten minutes at 60 fps: every format is written in seconds, not minutes (nothing quadratic in the length).
TEST(WriteExport, TenMinutesAt60FpsInReasonableTime) {
  Timeline timeline;
  const char* syllable[] = {"M", "AA", "F", "IY", "L", "UW", "sil"};
  double t = 0;
  timeline.segments.push_back({0, 0.5, "sil", ""});
  for (t = 0.5; t < 599.5; t += 0.1) timeline.segments.push_back({t, t + 0.1, syllable[size_t(t * 10) % 7], "w"});
  timeline.segments.push_back({t, 600, "sil", ""});
  Animation animation = animate(timeline, 600, 60, kEnglishVowels);
  ASSERT_EQ(animation.weights.frames(), 36001u);
  TempDir dir;
  for (ExportFormat format : {ExportFormat::Json, ExportFormat::Csv, ExportFormat::Vmd, ExportFormat::Live2dMotion,
                              ExportFormat::RhubarbJson, ExportFormat::RhubarbTsv}) {
    auto start = std::chrono::steady_clock::now();
    write_export(animation, format, dir / "long");
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, 10) << export_format_name(format);
    EXPECT_GT(std::filesystem::file_size(dir / "long"), 36000u) << export_format_name(format);
  }
}

}  // namespace
}  // namespace vocalip
