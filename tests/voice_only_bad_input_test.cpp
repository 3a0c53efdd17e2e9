// Audio that is not clean speech in the language named, without a transcript (issue 12): music, telephone-rate audio,
// speech in another language, noise into the live stream. Real audio made at test time (sox, espeak-ng), the same
// every run: no crash, valid weights, the mouth at rest where nothing is spoken, and a warning where the recognition
// is known to be unsure (narrow-band audio here; music and noise in unsure_recognition_test.cpp), none on clean speech.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace vocalip::testing {
namespace {

const std::filesystem::path kExampleAudio = std::filesystem::path(VOCALIP_BUILD_DIR) / "examples/hello.wav";

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

size_t lines(const std::string& text) { return static_cast<size_t>(std::count(text.begin(), text.end(), '\n')); }

// animate's JSON weights: every one in [0, 1], `frames` of each; returns the largest.
double checked_weights(const CommandResult& result, size_t frames) {
  EXPECT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json weights = nlohmann::json::parse(result.out).at("weights");
  double largest = 0;
  for (const auto& [target, values] : weights.items()) {
    EXPECT_EQ(values.size(), frames) << target;
    for (double w : values) {
      EXPECT_TRUE(w >= 0 && w <= 1) << target << " " << w;
      largest = std::max(largest, w);
    }
  }
  return largest;
}

TEST(VoiceOnlyBadInput, TelephoneRateAudioIsRecognisedWithAWarningThatCleanSpeechDoesNotGet) {
  TempDir dir;
  const std::filesystem::path narrow = dir / "hello8k.wav";
  ASSERT_EQ(run_shell("sox " + quoted(kExampleAudio) + " -r 8000 " + quoted(narrow)).exit_code, 0);
  const CommandResult aligned = run_cli("align " + quoted(narrow) + " -o -");
  ASSERT_EQ(aligned.exit_code, 0) << aligned.err;
  EXPECT_EQ(lines(aligned.err), 2u) << aligned.err;  // the note that a transcript is better, and the warning
  EXPECT_NE(aligned.err.find("vocalip: warning: the audio has next to nothing above 4 kHz"), std::string::npos) << aligned.err;
  EXPECT_TRUE(nlohmann::json::parse(aligned.out).at("low_confidence").get<bool>());
  // Stored at 44.1 kHz, still narrow band.
  const std::filesystem::path stored = dir / "hello8k_at_44k.wav";
  ASSERT_EQ(run_shell("sox " + quoted(narrow) + " -r 44100 " + quoted(stored)).exit_code, 0);
  EXPECT_TRUE(nlohmann::json::parse(run_cli("align " + quoted(stored) + " -q -o -").out).at("low_confidence").get<bool>());
  // Still speech: the mouth moves (8.04 s at 30 fps).
  EXPECT_GT(checked_weights(run_cli("animate " + quoted(narrow) + " -q -o -"), 242), 0.3);

  const CommandResult wide = run_cli("align " + quoted(kExampleAudio) + " -o -");  // 22.05 kHz
  ASSERT_EQ(wide.exit_code, 0) << wide.err;
  EXPECT_EQ(lines(wide.err), 1u) << wide.err;  // the note alone
  EXPECT_FALSE(nlohmann::json::parse(wide.out).at("low_confidence").get<bool>());
}

// The stream without a transcript warns of narrow-band audio too, once, from its first seconds; wideband gets no warning.
TEST(VoiceOnlyBadInput, TheLiveStreamWarnsOfTelephoneRateAudio) {
  TempDir dir;
  const std::filesystem::path narrow = dir / "hello8k.raw", wide = dir / "hello.raw";
  ASSERT_EQ(run_shell("sox " + quoted(kExampleAudio) + " -r 8000 -t wav - | sox -t wav - -r 16000 -c 1 -b 16 -e signed-integer " +
                      quoted(narrow))
                .exit_code,
            0);
  ASSERT_EQ(run_shell("sox " + quoted(kExampleAudio) + " -r 16000 -c 1 -b 16 -e signed-integer " + quoted(wide)).exit_code, 0);
  const CommandResult telephone = run_shell(std::string("'") + VOCALIP_CLI_PATH + "' stream --format csv < " + quoted(narrow));
  ASSERT_EQ(telephone.exit_code, 0) << telephone.err;
  EXPECT_EQ(lines(telephone.err), 1u) << telephone.err;
  EXPECT_NE(telephone.err.find("vocalip: warning: the audio has next to nothing above 4 kHz"), std::string::npos)
      << telephone.err;
  EXPECT_GT(lines(telephone.out), 200u);  // still animated: 8 s at 30 fps
  const CommandResult wideband = run_shell(std::string("'") + VOCALIP_CLI_PATH + "' stream --format csv < " + quoted(wide));
  ASSERT_EQ(wideband.exit_code, 0) << wideband.err;
  EXPECT_EQ(wideband.err, "");
  const CommandResult with_text =
      run_shell(std::string("'") + VOCALIP_CLI_PATH + "' stream --format csv --text-file " +
                quoted(std::filesystem::path(VOCALIP_SOURCE_DIR) / "examples/hello.txt") + " < " + quoted(narrow));
  ASSERT_EQ(with_text.exit_code, 0) << with_text.err;
  EXPECT_EQ(with_text.err.find("narrow band"), std::string::npos) << with_text.err;
}

TEST(VoiceOnlyBadInput, CleanGridSpeechGetsNoWarning) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/manifest.tsv");
  for (const char* speaker : {"s1", "s2", "s3", "s5", "s26", "s31"}) {  // each speaker's first recording
    std::vector<std::filesystem::path> audio;
    for (const auto& entry : std::filesystem::directory_iterator(shared_data() / "grid" / speaker / "audio"))
      audio.push_back(entry.path());
    ASSERT_FALSE(audio.empty()) << speaker;
    const CommandResult result = run_cli("align " + quoted(*std::min_element(audio.begin(), audio.end())) + " -o -");
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_EQ(lines(result.err), 1u) << speaker << ": " << result.err;
    EXPECT_FALSE(nlohmann::json::parse(result.out).at("low_confidence").get<bool>()) << speaker;
  }
}

TEST(VoiceOnlyBadInput, MusicGivesValidWeightsAndRestsWhereItIsSilent) {
  TempDir dir;
  // Plucked chords C, F, G (guitar-like harmonic tones), then a second of silence.
  const std::filesystem::path music = dir / "music.wav";
  ASSERT_EQ(run_shell("sox -n -r 16000 -c 1 " + quoted(music) +
                      " synth 1 pluck C3 pluck E4 pluck G4 : synth 1 pluck F3 pluck A4 pluck C5 : synth 1 pluck G3 pluck B4 "
                      "pluck D5 : synth 1 sine 0 vol 0")
                .exit_code,
            0);
  for (const char* lang : {"", " --lang ja"}) {
    const CommandResult result = run_cli("animate " + quoted(music) + lang + " -q -o -");
    checked_weights(result, 121);  // 4 s at 30 fps
    // The trailing second of silence is the mouth at rest (the last 0.5 s: the weights' Gaussians reach into the rest).
    const nlohmann::json weights = nlohmann::json::parse(result.out).at("weights");
    for (const auto& [target, values] : weights.items())
      for (size_t k = 106; k < values.size(); ++k) EXPECT_EQ(values[k].get<double>(), 0.0) << target << lang << " frame " << k;
  }
}

TEST(VoiceOnlyBadInput, SpeechInAnotherLanguageStillMovesTheMouth) {
  TempDir dir;
  const std::filesystem::path german = dir / "german.wav", japanese = dir / "japanese.wav";
  ASSERT_EQ(run_shell("espeak-ng -v de -s 150 -w " + quoted(german) + " 'Guten Tag, wie geht es Ihnen heute?'").exit_code, 0);
  ASSERT_EQ(run_shell("espeak-ng -v ja -s 150 -w " + quoted(japanese) + " 'こんにちは。きょうはいいてんきですね。'").exit_code,
            0);
  // German recognised as English and as Japanese phones, Japanese as English: speech, so the mouth moves.
  for (const auto& [audio, lang] : {std::pair{german, ""}, std::pair{german, " --lang ja"}, std::pair{japanese, " --lang en"}}) {
    const CommandResult result = run_cli("animate " + quoted(audio) + lang + " -q -o -");
    ASSERT_EQ(result.exit_code, 0) << result.err;
    const nlohmann::json weights = nlohmann::json::parse(result.out).at("weights");
    double largest = 0;
    for (const auto& [target, values] : weights.items())
      for (double w : values) {
        EXPECT_TRUE(w >= 0 && w <= 1) << target;
        largest = std::max(largest, w);
      }
    EXPECT_GT(largest, 0.3) << audio << lang;
  }
}

// Room tone, moderate white and pink noise and loud brown noise: the mouth at rest. Loud white and pink noise (vol 0.3)
// open it for a moment: a provisional vowel of the live phone loop, gone a frame later, to 0.39 / 0.30 for 2 frames
// at 30 fps when this was written (before the live regression, PocketSphinx's recogniser: white noise 0.17 for 2 frames,
// pink noise none), where the offline loop over the same noise finds no vowel.
TEST(VoiceOnlyBadInput, NoiseIntoTheLiveStreamIsTheMouthAtRest) {
  TempDir dir;
  for (const char* noise : {"whitenoise vol 0.002", "whitenoise vol 0.05", "pinknoise vol 0.1", "brownnoise vol 0.3",
                            "whitenoise vol 0.3", "pinknoise vol 0.3"}) {
    const bool loud =
        std::string(noise).find("vol 0.3") != std::string::npos && std::string(noise).find("brown") == std::string::npos;
    const std::filesystem::path raw = dir / "noise.raw";
    ASSERT_EQ(run_shell("sox -R -n -r 16000 -c 1 -b 16 -e signed-integer " + quoted(raw) + " synth 2 " + noise).exit_code, 0);
    const CommandResult result = run_shell(std::string("'") + VOCALIP_CLI_PATH + "' stream --format csv < " + quoted(raw));
    ASSERT_EQ(result.exit_code, 0) << result.err;
    EXPECT_EQ(lines(result.out), 62u);  // the header, then 61 frames (2 s at 30 fps)
    std::istringstream rows(result.out);
    std::string row;
    std::getline(rows, row);  // time,a,i,u,e,o,width,height
    int open = 0;
    while (std::getline(rows, row)) {
      std::istringstream fields(row);
      std::string field;
      std::getline(fields, field, ',');
      double largest = 0;
      for (int n = 0; n < 5 && std::getline(fields, field, ','); ++n) largest = std::max(largest, std::stod(field));
      if (!loud) EXPECT_EQ(largest, 0.0) << noise << ": " << row;
      EXPECT_LT(largest, 0.5) << noise << ": " << row;
      open += largest > 0.05;
    }
    EXPECT_LE(open, loud ? 3 : 0) << noise;
  }
}

}  // namespace
}  // namespace vocalip::testing
