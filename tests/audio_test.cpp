#include "audio/audio.h"

#include <gtest/gtest.h>
#include <sndfile.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"
#include "test_support.h"

namespace vocalip {
namespace {

using testing::TempDir;

constexpr double kToneHz = 440;

struct ToneSpec {
  int sample_rate = 44100;
  int channels = 1;
  double seconds = 1.0;
  int format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  double amplitude = 0.5;
};

// A sine of kToneHz per channel, channel c scaled by channel_gains[c] (1 if not given).
std::vector<float> tone_frames(const ToneSpec& spec, const std::vector<float>& channel_gains = {}) {
  size_t frames = size_t(std::llround(spec.seconds * spec.sample_rate));
  std::vector<float> interleaved(frames * spec.channels);
  for (size_t frame = 0; frame < frames; ++frame) {
    float value = float(spec.amplitude * std::sin(2 * std::numbers::pi * kToneHz * double(frame) / spec.sample_rate));
    for (int channel = 0; channel < spec.channels; ++channel)
      interleaved[frame * spec.channels + channel] = value * (channel < int(channel_gains.size()) ? channel_gains[channel] : 1.0f);
  }
  return interleaved;
}

void write_sound(const std::filesystem::path& path, const ToneSpec& spec, const std::vector<float>& interleaved) {
  SF_INFO info{};
  info.samplerate = spec.sample_rate;
  info.channels = spec.channels;
  info.format = spec.format;
  SNDFILE* file = sf_open(path.c_str(), SFM_WRITE, &info);
  ASSERT_NE(file, nullptr) << sf_strerror(nullptr);
  sf_count_t frames = sf_count_t(interleaved.size() / spec.channels);
  EXPECT_EQ(sf_writef_float(file, interleaved.data(), frames), frames);
  sf_close(file);
}

void write_tone(const std::filesystem::path& path, const ToneSpec& spec) { write_sound(path, spec, tone_frames(spec)); }

// Frequency from sign changes: two per period.
double zero_crossing_frequency(const Audio& audio) {
  size_t crossings = 0;
  for (size_t i = 1; i < audio.samples.size(); ++i)
    if ((audio.samples[i - 1] < 0) != (audio.samples[i] < 0)) ++crossings;
  return double(crossings) / 2 / audio.duration();
}

float peak(const Audio& audio) {
  float largest = 0;
  for (float sample : audio.samples) largest = std::max(largest, std::abs(sample));
  return largest;
}

// Largest step between neighbouring samples: a dropped or repeated block shows up as a jump.
float largest_step(const Audio& audio) {
  float largest = 0;
  for (size_t i = 1; i < audio.samples.size(); ++i)
    largest = std::max(largest, std::abs(audio.samples[i] - audio.samples[i - 1]));
  return largest;
}

// Runs load_audio, expecting an Error whose message contains every one of the fragments.
void expect_load_error(const std::filesystem::path& path, const std::vector<std::string>& fragments) {
  try {
    load_audio(path);
    FAIL() << "expected an error for " << path;
  } catch (const Error& error) {
    std::string message = error.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    for (const auto& fragment : fragments) EXPECT_NE(message.find(fragment), std::string::npos) << message;
  }
}

class AudioAtRate : public ::testing::TestWithParam<int> {};

TEST_P(AudioAtRate, ConvertsTo16kMonoKeepingDurationAndPitch) {
  TempDir dir;
  ToneSpec spec;
  spec.sample_rate = GetParam();
  spec.seconds = 1.5;
  write_tone(dir / "tone.wav", spec);
  Audio audio = load_audio(dir / "tone.wav");
  EXPECT_EQ(audio.sample_rate, kAlignSampleRate);
  EXPECT_NEAR(audio.duration(), 1.5, 0.002);
  EXPECT_NEAR(zero_crossing_frequency(audio), kToneHz, 2.0);
  EXPECT_NEAR(peak(audio), 0.5, 0.02);
}

INSTANTIATE_TEST_SUITE_P(CommonRates, AudioAtRate, ::testing::Values(8000, 11025, 16000, 22050, 44100, 48000, 96000));

TEST(Audio, StereoIsAveragedToMono) {
  TempDir dir;
  ToneSpec spec;
  spec.channels = 2;
  spec.sample_rate = 48000;
  write_sound(dir / "stereo.wav", spec, tone_frames(spec, {1.0f, 0.2f}));
  Audio audio = load_audio(dir / "stereo.wav");
  EXPECT_NEAR(audio.duration(), 1.0, 0.002);
  EXPECT_NEAR(peak(audio), 0.5 * (1.0 + 0.2) / 2, 0.01);
  EXPECT_NEAR(zero_crossing_frequency(audio), kToneHz, 2.0);
}

TEST(Audio, ManyChannelsAreAveraged) {
  TempDir dir;
  ToneSpec spec;
  spec.channels = 6;
  spec.sample_rate = 16000;
  write_sound(dir / "surround.wav", spec, tone_frames(spec, {1, 1, 1, 0, 0, 0}));
  EXPECT_NEAR(peak(load_audio(dir / "surround.wav")), 0.25, 0.01);
}

TEST(Audio, ReadsFlac) {
  TempDir dir;
  ToneSpec spec;
  spec.format = SF_FORMAT_FLAC | SF_FORMAT_PCM_16;
  spec.sample_rate = 22050;
  spec.channels = 2;
  write_tone(dir / "tone.flac", spec);
  Audio audio = load_audio(dir / "tone.flac");
  EXPECT_NEAR(audio.duration(), 1.0, 0.002);
  EXPECT_NEAR(zero_crossing_frequency(audio), kToneHz, 2.0);
}

TEST(Audio, ReadsOggVorbis) {
  TempDir dir;
  ToneSpec spec;
  spec.format = SF_FORMAT_OGG | SF_FORMAT_VORBIS;
  spec.sample_rate = 44100;
  write_tone(dir / "tone.ogg", spec);
  Audio audio = load_audio(dir / "tone.ogg");
  EXPECT_NEAR(audio.duration(), 1.0, 0.005);  // Vorbis pads to its block size
  EXPECT_NEAR(zero_crossing_frequency(audio), kToneHz, 3.0);
  EXPECT_NEAR(peak(audio), 0.5, 0.05);  // lossy
}

TEST(Audio, DamagedOggVorbisIsAOneLineError) {
  // fuzz/findings/audio_libsndfile_vorbis_open_leak: libsndfile refuses it (and leaks inside, see the findings
  // README); vocalip reports the file as unreadable audio.
  const std::filesystem::path damaged = std::filesystem::path(VOCALIP_SOURCE_DIR) / "fuzz/findings/audio_libsndfile_vorbis_open_leak";
  try {
    load_audio(damaged);
    FAIL() << "a damaged Ogg file was read";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("not an audio file that can be read"), std::string::npos) << message;
    EXPECT_NE(message.find("audio_libsndfile_vorbis_open_leak"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(Audio, ReadsFloatWav) {
  TempDir dir;
  ToneSpec spec;
  spec.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
  spec.amplitude = 0.9;
  write_tone(dir / "float.wav", spec);
  EXPECT_NEAR(peak(load_audio(dir / "float.wav")), 0.9, 0.02);
}

// Ten minutes go through the block-wise reader and resampler: the length must be exact and no block
// boundary may drop or repeat samples (which would show as a jump in the tone).
TEST(Audio, TenMinutesStreamWithoutGlitches) {
  TempDir dir;
  ToneSpec spec;
  spec.sample_rate = 22050;
  spec.seconds = 600;
  write_tone(dir / "long.wav", spec);
  Audio audio = load_audio(dir / "long.wav");
  EXPECT_NEAR(audio.duration(), 600, 0.002);
  EXPECT_NEAR(zero_crossing_frequency(audio), kToneHz, 0.5);
  // A 440 Hz sine of amplitude 0.5 at 16 kHz moves at most 0.5 * 2 pi 440 / 16000 = 0.086 per sample.
  EXPECT_LT(largest_step(audio), 0.1f);
}

TEST(Audio, ToMonoResampledConvertsInMemory) {
  ToneSpec spec;
  spec.channels = 2;
  spec.sample_rate = 32000;
  Audio audio = to_mono_resampled(tone_frames(spec, {0.5f, 0.5f}), 2, 32000, 8000);
  EXPECT_EQ(audio.sample_rate, 8000);
  EXPECT_NEAR(audio.duration(), 1.0, 0.002);
  EXPECT_NEAR(peak(audio), 0.25, 0.01);
  EXPECT_NEAR(zero_crossing_frequency(audio), kToneHz, 2.0);
}

TEST(Audio, ToMonoResampledRejectsBadShapes) {
  EXPECT_THROW(to_mono_resampled({0.1f, 0.2f, 0.3f}, 2, 16000), Error);  // not whole frames
  EXPECT_THROW(to_mono_resampled({0.1f}, 0, 16000), Error);
  EXPECT_THROW(to_mono_resampled({0.1f}, 1, 0), Error);
}

TEST(AudioErrors, MissingFile) {
  TempDir dir;
  expect_load_error(dir / "nothing.wav", {"not found", "nothing.wav"});
}

TEST(AudioErrors, Folder) {
  TempDir dir;
  expect_load_error(dir.path(), {"folder", dir.path().string()});
}

TEST(AudioErrors, TextFileNamedWav) {
  TempDir dir;
  testing::write_file(dir / "speech.wav", "this is a transcript, not a recording\n");
  expect_load_error(dir / "speech.wav", {"not an audio file", "speech.wav"});
}

TEST(AudioErrors, EmptyFile) {
  TempDir dir;
  ToneSpec spec;
  spec.seconds = 0;
  write_tone(dir / "empty.wav", spec);
  expect_load_error(dir / "empty.wav", {"empty", "empty.wav"});
}

TEST(AudioErrors, ZeroByteFile) {
  TempDir dir;
  testing::write_file(dir / "zero.wav", "");
  expect_load_error(dir / "zero.wav", {"zero.wav"});
}

TEST(AudioErrors, SilentFile) {
  TempDir dir;
  ToneSpec spec;
  spec.amplitude = 0;
  write_tone(dir / "silent.wav", spec);
  expect_load_error(dir / "silent.wav", {"silent", "silent.wav"});
}

TEST(AudioErrors, NearlySilentDitherIsSilent) {
  TempDir dir;
  ToneSpec spec;
  spec.amplitude = 3e-5;
  spec.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
  write_tone(dir / "dither.wav", spec);
  expect_load_error(dir / "dither.wav", {"silent"});
}

TEST(AudioErrors, QuietSpeechLevelIsNotSilent) {
  TempDir dir;
  ToneSpec spec;
  spec.amplitude = 0.003;  // about -50 dBFS: quiet but real
  write_tone(dir / "quiet.wav", spec);
  EXPECT_NO_THROW(load_audio(dir / "quiet.wav"));
}

TEST(AudioErrors, TooShort) {
  TempDir dir;
  ToneSpec spec;
  spec.seconds = 0.05;
  write_tone(dir / "short.wav", spec);
  expect_load_error(dir / "short.wav", {"too short", "0.050 s", "short.wav"});
}

TEST(AudioErrors, JustLongEnoughIsAccepted) {
  TempDir dir;
  ToneSpec spec;
  spec.seconds = 0.12;
  write_tone(dir / "brief.wav", spec);
  EXPECT_NEAR(load_audio(dir / "brief.wav").duration(), 0.12, 0.002);
}

TEST(AudioRealData, CmuArcticAt16kKeepsItsLength) {
  VOCALIP_REQUIRE_SHARED_DATA("cmu-arctic/arctic_a0009.wav");
  Audio audio = load_audio(testing::shared_data() / "cmu-arctic/arctic_a0009.wav");
  EXPECT_EQ(audio.samples.size(), 49520u);  // already 16 kHz: passed through unchanged
  EXPECT_DOUBLE_EQ(audio.duration(), 3.095);
}

TEST(AudioRealData, AndoslAt20kIsResampled) {
  VOCALIP_REQUIRE_SHARED_DATA("emuR-ae-andosl/wav/msajc003.wav");
  Audio audio = load_audio(testing::shared_data() / "emuR-ae-andosl/wav/msajc003.wav");
  EXPECT_EQ(audio.sample_rate, kAlignSampleRate);
  EXPECT_NEAR(audio.duration(), 58089.0 / 20000, 0.001);
  EXPECT_GT(peak(audio), 0.05f);
}

}  // namespace
}  // namespace vocalip
