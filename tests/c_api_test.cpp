// The C library (libvocalip.so, src/api/vocalip.h) as a program in another language meets it: the same animation
// as `vocalip animate`, the same frames as the C++ stream, and every bad input a NULL (or -1) with one line of
// reason and nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>
#include <vector>

#include "audio/audio.h"
#include "model/default_model.h"
#include "stream/streaming_lip_sync.h"
#include "test_support.h"
#include "text/english.h"
#include "vocalip.h"

namespace vocalip::testing {
namespace {

const std::filesystem::path kExampleAudio = std::filesystem::path(VOCALIP_BUILD_DIR) / "examples/hello.wav";
const std::filesystem::path kExampleText = std::filesystem::path(VOCALIP_SOURCE_DIR) / "examples/hello.txt";

struct ContextDeleter {
  void operator()(vocalip_context* c) const { vocalip_context_free(c); }
};
struct AnimationDeleter {
  void operator()(vocalip_animation* a) const { vocalip_animation_free(a); }
};
struct StreamDeleter {
  void operator()(vocalip_stream* s) const { vocalip_stream_free(s); }
};
using Context = std::unique_ptr<vocalip_context, ContextDeleter>;
using AnimationPtr = std::unique_ptr<vocalip_animation, AnimationDeleter>;
using StreamPtr = std::unique_ptr<vocalip_stream, StreamDeleter>;

Context built_in_context() {
  char error[256] = "untouched";
  Context context(vocalip_context_new(nullptr, error, sizeof error));
  EXPECT_TRUE(context) << error;
  EXPECT_STREQ(error, "");
  return context;
}

std::string example_text() {
  std::string text = read_file(kExampleText);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text;
}

std::vector<float> all_weights(const vocalip_animation* animation) {
  std::vector<float> out;
  float w[VOCALIP_TARGETS];
  for (size_t k = 0; k < vocalip_animation_frames(animation); ++k) {
    EXPECT_EQ(vocalip_animation_weights(animation, k, w), 0);
    out.insert(out.end(), w, w + VOCALIP_TARGETS);
  }
  return out;
}

TEST(CApi, AnimatesAFileExactlyAsTheCommandLineDoes) {
  Context context = built_in_context();
  const std::string text = example_text();
  vocalip_params params = vocalip_default_params();
  params.text = text.c_str();
  AnimationPtr animation(vocalip_animate_file(context.get(), kExampleAudio.c_str(), &params));
  ASSERT_TRUE(animation) << vocalip_last_error(context.get());
  EXPECT_STREQ(vocalip_last_error(context.get()), "");
  EXPECT_STREQ(vocalip_animation_warning(animation.get()), "");
  EXPECT_EQ(vocalip_animation_fps(animation.get()), 30);
  const double duration = vocalip_animation_duration(animation.get());
  EXPECT_NEAR(duration, 8.038, 0.01);
  EXPECT_EQ(vocalip_animation_frames(animation.get()), size_t(std::floor(duration * 30)) + 1);

  // Saved in every format, byte for byte what `vocalip animate` writes for the same audio and text.
  TempDir dir;
  for (const char* name : {"line.json", "line.vmd", "line.motion3.json", "line.csv", "line.vrma", "line.lab"}) {
    ASSERT_EQ(vocalip_animation_save(context.get(), animation.get(), (dir / name).c_str(), nullptr), 0)
        << vocalip_last_error(context.get());
    const std::string cli_name = std::string("cli-") + name;
    CommandResult cli = run_cli("animate '" + kExampleAudio.string() + "' --text-file '" + kExampleText.string() + "' -o '" +
                                (dir / cli_name).string() + "'");
    ASSERT_EQ(cli.exit_code, 0) << cli.err;
    EXPECT_EQ(read_file(dir / name), read_file(dir / cli_name)) << name;
  }
  ASSERT_EQ(vocalip_animation_save(context.get(), animation.get(), (dir / "cues.json").c_str(), "rhubarb-json"), 0);
  CommandResult cli = run_cli("animate '" + kExampleAudio.string() + "' --text-file '" + kExampleText.string() +
                              "' --format rhubarb-json -o '" + (dir / "cli-cues.json").string() + "'");
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_EQ(read_file(dir / "cues.json"), read_file(dir / "cli-cues.json"));

  // The mouth opens somewhere and every weight is a weight.
  const std::vector<float> weights = all_weights(animation.get());
  EXPECT_GT(*std::max_element(weights.begin(), weights.end()), 0.3f);
  EXPECT_GE(*std::min_element(weights.begin(), weights.end()), 0.0f);
  for (int t = 0; t < VOCALIP_TARGETS; ++t) EXPECT_LT(weights[size_t(t)], 0.02) << t;  // at rest where it starts
  // The lip opening at each frame is what the JSON's "lip" holds (written to 4 decimals).
  const nlohmann::json json = nlohmann::json::parse(read_file(dir / "line.json"));
  const auto& json_height = json.at("lip").at("height");
  ASSERT_EQ(json_height.size(), vocalip_animation_frames(animation.get()));
  for (size_t k = 0; k < json_height.size(); ++k) {
    float width = -9, height = -9;
    ASSERT_EQ(vocalip_animation_lip(animation.get(), k, &width, &height), 0);
    EXPECT_NEAR(height, json_height[k].get<double>(), 0.6e-4) << k;
    EXPECT_NEAR(width, json.at("lip").at("width")[k].get<double>(), 0.6e-4) << k;
  }

  // The phone timeline: in order, from 0 to the end, a pause first.
  const size_t phones = vocalip_animation_phones(animation.get());
  ASSERT_GT(phones, 20u);
  double previous_end = 0;
  for (size_t i = 0; i < phones; ++i) {
    double start = -1, end = -1;
    const char* phone = vocalip_animation_phone(animation.get(), i, &start, &end);
    ASSERT_NE(phone, nullptr);
    EXPECT_NEAR(start, previous_end, 1e-9);
    EXPECT_GT(end, start);
    previous_end = end;
  }
  EXPECT_STREQ(vocalip_animation_phone(animation.get(), 0, nullptr, nullptr), "sil");
  EXPECT_EQ(vocalip_animation_phone(animation.get(), phones, nullptr, nullptr), nullptr);
  EXPECT_EQ(vocalip_animation_weights(animation.get(), vocalip_animation_frames(animation.get()), nullptr), -1);
}

TEST(CApi, SamplesInMemoryGiveWhatTheFileGives) {
  Context context = built_in_context();
  const std::string text = example_text();
  vocalip_params params = vocalip_default_params();
  params.text = text.c_str();
  params.fps = 60;
  AnimationPtr from_file(vocalip_animate_file(context.get(), kExampleAudio.c_str(), &params));
  ASSERT_TRUE(from_file) << vocalip_last_error(context.get());

  // The same audio as two channels at 16 kHz (the file is 16 kHz mono): downmixed back to the very samples.
  const Audio audio = load_audio(kExampleAudio);
  std::vector<float> stereo;
  for (float v : audio.samples) stereo.insert(stereo.end(), {v, v});
  AnimationPtr from_samples(
      vocalip_animate_samples(context.get(), stereo.data(), audio.samples.size(), 2, audio.sample_rate, &params));
  ASSERT_TRUE(from_samples) << vocalip_last_error(context.get());
  EXPECT_EQ(vocalip_animation_frames(from_samples.get()), vocalip_animation_frames(from_file.get()));
  EXPECT_EQ(all_weights(from_samples.get()), all_weights(from_file.get()));
}

TEST(CApi, AnimatesTheVoiceAloneAndTheTextAlone) {
  Context context = built_in_context();
  AnimationPtr voice_only(vocalip_animate_file(context.get(), kExampleAudio.c_str(), nullptr));
  ASSERT_TRUE(voice_only) << vocalip_last_error(context.get());
  const std::vector<float> weights = all_weights(voice_only.get());
  EXPECT_GT(*std::max_element(weights.begin(), weights.end()), 0.3f);
  EXPECT_GT(vocalip_animation_phones(voice_only.get()), 10u);

  const std::string text = example_text();
  vocalip_params params = vocalip_default_params();
  params.text = text.c_str();
  AnimationPtr text_only(vocalip_animate_file(context.get(), nullptr, &params));
  ASSERT_TRUE(text_only) << vocalip_last_error(context.get());
  double start = 0, end = 0;
  vocalip_animation_phone(text_only.get(), vocalip_animation_phones(text_only.get()) - 1, &start, &end);
  EXPECT_DOUBLE_EQ(vocalip_animation_duration(text_only.get()), end);
  EXPECT_GT(vocalip_animation_frames(text_only.get()), 30u);

  params.text = "こんにちは";  // Japanese by its script
  AnimationPtr japanese(vocalip_animate_file(context.get(), nullptr, &params));
  ASSERT_TRUE(japanese) << vocalip_last_error(context.get());
  EXPECT_STREQ(vocalip_animation_phone(japanese.get(), 1, nullptr, nullptr), "k");
}

TEST(CApi, ReportsProgressAndStopsWhenAsked) {
  Context context = built_in_context();
  const std::string text = example_text();
  for (const char* with_text : {text.c_str(), static_cast<const char*>(nullptr)}) {
    struct Log {
      std::vector<double> done;
      int stop_at = -1;  // the call that asks to stop
    } log;
    vocalip_params params = vocalip_default_params();
    params.text = with_text;
    params.user = &log;
    params.progress = [](double done, void* user) {
      Log& log = *static_cast<Log*>(user);
      log.done.push_back(done);
      return int(log.done.size()) - 1 == log.stop_at ? 1 : 0;
    };
    AnimationPtr whole(vocalip_animate_file(context.get(), kExampleAudio.c_str(), &params));
    ASSERT_TRUE(whole) << vocalip_last_error(context.get());
    ASSERT_GE(log.done.size(), 3u);  // the 8 s example: every 5 s of each stage and the end
    EXPECT_GE(log.done.front(), 0.0);
    EXPECT_TRUE(std::is_sorted(log.done.begin(), log.done.end()));
    EXPECT_EQ(log.done.back(), 1.0);
    EXPECT_LT(log.done[log.done.size() - 2], 1.0);

    // Stopped at the first report: the call fails, and the context animates the next call as if nothing happened.
    log = {{}, 0};
    EXPECT_EQ(vocalip_animate_file(context.get(), kExampleAudio.c_str(), &params), nullptr);
    EXPECT_NE(std::string(vocalip_last_error(context.get())).find("cancelled"), std::string::npos);
    EXPECT_EQ(log.done.size(), 1u);
    log = {};
    AnimationPtr again(vocalip_animate_file(context.get(), kExampleAudio.c_str(), &params));
    ASSERT_TRUE(again) << vocalip_last_error(context.get());
    EXPECT_EQ(all_weights(again.get()), all_weights(whole.get()));
  }
}

TEST(CApi, ContextsOnThreadsOfTheirOwnAgree) {
  const std::string text = example_text();
  vocalip_params params = vocalip_default_params();
  params.text = text.c_str();
  std::vector<std::vector<float>> results(2);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < results.size(); ++i)
    threads.emplace_back([&, i] {
      Context context(vocalip_context_new(nullptr, nullptr, 0));
      AnimationPtr animation(vocalip_animate_file(context.get(), kExampleAudio.c_str(), &params));
      if (animation) results[i] = all_weights(animation.get());
    });
  for (std::thread& t : threads) t.join();
  ASSERT_FALSE(results[0].empty());
  EXPECT_EQ(results[0], results[1]);
}

TEST(CApi, StreamsTheFramesOfTheCppStream) {
  Context context = built_in_context();
  const std::string text = example_text();
  vocalip_params params = vocalip_default_params();
  params.text = text.c_str();
  StreamPtr stream(vocalip_stream_new(context.get(), &params, 0.15));
  ASSERT_TRUE(stream) << vocalip_last_error(context.get());

  const Audio audio = load_audio(kExampleAudio);
  const std::vector<std::int16_t> pcm = to_pcm16(audio.samples);
  std::vector<vocalip_frame> frames;
  auto take = [&](int ready) {
    ASSERT_GE(ready, 0) << vocalip_last_error(context.get());
    std::vector<vocalip_frame> got(size_t(ready) + 1);
    const size_t n = vocalip_stream_read(stream.get(), got.data(), got.size());
    EXPECT_EQ(n, size_t(ready));
    frames.insert(frames.end(), got.begin(), got.begin() + std::ptrdiff_t(n));
  };
  for (size_t at = 0; at < pcm.size(); at += 1600)
    take(vocalip_stream_push(stream.get(), pcm.data() + at, std::min<size_t>(1600, pcm.size() - at)));
  take(vocalip_stream_finish(stream.get()));

  // The C++ stream on the same audio, in one piece (the frames do not depend on the pieces).
  StreamOptions options;
  StreamingLipSync sync(default_model(), EnglishFrontEnd().read(text), options);
  std::vector<StreamFrame> expected = sync.push(std::span<const std::int16_t>(pcm));
  for (StreamFrame& f : sync.finish()) expected.push_back(std::move(f));
  ASSERT_EQ(frames.size(), expected.size());
  EXPECT_EQ(frames.size(), size_t(std::floor(audio.duration() * 30 + 1e-9)) + 1);
  for (size_t k = 0; k < frames.size(); ++k) {
    EXPECT_DOUBLE_EQ(frames[k].time, expected[k].time);
    for (int t = 0; t < VOCALIP_TARGETS; ++t) EXPECT_EQ(frames[k].weights[t], float(expected[k].weights[size_t(t)])) << k;
    EXPECT_EQ(frames[k].height, float(expected[k].lip.height));
  }

  // A finished stream takes no more audio, and says so.
  EXPECT_EQ(vocalip_stream_push(stream.get(), pcm.data(), 160), -1);
  EXPECT_NE(std::string(vocalip_last_error(context.get())).find("finished"), std::string::npos);
  EXPECT_EQ(vocalip_stream_finish(stream.get()), -1);
}

TEST(CApi, AStreamWithoutTextWarnsOfNoiseAsTheCommandLineDoes) {
  Context context = built_in_context();
  auto warning_of = [&](const std::vector<std::int16_t>& pcm) {
    StreamPtr stream(vocalip_stream_new(context.get(), nullptr, 0.15));  // no transcript
    EXPECT_TRUE(stream) << vocalip_last_error(context.get());
    if (!stream) return std::string("no stream");
    for (size_t at = 0; at < pcm.size(); at += 1600)
      EXPECT_GE(vocalip_stream_push(stream.get(), pcm.data() + at, std::min<size_t>(1600, pcm.size() - at)), 0);
    EXPECT_GE(vocalip_stream_finish(stream.get()), 0);
    return std::string(vocalip_stream_warning(stream.get()));
  };
  EXPECT_EQ(warning_of(to_pcm16(load_audio(kExampleAudio).samples)), "");  // clean speech
  std::mt19937 random(7);
  std::uniform_real_distribution<float> uniform(-0.5f, 0.5f);
  std::vector<float> noise(16000 * 4);
  for (float& v : noise) v = uniform(random);
  const std::string warning = warning_of(to_pcm16(noise));
  EXPECT_NE(warning.find("not heard as speech"), std::string::npos) << warning;
  EXPECT_EQ(warning.find('\n'), std::string::npos);
}

TEST(CApi, BadInputIsRefusedWithOneLineAndNothingWritten) {
  Context context = built_in_context();
  auto last_error = [&] { return std::string(vocalip_last_error(context.get())); };
  auto expect_reason = [&](const std::string& mentions) {
    const std::string reason = last_error();
    EXPECT_NE(reason.find(mentions), std::string::npos) << reason;
    EXPECT_EQ(reason.find('\n'), std::string::npos) << reason;
  };

  EXPECT_EQ(vocalip_animate_file(context.get(), "/no/such/line.wav", nullptr), nullptr);
  expect_reason("/no/such/line.wav");

  vocalip_params params = vocalip_default_params();
  params.lang = "fr";
  EXPECT_EQ(vocalip_animate_file(context.get(), kExampleAudio.c_str(), &params), nullptr);
  expect_reason("fr");
  params = vocalip_default_params();
  params.fps = 0;
  EXPECT_EQ(vocalip_animate_file(context.get(), kExampleAudio.c_str(), &params), nullptr);
  expect_reason("fps");
  EXPECT_EQ(vocalip_animate_file(context.get(), nullptr, nullptr), nullptr);  // neither audio nor text
  expect_reason("nothing to animate");

  std::vector<float> samples(16000, 0.1f);
  samples[123] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(vocalip_animate_samples(context.get(), samples.data(), samples.size(), 1, 16000, nullptr), nullptr);
  expect_reason("sample 123");
  std::fill(samples.begin(), samples.end(), 0.0f);
  EXPECT_EQ(vocalip_animate_samples(context.get(), samples.data(), samples.size(), 1, 16000, nullptr), nullptr);
  expect_reason("silent");
  EXPECT_EQ(vocalip_animate_samples(context.get(), samples.data(), 100, 1, 16000, nullptr), nullptr);
  expect_reason("0.1 s");
  EXPECT_EQ(vocalip_animate_samples(context.get(), samples.data(), samples.size(), 0, 16000, nullptr), nullptr);
  expect_reason("channels");
  EXPECT_EQ(vocalip_animate_samples(context.get(), samples.data(), samples.size(), 1, 10, nullptr), nullptr);
  expect_reason("sample rate");
  EXPECT_EQ(vocalip_animate_samples(context.get(), nullptr, 0, 1, 16000, nullptr), nullptr);
  expect_reason("no samples");

  // A save that fails leaves the file that was there whole.
  const std::string text = example_text();
  params = vocalip_default_params();
  params.text = text.c_str();
  AnimationPtr animation(vocalip_animate_file(context.get(), nullptr, &params));
  ASSERT_TRUE(animation) << last_error();
  EXPECT_EQ(last_error(), "");  // a success clears the last failure
  TempDir dir;
  write_file(dir / "kept.txt", "the user's file\n");
  EXPECT_EQ(vocalip_animation_save(context.get(), animation.get(), (dir / "kept.txt").c_str(), nullptr), -1);
  expect_reason(".txt");
  EXPECT_EQ(read_file(dir / "kept.txt"), "the user's file\n");
  EXPECT_EQ(vocalip_animation_save(context.get(), animation.get(), (dir / "x.json").c_str(), "mp4"), -1);
  expect_reason("mp4");
  EXPECT_FALSE(std::filesystem::exists(dir / "x.json"));
  EXPECT_EQ(vocalip_animation_save(context.get(), nullptr, (dir / "x.json").c_str(), nullptr), -1);
  EXPECT_EQ(vocalip_animation_save(context.get(), animation.get(), nullptr, nullptr), -1);
  EXPECT_EQ(vocalip_stream_new(context.get(), &params, 5), nullptr);  // look-ahead beyond 2 s
  expect_reason("look");
  EXPECT_EQ(vocalip_stream_new(context.get(), &params, std::nan("")), nullptr);
  expect_reason("look");
  params.fps = std::nan("");
  EXPECT_EQ(vocalip_animate_file(context.get(), nullptr, &params), nullptr);
  expect_reason("fps");

  // Null handles are refused, not dereferenced.
  EXPECT_EQ(vocalip_animate_file(nullptr, kExampleAudio.c_str(), nullptr), nullptr);
  EXPECT_EQ(vocalip_animation_frames(nullptr), 0u);
  EXPECT_EQ(vocalip_stream_push(nullptr, nullptr, 0), -1);
  EXPECT_NE(std::string(vocalip_last_error(nullptr)), "");
}

TEST(CApi, ADamagedModelFileIsRefusedWithItsReason) {
  TempDir dir;
  write_file(dir / "broken.vocalip", "not a model at all");
  char error[512] = "";
  EXPECT_EQ(vocalip_context_new((dir / "broken.vocalip").c_str(), error, sizeof error), nullptr);
  EXPECT_NE(std::string(error).find("broken.vocalip"), std::string::npos) << error;
  char tiny[8];
  EXPECT_EQ(vocalip_context_new((dir / "broken.vocalip").c_str(), tiny, sizeof tiny), nullptr);
  EXPECT_EQ(std::string(tiny).size(), sizeof tiny - 1);  // cut to fit, terminated
  EXPECT_EQ(vocalip_context_new("/no/such.vocalip", nullptr, 0), nullptr);
  EXPECT_STREQ(vocalip_version(), "0.1.0");
}

}  // namespace
}  // namespace vocalip::testing
