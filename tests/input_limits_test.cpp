// Input size limits (core/input_limits.h): every reader refuses input beyond its limit with a one-line Error
// before it allocates from it. Oversized files are sparse (a size without data on disk), so the tests stay
// small and quick.
#include "core/input_limits.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "audio/audio.h"
#include "batch/manifest.h"
#include "core/error.h"
#include "labels/labels.h"
#include "model/model_file.h"
#include "text/english.h"
#include "text/japanese.h"
#include "tracks/labelled_track.h"
#include "tracks/lip_track.h"
#include "test_support.h"

namespace vocalip {
namespace {

using testing::error_of;

// A file of `size` bytes that starts with `head` and is a hole after it.
std::filesystem::path sparse_file(const testing::TempDir& dir, const std::string& name, const std::string& head,
                                  uintmax_t size) {
  const std::filesystem::path path = dir / name;
  testing::write_file(path, head);
  std::filesystem::resize_file(path, size);
  return path;
}

void expect_one_line(const std::string& message) {
  EXPECT_FALSE(message.empty());
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(InputLimits, SizeTextIsShort) {
  EXPECT_EQ(limits::size_text(512), "512 bytes");
  EXPECT_EQ(limits::size_text(64 << 10), "64 kB");
  EXPECT_EQ(limits::size_text(uint64_t(64) << 20), "64 MB");
  EXPECT_EQ(limits::size_text(uint64_t(32) << 30), "32 GB");
}

TEST(InputLimits, ReadLimitedFileStopsAtTheLimit) {
  testing::TempDir dir;
  testing::write_file(dir / "a.txt", "0123456789");
  EXPECT_EQ(limits::read_limited_file(dir / "a.txt", 10, "text file"), "0123456789");
  const std::string message = error_of([&] { limits::read_limited_file(dir / "a.txt", 9, "text file"); });
  EXPECT_EQ(message, "text file '" + (dir / "a.txt").string() +
                         "' is larger than 9 bytes, the most vocalip reads; check that it is the right file");
  EXPECT_NE(error_of([&] { limits::read_limited_file(dir / "missing.txt", 9, "text file"); }).find("check the path"),
            std::string::npos);
}

TEST(InputLimits, FilesBeyondTheirLimitAreRefusedByName) {
  testing::TempDir dir;
  struct Case {
    std::string name;
    uintmax_t size;
    std::function<void(const std::filesystem::path&)> read;
    std::string what;
  };
  const Case cases[] = {
      {"big.lab", limits::kLabelFileBytes + 1, [](auto& p) { read_labels(p); }, "label file"},
      {"big.csv", limits::kLipTrackBytes + 1, [](auto& p) { read_lip_track(p); }, "lip track"},
      {"big.json", limits::kLipTrackBytes + 1, [](auto& p) { read_labelled_track(p); }, "lip track"},
      {"big.vocalip", limits::kModelFileBytes + 1, [](auto& p) { load_model(p); }, "model file"},
      {"big_manifest.csv", limits::kManifestBytes + 1, [](auto& p) { read_manifest(p); }, "manifest"},
  };
  for (const Case& c : cases) {
    const auto path = sparse_file(dir, c.name, "0 1 a\n", c.size);
    const std::string message = error_of([&] { c.read(path); });
    expect_one_line(message);
    EXPECT_TRUE(message.starts_with(c.what + " '" + path.string() + "' is larger than")) << message;
    std::filesystem::remove(path);
  }
}

TEST(InputLimits, TranscriptsBeyondTheLimitAreRefused) {
  const EnglishFrontEnd english;
  const std::string long_text(limits::kTranscriptBytes + 1, 'a');
  EXPECT_EQ(error_of([&] { english.read(long_text); }),
            "the transcript is longer than 1 MB, the most vocalip reads; split the recording and its text into shorter lines");
  EXPECT_NE(error_of([&] { JapaneseFrontEnd().read(long_text); }).find("longer than 1 MB"), std::string::npos);
  std::string many_words;
  for (size_t i = 0; i <= limits::kTranscriptWords; ++i) many_words += "a ";
  EXPECT_EQ(error_of([&] { english.read(many_words); }),
            "the transcript has 100001 words, more than the 100000 vocalip reads; split the recording and its text into "
            "shorter lines");
  std::string words_at_limit;
  for (size_t i = 0; i < 1000; ++i) words_at_limit += "a ";
  EXPECT_EQ(english.read(words_at_limit).words.size(), 1000u);
}

TEST(InputLimits, ManifestOfTooManyLinesIsRefused) {
  const std::string blank_lines(limits::kManifestLines + 1, '\n');
  EXPECT_EQ(error_of([&] { parse_json_lines_manifest(blank_lines, "/base"); }),
            "the manifest has more than 1000000 lines, the most one batch takes; split it into several manifests");
  std::string csv = "output\n";
  for (size_t i = 0; i < limits::kManifestLines; ++i) csv += "a\n";
  EXPECT_NE(error_of([&] { parse_csv_manifest(csv, "/base"); }).find("more than 1000000 lines"), std::string::npos);
}

TEST(InputLimits, ManifestLineTooLongIsOneBadLineAmongGoodOnes) {
  const std::string long_text(limits::kManifestLineBytes + 1, 'x');
  const Manifest csv = parse_csv_manifest("text,output\nhello,a.json\n\"" + long_text + "\",b.json\nbye,c.json\n", "/base");
  ASSERT_EQ(csv.lines.size(), 2u);
  EXPECT_EQ(csv.lines[1].text, "bye");
  ASSERT_EQ(csv.invalid.size(), 1u);
  EXPECT_EQ(csv.invalid[0].line_number, 3);
  EXPECT_EQ(csv.invalid[0].reason, "the line is longer than 64 kB; give long transcripts as text_file");
  const Manifest jsonl = parse_json_lines_manifest(
      "{\"text\":\"hello\",\"output\":\"a.json\"}\n{\"text\":\"" + long_text + "\",\"output\":\"b.json\"}\n", "/base");
  ASSERT_EQ(jsonl.lines.size(), 1u);
  ASSERT_EQ(jsonl.invalid.size(), 1u);
  EXPECT_EQ(jsonl.invalid[0].line_number, 2);
}

// A WAV header (PCM, 8 bit, mono) whose data chunk declares `frames` frames at `rate`.
std::string wav_header(uint32_t rate, uint32_t frames) {
  std::string h;
  auto u32 = [&](uint32_t v) { for (int i = 0; i < 4; ++i) h.push_back(char((v >> (8 * i)) & 0xFF)); };
  auto u16 = [&](uint32_t v) { for (int i = 0; i < 2; ++i) h.push_back(char((v >> (8 * i)) & 0xFF)); };
  h += "RIFF";
  u32(36 + frames);
  h += "WAVEfmt ";
  u32(16), u16(1), u16(1), u32(rate), u32(rate), u16(1), u16(8);
  h += "data";
  u32(frames);
  return h;
}

TEST(InputLimits, AudioLongerThanFourHoursIsRefusedBeforeDecoding) {
  testing::TempDir dir;
  const uint32_t rate = 1000;
  const uint32_t frames = uint32_t(limits::kMediaSeconds) * rate + rate;  // 4 h and 1 s
  const auto path = sparse_file(dir, "long.wav", wav_header(rate, frames), 44 + frames);
  const std::string message = error_of([&] { load_audio(path); });
  EXPECT_EQ(message, "audio is longer than 4 hours, the most vocalip reads: '" + path.string() + "'; split the recording");
}

TEST(InputLimits, AudioWithASampleRateOutsideTheRangeIsRefused) {
  testing::TempDir dir;
  for (uint32_t rate : {500u, 1000000u}) {
    const auto path = sparse_file(dir, "odd.wav", wav_header(rate, 4000), 44 + 4000);
    const std::string message = error_of([&] { load_audio(path); });
    expect_one_line(message);
    EXPECT_TRUE(message.starts_with("audio sample rate " + std::to_string(rate) + " Hz is outside 1000-768000 Hz"))
        << message;
  }
}

}  // namespace
}  // namespace vocalip
