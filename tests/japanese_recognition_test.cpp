// Japanese phones from the voice alone (`--lang ja` without a transcript) through what every command runs:
// voice_only_phones (`animate`, `align`, `batch`) and the stream, both the Japanese phone classes
// (align/japanese_phone_decoder.h; their accuracy: tests/japanese_phone_classes_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "align/phone_recognition.h"
#include "align/voice_only_phones.h"
#include "audio/audio.h"
#include "model/default_model.h"
#include "phones/phone_set.h"
#include "stream/streaming_lip_sync.h"
#include "synth/synthesize.h"
#include "test_support.h"

namespace vocalip {
namespace {

std::string quoted_path(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

// "Hello. Today is fine weather, isn't it. Every day I eat bread." in kana (espeak-ng's Japanese voice reads
// kana, not kanji): five vowels, and m, p, b.
constexpr const char* kKanaSentence = "こんにちは。きょうは いい てんき ですね。まいにち ぱんを たべます。";

// Japanese speech synthesised by espeak-ng at test time (16 kHz).
Audio espeak_japanese(const testing::TempDir& dir) {
  const std::filesystem::path wav = dir / "ja.wav";
  const testing::CommandResult made =
      testing::run_shell("espeak-ng -v ja -s 150 -w " + quoted_path(wav) + " '" + kKanaSentence + "'");
  EXPECT_EQ(made.exit_code, 0) << made.err;
  const Audio audio = load_audio(wav);
  return to_mono_resampled(audio.samples, 1, audio.sample_rate);
}

bool is_vowel(const Timeline& t, size_t i) {
  return phone_set(Language::Japanese).at(t.segments[i].phone).kind == PhoneKind::Vowel;
}

// Every phone is one of the Japanese phone set; returns how many segments are vowels and how many bilabials.
std::pair<size_t, size_t> expect_japanese_phones(const Timeline& timeline) {
  EXPECT_EQ(timeline.language, Language::Japanese);
  size_t vowels = 0, bilabials = 0;
  for (size_t i = 0; i < timeline.segments.size(); ++i) {
    EXPECT_NE(phone_set(Language::Japanese).find(timeline.segments[i].phone), nullptr) << timeline.segments[i].phone;
    if (!phone_set(Language::Japanese).find(timeline.segments[i].phone)) continue;
    vowels += is_vowel(timeline, i);
    bilabials += lip_group(timeline, i) == "bilabial";
  }
  return {vowels, bilabials};
}

// Digital silence (all samples 0, as a caller's buffer may be; load_audio turns such files away) is one pause in
// either language: the acoustic model alone hears OY in all-zero frames.
TEST(JapaneseRecognition, SilenceIsOnePauseAndTheMouthStaysAtRest) {
  Audio silence;
  silence.samples.assign(3 * kAlignSampleRate, 0.0f);
  for (Language language : {Language::Japanese, Language::English}) {
    const VoiceOnlyPhones phones = voice_only_phones(silence, language, true);
    const Timeline& timeline = phones.timeline;
    EXPECT_TRUE(timeline.recognised);
    EXPECT_EQ(timeline.language, language);
    ASSERT_EQ(timeline.segments.size(), 1u);
    EXPECT_EQ(timeline.segments[0].phone, kPause);
    EXPECT_EQ(timeline.segments[0].end, 3.0);
    SynthesisOptions options;
    if (phones.posteriors) options.posteriors = &*phones.posteriors;
    const SynthesisResult result = synthesize(timeline, default_model(), options);
    for (const auto& weights : result.weights.weights)
      for (double w : weights) EXPECT_EQ(w, 0.0);
  }
}

TEST(JapaneseRecognition, SynthesisedJapaneseSpeechGivesJapanesePhones) {
  testing::TempDir dir;
  const Audio audio = espeak_japanese(dir);
  const Timeline timeline = voice_only_phones(audio, Language::Japanese, true).timeline;
  EXPECT_TRUE(timeline.recognised);
  const auto [vowels, bilabials] = expect_japanese_phones(timeline);
  // 24 morae, every one with its vowel; まいにち ぱん たべます: m, p, b, m (recognised: one of them).
  EXPECT_GE(vowels, 15u);
  EXPECT_GE(bilabials, 1u);
  // English recognition of the same audio finds ARPAbet phones, which are no Japanese ones.
  const Timeline english = recognise_phones(audio);
  EXPECT_TRUE(std::any_of(english.segments.begin(), english.segments.end(),
                          [](const PhoneSegment& s) { return !phone_set(Language::Japanese).find(s.phone); }));
}

TEST(JapaneseRecognition, TheStreamWithoutTextGivesJapanesePhones) {
  testing::TempDir dir;
  const Audio audio = espeak_japanese(dir);
  std::vector<std::int16_t> pcm = to_pcm16(audio.samples);
  StreamOptions options;
  options.recognised_language = Language::Japanese;
  StreamingLipSync sync(default_model(), options);
  size_t frames = 0;
  for (size_t i = 0; i < pcm.size(); i += 1600)
    frames += sync.push(std::span(pcm).subspan(i, std::min<size_t>(1600, pcm.size() - i))).size();
  frames += sync.finish().size();
  EXPECT_EQ(frames, size_t(std::floor(audio.duration() * 30 + 1e-9)) + 1);
  const auto [vowels, bilabials] = expect_japanese_phones(sync.timeline());
  EXPECT_GE(vowels, 15u);
  EXPECT_GE(bilabials, 1u);
}

// vocalip stream --lang ja without text: Japanese recognition, so other frames than English recognition's.
TEST(JapaneseRecognition, TheStreamCommandTakesLangJaWithoutText) {
  testing::TempDir dir;
  const std::string pcm = "espeak-ng -v ja -s 150 --stdout '" + std::string(kKanaSentence) +
                          "' | sox -t wav - -t raw -r 16000 -e signed -b 16 -c 1 - | " + quoted_path(VOCALIP_CLI_PATH) +
                          " stream";
  const testing::CommandResult japanese = testing::run_shell(pcm + " --lang ja"),
                               english = testing::run_shell(pcm + " --lang en");
  ASSERT_EQ(japanese.exit_code, 0) << japanese.err;
  ASSERT_EQ(english.exit_code, 0) << english.err;
  EXPECT_EQ(japanese.err, "");
  EXPECT_EQ(std::count(japanese.out.begin(), japanese.out.end(), '\n'), std::count(english.out.begin(), english.out.end(), '\n'));
  EXPECT_GT(std::count(japanese.out.begin(), japanese.out.end(), '\n'), 100);  // 30 fps, about 5 s
  EXPECT_NE(japanese.out, english.out);
}

TEST(JapaneseRecognition, TheCliRecognisesJapanesePhonesWithLangJaAndSaysWhichLanguage) {
  testing::TempDir dir;
  const std::filesystem::path wav = dir / "ja.wav";
  ASSERT_EQ(testing::run_shell("espeak-ng -v ja -s 150 -w " + quoted_path(wav) + " '" + kKanaSentence + "'").exit_code, 0);
  testing::CommandResult result = testing::run_cli("align " + quoted_path(wav) + " --lang ja -o -");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err.rfind("vocalip: note: no transcript, so Japanese phones are recognised", 0), 0u) << result.err;
  const nlohmann::json timeline = nlohmann::json::parse(result.out);
  EXPECT_TRUE(timeline.at("recognised").get<bool>());
  size_t vowels = 0;
  for (const auto& p : timeline.at("phonemes")) {
    const std::string phone = p.at("phone");
    ASSERT_NE(phone_set(Language::Japanese).find(phone), nullptr) << phone;
    vowels += phone_set(Language::Japanese).at(phone).kind == PhoneKind::Vowel;
  }
  EXPECT_GE(vowels, 15u);

  // auto has no script to read without text: English, and the note says so.
  result = testing::run_cli("align " + quoted_path(wav) + " -o -");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err.rfind("vocalip: note: no transcript, so English phones are recognised", 0), 0u) << result.err;
  EXPECT_NE(result.err.find("--lang ja"), std::string::npos) << result.err;
}

// batch: a manifest line without text recognises the phones of its lang column (auto: English).
TEST(JapaneseRecognition, BatchLinesWithoutTextRecogniseTheirLanguage) {
  testing::TempDir dir;
  const std::filesystem::path wav = dir / "ja.wav";
  ASSERT_EQ(testing::run_shell("espeak-ng -v ja -s 150 -w " + quoted_path(wav) + " '" + kKanaSentence + "'").exit_code, 0);
  testing::write_file(dir / "lines.csv", "audio,lang,output\n" + wav.string() + ",ja," + (dir / "ja.json").string() + "\n" +
                                             wav.string() + ",auto," + (dir / "auto.json").string() + "\n");
  const testing::CommandResult result = testing::run_cli("batch " + quoted_path(dir / "lines.csv") + " --jobs 1");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  auto phones = [&](const std::string& name) {
    std::vector<std::string> out;
    const nlohmann::json animation = nlohmann::json::parse(testing::read_file(dir / name));
    for (const auto& p : animation.at("phonemes")) out.push_back(p.at("phone"));
    return out;
  };
  const std::vector<std::string> japanese = phones("ja.json"), english = phones("auto.json");
  EXPECT_TRUE(
      std::all_of(japanese.begin(), japanese.end(), [](const std::string& p) { return phone_set(Language::Japanese).find(p); }));
  EXPECT_TRUE(std::any_of(english.begin(), english.end(), [](const std::string& p) {
    return !phone_set(Language::Japanese).find(p);
  })) << ::testing::PrintToString(english);
}

}  // namespace
}  // namespace vocalip
