// Japanese phones from the English phone posteriors (issue 12): the class table (data/recognition/ja_phone_classes.tsv)
// and its parser, and the decoder on Japanese speech made here by Open JTalk and on real speech.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "align/acoustic_model.h"
#include "align/aligner.h"
#include "align/japanese_phone_decoder.h"
#include "align/live_phone_posteriors.h"
#include "align/phone_posteriors.h"
#include "align/phone_recognition.h"
#include "align/streaming_japanese_decoder.h"
#include "align/voice_only_phones.h"
#include "audio/audio.h"
#include "core/error.h"
#include "model/default_model.h"
#include "phones/phone_set.h"
#include "stream/streaming_lip_sync.h"
#include "synth/blend_weights.h"
#include "synth/synthesize.h"
#include "test_support.h"
#include "text/japanese.h"
#include "timing/open_jtalk.h"
#include "training/japanese_speech.h"

namespace vocalip {
namespace {

using testing::shared_data;

std::string error_of(const std::string& tsv) {
  try {
    parse_japanese_phone_classes(tsv, "t.tsv");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// A valid two-class table over two inputs, one tap.
constexpr const char* kSmallTable =
    "# two classes\n"
    "inputs\tAA\tSIL\ntaps\t0\ntap_frames\t1\nfloor\t0.001\n"
    "class\ta\ta\t0\t1\t0\n"
    "class\tsil\tsil\t0\t0\t1\n"
    "transition\ta\tsil\t-0.1\n"
    "transition\tsil\ta\t-0.2\n";

TEST(JapanesePhoneClasses, TheCommittedTableParsesAndEveryClassIsAJapanesePhone) {
  const JapanesePhoneClasses& m = default_japanese_phone_classes();
  EXPECT_EQ(m.inputs, PhonePosteriorScorer().score(Audio{std::vector<float>(16000, 0.0f), 16000}).classes);
  EXPECT_GE(m.names.size(), 10u);
  for (size_t k = 0; k < m.names.size(); ++k) {
    EXPECT_EQ(m.coefficients[k].size(), m.features());
    EXPECT_NE(phone_set(Language::Japanese).find(m.phones[k]), nullptr) << m.phones[k];
  }
  for (const char* vowel : {"a", "i", "u", "e", "o"})
    EXPECT_NE(std::find(m.phones.begin(), m.phones.end(), vowel), m.phones.end()) << vowel;
  // Written back, it is the same table.
  EXPECT_EQ(parse_japanese_phone_classes(japanese_phone_classes_tsv(m, "again"), "again"), m);
}

TEST(JapanesePhoneClasses, ErrorsNameTheFileAndTheLine) {
  EXPECT_EQ(error_of(kSmallTable), "");
  std::string bad = kSmallTable;
  bad.replace(bad.find("\t-0.2"), 5, "\tx");
  EXPECT_EQ(error_of(bad), "t.tsv line 9: 'x' is not a number");
  bad = kSmallTable;
  bad.replace(bad.find("0\t0\t1"), 5, "0\t0");
  EXPECT_EQ(error_of(bad), "t.tsv line 7: a class needs a name, a phone and 3 coefficients (1 + taps x inputs), not 2");
  EXPECT_EQ(error_of(std::string(kSmallTable) + "bias\t1\n"),
            "t.tsv line 10: unknown row 'bias' (expected inputs, taps, tap_frames, floor, class, transition)");
  EXPECT_EQ(error_of(std::string(kSmallTable) + "transition\ta\tsil\t-1\n"), "t.tsv line 10: transition a -> sil is given twice");
  EXPECT_EQ(error_of(std::string(kSmallTable) + "transition\ta\tb\t-1\n"),
            "t.tsv line 10: transition a -> b names a class that is not given");
  EXPECT_EQ(error_of(std::string(kSmallTable) + "transition\ta\ta\t1\n"),
            "t.tsv line 10: a log probability must be at most 0, not 1");
  bad = kSmallTable;
  bad.erase(bad.find("transition\tsil"));
  EXPECT_EQ(error_of(bad), "t.tsv: no transition sil -> a");
  for (const std::string& message : {error_of("class\ta\ta\t0\n"), error_of("inputs\tAA\tAA\n")}) {
    EXPECT_EQ(message.rfind("t.tsv line 1: ", 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(JapanesePhoneClasses, NoFramesIsOnePause) {
  const Timeline t = decode_japanese_phones(FramePosteriors{}, 1.5);
  ASSERT_EQ(t.segments.size(), 1u);
  EXPECT_EQ(t.segments[0].phone, kPause);
  EXPECT_EQ(t.segments[0].end, 1.5);
}

bool is_vowel(const Timeline& t, size_t i) {
  return phone_set(Language::Japanese).at(t.segments[i].phone).kind == PhoneKind::Vowel;
}

// The share of the reference's vowel frames (10 ms) where the other timeline's phone has the same lip group.
double vowel_agreement(const Timeline& reference, const Timeline& other) {
  size_t frames = 0, agree = 0, j = 0;
  for (size_t i = 0; i < reference.segments.size(); ++i) {
    if (!is_vowel(reference, i)) continue;
    for (double t = reference.segments[i].start + 0.005; t < reference.segments[i].end; t += 0.01) {
      while (j + 1 < other.segments.size() && other.segments[j].end <= t) ++j;
      ++frames;
      agree += lip_group(other, j) == lip_group(reference, i);
    }
  }
  return frames ? double(agree) / double(frames) : 0;
}

// Every phone is a Japanese one; segments contiguous from 0 to the end.
void expect_contiguous_japanese(const Timeline& t, double duration) {
  EXPECT_TRUE(t.recognised);
  EXPECT_EQ(t.language, Language::Japanese);
  ASSERT_FALSE(t.segments.empty());
  EXPECT_EQ(t.segments.front().start, 0);
  EXPECT_DOUBLE_EQ(t.segments.back().end, duration);
  for (size_t i = 0; i < t.segments.size(); ++i) {
    EXPECT_NE(phone_set(Language::Japanese).find(t.segments[i].phone), nullptr) << t.segments[i].phone;
    EXPECT_LT(t.segments[i].start, t.segments[i].end);
    if (i > 0) EXPECT_EQ(t.segments[i].start, t.segments[i - 1].end);
  }
}

// A sentence that is none of JSUT's (the classes were learnt from those), spoken here by Open JTalk with its own
// phone labels. It is the voice the classes were learnt from (at other speeds, pitches and all-pass constants).
TEST(JapanesePhoneClasses, OpenJTalkSpeechGivesMostlyTheRightVowels) {
  if (!open_jtalk_available()) GTEST_SKIP() << "Open JTalk is not installed (scripts/setup.sh installs it)";
  testing::TempDir dir;
  const SynthesisedSpeech speech =
      open_jtalk_speak("きょうは、いいてんきですね。まいにち、ぱんをたべます。えきまであるいてごふんです。", dir / "ja.wav");
  const Audio audio = load_audio(speech.wav);
  const Timeline decoded = decode_japanese_phones(PhonePosteriorScorer().score(audio), audio.duration());
  expect_contiguous_japanese(decoded, audio.duration());
  const double classes = vowel_agreement(speech.labels, decoded);
  const double english = vowel_agreement(speech.labels, recognise_phones(audio));
  std::printf("Open JTalk's vowel frames with that vowel recognised: classes %.3f, English phone recognition %.3f\n", classes,
              english);
  EXPECT_GE(classes, 0.8);  // measured 0.871 (0.900 before the table learnt from real voices too)
  EXPECT_GT(classes, english + 0.1);
}

// Live: the same classes and search, fed in pieces; what it commits does not depend on how the audio is cut.
TEST(JapanesePhoneClasses, TheLiveDecoderFindsTheVowelsWhateverThePieces) {
  if (!open_jtalk_available()) GTEST_SKIP() << "Open JTalk is not installed (scripts/setup.sh installs it)";
  testing::TempDir dir;
  const SynthesisedSpeech speech = open_jtalk_speak("まいにち、ぱんをたべます。えきまであるいてごふんです。", dir / "ja.wav");
  const Audio audio = load_audio(speech.wav);
  std::vector<std::int16_t> pcm = to_pcm16(audio.samples);
  // Committing 200 ms behind as it goes; then without commits, in pieces of two sizes.
  Timeline timelines[3];
  for (int run = 0; run < 3; ++run) {
    StreamingJapaneseDecoder decoder;
    const size_t piece = run == 2 ? 517 : 1600;
    for (size_t i = 0; i < pcm.size(); i += piece) {
      decoder.push(std::span(pcm).subspan(i, std::min(piece, pcm.size() - i)));
      const StreamPhones now = decoder.phones(0);
      EXPECT_LE(now.committed_until, now.scored_until);
      if (run == 0) decoder.commit(decoder.scored_until() - 0.2);
    }
    decoder.finish();
    timelines[run].language = Language::Japanese;
    timelines[run].segments = decoder.phones(0).segments;
  }
  ASSERT_FALSE(timelines[0].segments.empty());
  EXPECT_EQ(timelines[1].segments, timelines[2].segments);
  const double agreement = vowel_agreement(speech.labels, timelines[0]);
  std::printf("live: Open JTalk's vowel frames with that vowel recognised %.3f\n", agreement);
  EXPECT_GE(agreement, 0.8);  // measured 0.868 (0.862 before real voices)
  size_t bilabials = 0;
  for (size_t i = 0; i < timelines[0].segments.size(); ++i) bilabials += lip_group(timelines[0], i) == "bilabial";
  EXPECT_GE(bilabials, 2u);  // まいにち ぱん たべます: m, p, b, m
}

// Of Open JTalk's labelled m/b/p, how many the live stream without a transcript (`vocalip stream --lang ja`) shuts a
// rig's mouth at: every vowel weight near 0 (the lips they show at most 0.05 high) within 40 ms of the phone, as
// bench/japanese_voice_only counts them.
// `vocalip stream --lang ja` without a transcript over 16 kHz audio in 100 ms pieces: its weights, and in *committed
// the phones it committed.
WeightTrack stream_japanese(const Audio& audio, Timeline* committed = nullptr) {
  StreamOptions options;
  options.recognised_language = Language::Japanese;
  StreamingLipSync sync(default_model(), options);
  WeightTrack weights{options.synthesis.fps, sync.targets(), std::vector<std::vector<double>>(sync.targets().size())};
  auto add = [&weights](const std::vector<StreamFrame>& frames) {
    for (const StreamFrame& f : frames)
      for (size_t n = 0; n < f.weights.size(); ++n) weights.weights[n].push_back(f.weights[n]);
  };
  const std::span<const float> samples(audio.samples);
  for (size_t i = 0; i < samples.size(); i += 1600)
    add(sync.push(samples.subspan(i, std::min<size_t>(1600, samples.size() - i))));
  add(sync.finish());
  if (committed) *committed = sync.timeline();
  return weights;
}

size_t live_shut_bilabials(const SynthesisedSpeech& speech) {
  const Audio audio = load_audio(speech.wav);
  const WeightTrack weights = stream_japanese(to_mono_resampled(audio.samples, 1, audio.sample_rate));
  const LipTrajectory shown = reproduce_lips(weights, vowel_blend_targets(default_model()));
  size_t shut = 0;
  for (size_t i = 0; i < speech.labels.segments.size(); ++i) {
    if (lip_group(speech.labels, i) != "bilabial") continue;
    const PhoneSegment& s = speech.labels.segments[i];
    bool closed = false;
    for (size_t k = 0; k < shown.samples.size(); ++k)
      closed = closed || (std::abs(shown.time(k) - (s.start + s.end) / 2) <= (s.end - s.start) / 2 + 0.04 &&
                          shown.samples[k].height <= 0.05);
    shut += closed;
  }
  return shut;
}

// The stream's frames follow a new window's phones quickly enough (StreamOptions::japanese_live_seam_seconds) that a
// bilabial the decoder finds late still shuts the mouth.
TEST(JapanesePhoneClasses, TheLiveMouthShutsAtTheBilabials) {
  if (!open_jtalk_available()) GTEST_SKIP() << "Open JTalk is not installed (scripts/setup.sh installs it)";
  testing::TempDir dir;
  const SynthesisedSpeech speech = open_jtalk_speak("まいにち、ぱんをたべます。えきまであるいてごふんです。", dir / "ja.wav");
  size_t bilabials = 0;
  for (size_t i = 0; i < speech.labels.segments.size(); ++i) bilabials += lip_group(speech.labels, i) == "bilabial";
  ASSERT_EQ(bilabials, 5u);                    // まいにち ぱん たべます えきまで: m, p, b, m, m
  EXPECT_GE(live_shut_bilabials(speech), 4u);  // measured 5 (3 at the seam of 0.05 s used before)
}

// The share of the 10 ms frames where two timelines have the same phone.
double same_phone(const Timeline& a, const Timeline& b, double duration) {
  size_t same = 0, frames = 0, i = 0, j = 0;
  for (double t = 0.005; t < duration; t += 0.01, ++frames) {
    while (i + 1 < a.segments.size() && a.segments[i].end <= t) ++i;
    while (j + 1 < b.segments.size() && b.segments[j].end <= t) ++j;
    same += a.segments[i].phone == b.segments[j].phone;
  }
  return frames ? double(same) / double(frames) : 0;
}

// The stream's running cepstral mean starts from Japanese speech's (japanese_cepstral_mean_prior), not the English
// model's: its first seconds' posteriors are then nearer those `animate` scores with the whole recording's mean, and
// the phones it commits are the offline decoder's on more frames.
TEST(JapanesePhoneClasses, TheStreamCommitsTheOfflinePhones) {
  if (!open_jtalk_available()) GTEST_SKIP() << "Open JTalk is not installed (scripts/setup.sh installs it)";
  testing::TempDir dir;
  double same = 0, seconds = 0;
  for (const char* text : {"まいにち、ぱんをたべます。えきまであるいてごふんです。",
                           "きょうは、いいてんきですね。まいにち、ぱんをたべます。えきまであるいてごふんです。"}) {
    const Audio wav = load_audio(open_jtalk_speak(text, dir / "ja.wav").wav);
    const Audio audio = to_mono_resampled(wav.samples, 1, wav.sample_rate);
    Timeline streamed;
    stream_japanese(audio, &streamed);
    const Timeline offline = decode_japanese_phones(PhonePosteriorScorer().score(audio), audio.duration());
    same += same_phone(streamed, offline, audio.duration()) * audio.duration();
    seconds += audio.duration();
  }
  std::printf("the stream's committed phones the offline decoder's on %.3f of the frames\n", same / seconds);
  EXPECT_GE(same / seconds, 0.975);  // measured 0.983 (the English model's prior: 0.959)
}

// Quiet room noise (no speech) through what `animate --lang ja` runs: pauses only, so the mouth rests.
TEST(JapanesePhoneClasses, QuietNoiseIsPausesAndTheMouthRests) {
  Audio noise;
  std::uint32_t state = 12345;
  for (int i = 0; i < 3 * kAlignSampleRate; ++i) {
    state = state * 1664525u + 1013904223u;
    noise.samples.push_back(1e-3f * (float(state >> 8) / float(1 << 24) - 0.5f));
  }
  const VoiceOnlyPhones phones = voice_only_phones(noise, Language::Japanese, true);
  expect_contiguous_japanese(phones.timeline, noise.duration());
  for (const PhoneSegment& s : phones.timeline.segments) EXPECT_EQ(s.phone, kPause) << s.start << "-" << s.end;
  const SynthesisResult result = synthesize(phones.timeline, default_model());
  for (const auto& weights : result.weights.weights)
    for (double w : weights) EXPECT_EQ(w, 0.0);
}

// Real recordings (ja-speech, the development set): the decoded vowels are the forced alignment's of the transcript
// on more of its vowel frames than English phone recognition (what --lang en finds) has. The table has learnt from
// these recordings too (scripts/train_ja_phone_classes.sh), so this is not a held-out figure (README gives those).
TEST(JapanesePhoneClasses, RealSpeechVowelsAgreeWithTheAlignment) {
  VOCALIP_REQUIRE_SHARED_DATA("ja-speech/commonvoice-ja-beatrice-trainer");
  const std::filesystem::path dir = shared_data() / "ja-speech/commonvoice-ja-beatrice-trainer";
  Aligner aligner;
  JapaneseFrontEnd front_end;
  PhonePosteriorScorer scorer;
  double classes = 0, english = 0;
  const char* ids[] = {"common_voice_ja_38833628", "common_voice_ja_38843402", "common_voice_ja_38852485"};
  for (const char* id : ids) {
    const Audio audio = load_audio(dir / (std::string(id) + ".flac"));
    const Timeline aligned = aligner.align(audio, front_end.read(testing::read_file(dir / (std::string(id) + ".txt"))));
    const Timeline decoded = decode_japanese_phones(scorer.score(audio), audio.duration());
    expect_contiguous_japanese(decoded, audio.duration());
    classes += vowel_agreement(aligned, decoded) / 3;
    english += vowel_agreement(aligned, recognise_phones(audio)) / 3;
  }
  std::printf("the alignment's vowel frames with that vowel recognised: classes %.3f, English phone recognition %.3f\n", classes,
              english);
  EXPECT_GE(classes, 0.58);  // measured 0.691 (0.658 before the table learnt from them)
  EXPECT_GT(classes, english);
}

// The phones JapanesePhoneSearch finds in class scores made up frame by frame: a pause, a nasal that scores as n
// by `edge` more than as m, the vowel a, a pause.
std::vector<std::string> decoded_nasal(double edge, const JapaneseDecoderOptions& options) {
  const JapanesePhoneClasses& model = default_japanese_phone_classes();
  auto index = [&](const char* name) {
    return size_t(std::find(model.names.begin(), model.names.end(), name) - model.names.begin());
  };
  std::vector<std::vector<double>> frames;
  auto add = [&](int count, const std::vector<std::pair<const char*, double>>& scores) {
    for (int f = 0; f < count; ++f) {
      std::vector<double> row(model.names.size(), -200);
      for (const auto& [name, score] : scores) row[index(name)] = score;
      frames.push_back(row);
    }
  };
  add(20, {{"sil", 0}});
  add(30, {{"n", 0}, {"m", -edge}});
  add(20, {{"a", 0}});
  add(20, {{"sil", 0}});
  JapanesePhoneSearch search(model, options);
  for (const std::vector<double>& row : frames) search.advance(row.data());
  std::vector<std::string> phones;
  for (size_t c : search.best_path(0, true))
    if (phones.empty() || phones.back() != model.phones[c]) phones.push_back(model.phones[c]);
  return phones;
}

// m gets a larger bonus than b and p (JapaneseDecoderOptions::m_bonus): the classes hear most real m as n or N, so a
// nasal that sounds a little more like n than m is decoded as m, and the mouth shuts; with m's bonus that of b and p
// it is n.
TEST(JapanesePhoneClasses, ANasalNearlyAsLikeMAsNIsDecodedAsM) {
  JapaneseDecoderOptions options;
  ASSERT_GT(options.m_bonus, options.bilabial_bonus);
  // Per frame, the edge of n over m is halfway between the two bonuses (in the scores' units).
  const double edge = (options.m_bonus + options.bilabial_bonus) / 2 / options.score_scale;
  EXPECT_EQ(decoded_nasal(edge, options), (std::vector<std::string>{"sil", "m", "a", "sil"}));
  options.m_bonus = options.bilabial_bonus;
  EXPECT_EQ(decoded_nasal(edge, options), (std::vector<std::string>{"sil", "n", "a", "sil"}));
}

// The live stream's starting cepstral mean (japanese_cepstral_mean_prior) is what it says: the mean of ja-speech's
// utterances' cepstral means, as bench/japanese_voice_only computes and prints it, to the two decimals written.
TEST(JapanesePhoneClasses, TheLiveCepstralPriorIsJaSpeechsMean) {
  VOCALIP_REQUIRE_SHARED_DATA("ja-speech/commonvoice-ja-beatrice-trainer");
  align::AcousticModel acoustic(acoustic_model_directory({}));
  const std::vector<int> senone{0};  // any: only the mean is read
  std::vector<double> sum;
  const std::vector<std::filesystem::path> files = japanese_speech_files(shared_data() / "ja-speech");
  ASSERT_FALSE(files.empty());
  for (const std::filesystem::path& file : files) {
    const Audio audio = load_audio(file);
    acoustic.score(
        audio.samples, [&]() -> const std::vector<int>& { return senone; }, [](const std::int16_t*) {});
    const std::vector<float> mean = acoustic.cepstral_mean();
    sum.resize(mean.size(), 0.0);
    for (size_t i = 0; i < mean.size(); ++i) sum[i] += mean[i];
  }
  const std::vector<float>& prior = japanese_cepstral_mean_prior();
  ASSERT_EQ(prior.size(), sum.size());
  for (size_t i = 0; i < prior.size(); ++i) EXPECT_NEAR(prior[i], sum[i] / double(files.size()), 0.005 + 1e-6) << "c" << i;
}

}  // namespace
}  // namespace vocalip
