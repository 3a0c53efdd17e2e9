// The warning where the recognition from the voice alone is unsure (align/recognition_confidence.h, issue 12): music and
// loud noise warn, offline (`animate`, `align`, `batch`) and live (`stream`, from its first seconds) alike, and the
// animation is still written; speech in the language named does not. Real audio: music and noise made with sox at
// test time, speech from espeak-ng, Open JTalk and ../shared/data (skipped where it is absent).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "align/recognition_confidence.h"
#include "test_support.h"
#include "timing/open_jtalk.h"

namespace vocalip::testing {
namespace {

const std::filesystem::path kExampleAudio = std::filesystem::path(VOCALIP_BUILD_DIR) / "examples/hello.wav";
const std::string kWarning = std::string("vocalip: warning: ") + kUnsureRecognitionWarning;

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The audio as raw 16 kHz s16le through `vocalip stream` (extra: its options).
CommandResult streamed(const std::filesystem::path& audio, const TempDir& dir, const std::string& extra = "") {
  const std::filesystem::path raw = dir / "stream.raw";
  EXPECT_EQ(run_shell("sox " + quoted(audio) + " -r 16000 -c 1 -b 16 -e signed-integer -t raw " + quoted(raw)).exit_code, 0);
  return run_shell(std::string("'") + VOCALIP_CLI_PATH + "' stream --format csv" + extra + " < " + quoted(raw));
}

// One second of a 440 Hz tone: sound_in_pauses counts its frames in the timeline's pauses, and no quiet frame.
TEST(UnsureRecognition, TheShareIsOfTheSoundingFramesInPauses) {
  Audio audio;
  for (int i = 0; i < 16000; ++i) audio.samples.push_back(float(0.3 * std::sin(2 * M_PI * 440 * i / 16000.0)));
  Timeline timeline;
  timeline.segments = {{0, 0.25, kPause, ""}, {0.25, 1, "AA", ""}};
  EXPECT_NEAR(sound_in_pauses(audio, timeline), 0.25, 0.011);
  timeline.segments = {{0, 1, kPause, ""}};
  EXPECT_EQ(sound_in_pauses(audio, timeline), 1.0);
  // The second half 30 dB quieter: outside the range counted, so the pause over it counts for nothing.
  for (size_t i = 8000; i < audio.samples.size(); ++i) audio.samples[i] *= 0.0316f;
  timeline.segments = {{0, 0.5, "AA", ""}, {0.5, 1, kPause, ""}};
  EXPECT_EQ(sound_in_pauses(audio, timeline), 0.0);
  // Room tone below the floor, whatever the phones: nothing sounds.
  for (float& s : audio.samples) s *= 0.01f;
  timeline.segments = {{0, 1, kPause, ""}};
  EXPECT_EQ(sound_in_pauses(audio, timeline), 0.0);
}

TEST(UnsureRecognition, MusicWarnsOfflineAndLiveAndIsStillAnimated) {
  TempDir dir;
  // A melody with harmonics over drums of noise bursts, 4.5 s.
  const std::filesystem::path melody = dir / "melody.wav", drums = dir / "drums.wav", music = dir / "music.wav";
  std::string notes;
  for (const char* note : {"C4", "D4", "E4", "F4", "G4", "A4", "B4", "C5", "B4", "A4", "G4", "F4", "E4", "D4", "C4"})
    notes += std::string(notes.empty() ? "" : " :") + " synth 0.3 sawtooth " + note + " fade 0.01 0.3 0.05";
  ASSERT_EQ(run_shell("sox -R -n -r 16000 -c 1 -b 16 " + quoted(melody) + notes + " vol 0.5").exit_code, 0);
  ASSERT_EQ(run_shell("sox -R -n -r 16000 -c 1 -b 16 " + quoted(drums) +
                      " synth 0.05 whitenoise fade 0 0.05 0.04 pad 0 0.2 : synth 0.12 brownnoise fade 0 0.12 0.1 pad 0 0.13 "
                      "repeat 8")
                .exit_code,
            0);
  ASSERT_EQ(run_shell("sox -R -m " + quoted(melody) + " " + quoted(drums) + " " + quoted(music)).exit_code, 0);

  for (const char* lang : {"en", "ja"}) {
    const std::filesystem::path out = dir / (std::string("music_") + lang + ".json");
    const CommandResult animated = run_cli("animate " + quoted(music) + " --lang " + lang + " -o " + quoted(out));
    ASSERT_EQ(animated.exit_code, 0) << animated.err;
    EXPECT_EQ(count(animated.err, kWarning), 1u) << lang << ": " << animated.err;
    EXPECT_EQ(nlohmann::json::parse(read_file(out)).at("weights").at("a").size(), 136u);  // 4.5 s at 30 fps
    // --progress json: the warning as an event, and no plain line.
    const CommandResult events = run_cli("animate " + quoted(music) + " --lang " + lang + " --progress json -o -");
    ASSERT_EQ(events.exit_code, 0) << events.err;
    EXPECT_EQ(count(events.err, nlohmann::json{{"event", "warning"}, {"warning", kUnsureRecognitionWarning}}.dump()), 1u)
        << events.err;
    EXPECT_EQ(count(events.err, "vocalip: warning"), 0u) << events.err;
    // Live, from the first seconds: the same verdict, once, and every frame out.
    const CommandResult live = streamed(music, dir, std::string(" --lang ") + lang);
    ASSERT_EQ(live.exit_code, 0) << live.err;
    EXPECT_EQ(live.err, kWarning + "\n");
    EXPECT_EQ(count(live.out, "\n"), 137u);  // the header and 136 frames
  }
  // align without text (PocketSphinx's phones; the loop runs for the check): the warning and low_confidence.
  const CommandResult aligned = run_cli("align " + quoted(music) + " -o -");
  ASSERT_EQ(aligned.exit_code, 0) << aligned.err;
  EXPECT_EQ(count(aligned.err, kWarning), 1u) << aligned.err;
  EXPECT_TRUE(nlohmann::json::parse(aligned.out).at("low_confidence").get<bool>());
  // batch: the line's event carries it, and the line is done.
  std::filesystem::create_directories(dir / "folder");
  std::filesystem::copy_file(music, dir / "folder/music.wav");
  const CommandResult batch =
      run_cli("batch " + quoted(dir / "folder") + " --output-dir " + quoted(dir / "anim") + " --jobs 1 --progress json");
  ASSERT_EQ(batch.exit_code, 0) << batch.err;
  EXPECT_EQ(count(batch.err, std::string("\"warning\":\"") + kUnsureRecognitionWarning + "\""), 1u) << batch.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "anim/music.json"));
}

// Loud white and pink noise warn, offline and live alike (the mouth rests offline, but opens for a moment live:
// voice_only_bad_input_test.cpp); room tone, below the floor of what sounds, does not.
TEST(UnsureRecognition, LoudNoiseWarnsAndRoomToneDoesNot) {
  TempDir dir;
  for (const char* noise : {"whitenoise vol 0.002", "whitenoise vol 0.3", "pinknoise vol 0.3"}) {
    const bool loud = std::string(noise).find("0.3") != std::string::npos;
    const std::filesystem::path audio = dir / "noise.wav";
    ASSERT_EQ(run_shell("sox -R -n -r 16000 -c 1 -b 16 " + quoted(audio) + " synth 4 " + noise).exit_code, 0);
    const CommandResult offline = run_cli("animate " + quoted(audio) + " -o -");
    ASSERT_EQ(offline.exit_code, 0) << offline.err;
    EXPECT_EQ(count(offline.err, kWarning), loud ? 1u : 0u) << noise << ": " << offline.err;
    const CommandResult live = streamed(audio, dir);
    ASSERT_EQ(live.exit_code, 0) << live.err;
    EXPECT_EQ(live.err, loud ? kWarning + "\n" : "") << noise;
  }
}

// Speech in the language named: no warning, offline or live. espeak-ng English and Open JTalk Japanese here; the real
// speech of ../shared/data below.
TEST(UnsureRecognition, SpeechInTheLanguageNamedGetsNoWarning) {
  TempDir dir;
  std::vector<std::pair<std::filesystem::path, std::string>> speech = {{kExampleAudio, "en"}};
  if (open_jtalk_available()) {
    open_jtalk_speak("あしたの朝、駅の前で友達と会う約束をしています。", dir / "japanese.wav");
    speech.push_back({dir / "japanese.wav", "ja"});
  }
  for (const auto& [audio, lang] : speech) {
    const CommandResult offline = run_cli("animate " + quoted(audio) + " --lang " + lang + " -o -");
    ASSERT_EQ(offline.exit_code, 0) << offline.err;
    EXPECT_EQ(count(offline.err, "warning"), 0u) << audio << ": " << offline.err;
    const CommandResult live = streamed(audio, dir, " --lang " + lang);
    ASSERT_EQ(live.exit_code, 0) << live.err;
    EXPECT_EQ(live.err, "") << audio;
  }
}

TEST(UnsureRecognition, RealSpeechInTheLanguageNamedGetsNoWarning) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/manifest.tsv");
  VOCALIP_REQUIRE_SHARED_DATA("ja-speech");
  std::vector<std::pair<std::filesystem::path, std::string>> speech;
  for (const char* speaker : {"s1", "s2", "s3", "s5", "s26", "s31"}) {  // each speaker's first recording
    std::vector<std::filesystem::path> audio;
    for (const auto& entry : std::filesystem::directory_iterator(shared_data() / "grid" / speaker / "audio"))
      audio.push_back(entry.path());
    ASSERT_FALSE(audio.empty()) << speaker;
    speech.push_back({*std::min_element(audio.begin(), audio.end()), "en"});
  }
  for (const auto& entry : std::filesystem::recursive_directory_iterator(shared_data() / "ja-speech"))
    if (entry.path().extension() == ".flac") speech.push_back({entry.path(), "ja"});
  ASSERT_GE(speech.size(), 24u);
  TempDir dir;
  for (const auto& [audio, lang] : speech) {
    const CommandResult offline = run_cli("animate " + quoted(audio) + " --lang " + lang + " -o -");
    ASSERT_EQ(offline.exit_code, 0) << offline.err;
    EXPECT_EQ(count(offline.err, "warning"), 0u) << audio << ": " << offline.err;
  }
  // Live, from the first seconds: a GRID speaker and two Japanese speakers.
  for (size_t i : {size_t(0), size_t(6), speech.size() - 1}) {
    const CommandResult live = streamed(speech[i].first, dir, " --lang " + speech[i].second);
    ASSERT_EQ(live.exit_code, 0) << live.err;
    EXPECT_EQ(live.err, "") << speech[i].first;
  }
}

}  // namespace
}  // namespace vocalip::testing
