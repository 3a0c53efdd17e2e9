// The command line as a user meets it: the main job on the bundled example, and every bad input ending in
// one clear line on stderr, a non-zero exit code and no output file.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

#include "test_support.h"

namespace vocalip::testing {
namespace {

const std::filesystem::path kExampleAudio = std::filesystem::path(VOCALIP_BUILD_DIR) / "examples/hello.wav";
const std::filesystem::path kExampleText = std::filesystem::path(VOCALIP_SOURCE_DIR) / "examples/hello.txt";

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

// One line, starting with "vocalip: ", and mentioning what the test expects it to name.
void expect_one_line_error(const CommandResult& result, const std::string& mentions) {
  EXPECT_NE(result.exit_code, 0);
  EXPECT_EQ(result.err.rfind("vocalip: ", 0), 0u) << result.err;
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  EXPECT_NE(result.err.find(mentions), std::string::npos) << result.err;
}

TEST(Cli, AlignsTheBundledExampleToJsonOnStdout) {
  CommandResult result = run_cli("align " + quoted(kExampleAudio) + " --text-file " + quoted(kExampleText) + " -o -");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  nlohmann::json timeline = nlohmann::json::parse(result.out);
  const auto& phonemes = timeline.at("phonemes");
  ASSERT_GT(phonemes.size(), 40u);
  double previous_end = 0;
  for (const auto& phoneme : phonemes) {
    EXPECT_NEAR(phoneme.at("start").get<double>(), previous_end, 1e-6);
    EXPECT_GT(phoneme.at("end").get<double>(), phoneme.at("start").get<double>());
    previous_end = phoneme.at("end").get<double>();
  }
  EXPECT_FALSE(timeline.at("low_confidence").get<bool>());
  // "Hello!" opens the utterance: its first phones after the leading pause are HH AH L OW (CMU dict).
  std::vector<std::string> first;
  for (const auto& phoneme : phonemes)
    if (phoneme.at("phone") != "sil" && first.size() < 4) first.push_back(phoneme.at("phone"));
  EXPECT_EQ(first, (std::vector<std::string>{"HH", "AH", "L", "OW"}));
}

TEST(Cli, WritesEachLabelFormatByExtension) {
  TempDir dir;
  for (const char* name : {"out.lab", "out.TextGrid", "out.json"}) {
    CommandResult result = run_cli("align " + quoted(kExampleAudio) + " --text-file " + quoted(kExampleText) +
                                   " -q -o " + quoted(dir / name));
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_TRUE(result.err.empty()) << "--quiet printed: " << result.err;
    EXPECT_GT(std::filesystem::file_size(dir / name), 100u) << name;
  }
  EXPECT_NE(read_file(dir / "out.TextGrid").find("ooTextFile"), std::string::npos);
}

TEST(Cli, TimesPhonesFromTextAloneWithoutAudio) {
  CommandResult result = run_cli("align --text 'Hello world' -o -");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  auto phonemes = nlohmann::json::parse(result.out).at("phonemes");
  std::vector<std::string> phones;
  for (const auto& p : phonemes)
    if (p.at("phone") != "sil") phones.push_back(p.at("phone"));
  EXPECT_EQ(phones, (std::vector<std::string>{"HH", "AH", "L", "OW", "W", "ER", "L", "D"}));
}

TEST(Cli, JapaneseTextIsChosenByScript) {
  CommandResult result = run_cli("align --text 'こんにちは' -o -");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  auto timeline = nlohmann::json::parse(result.out);
  EXPECT_EQ(timeline.at("language"), "ja");
}

TEST(Cli, MissingAudioFileIsOneClearLine) {
  TempDir dir;
  CommandResult result = run_cli("align " + quoted(dir / "nope.wav") + " --text hi -o " + quoted(dir / "out.json"));
  expect_one_line_error(result, "nope.wav");
  EXPECT_FALSE(std::filesystem::exists(dir / "out.json"));
}

TEST(Cli, TextFileThatIsNotAudioIsRejected) {
  TempDir dir;
  write_file(dir / "fake.wav", "this is not audio\n");
  CommandResult result = run_cli("align " + quoted(dir / "fake.wav") + " --text hi -o " + quoted(dir / "out.json"));
  expect_one_line_error(result, "fake.wav");
  EXPECT_FALSE(std::filesystem::exists(dir / "out.json"));
}

TEST(Cli, MissingTranscriptIsOneClearLine) {
  CommandResult result = run_cli("align " + quoted(kExampleAudio) + " -o -");
  expect_one_line_error(result, "--text");
}

TEST(Cli, UnknownOutputExtensionNamesTheSupportedOnes) {
  TempDir dir;
  CommandResult result = run_cli("align --text hello -o " + quoted(dir / "out.xyz"));
  expect_one_line_error(result, ".lab");
  EXPECT_FALSE(std::filesystem::exists(dir / "out.xyz"));
}

TEST(Cli, UnwritableOutputFolderIsOneClearLineAndLeavesNothing) {
  TempDir dir;
  CommandResult result = run_cli("align --text hello -o " + quoted(dir / "no/such/dir/out.json"));
  expect_one_line_error(result, "no/such/dir");
}

TEST(Cli, ExistingOutputIsUntouchedWhenTheRunFails) {
  TempDir dir;
  write_file(dir / "out.json", "precious");
  CommandResult result = run_cli("align " + quoted(dir / "missing.wav") + " --text hi -o " + quoted(dir / "out.json"));
  EXPECT_NE(result.exit_code, 0);
  EXPECT_EQ(read_file(dir / "out.json"), "precious");
}

TEST(Cli, TextWithNoWordsIsRejected) {
  CommandResult result = run_cli("align --text '!!! ...' -o -");
  expect_one_line_error(result, "");
}

TEST(Cli, UnknownLanguageIsRejected) {
  CommandResult result = run_cli("align --text hi --lang fr -o -");
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.err.find("lang"), std::string::npos) << result.err;
}

}  // namespace
}  // namespace vocalip::testing
