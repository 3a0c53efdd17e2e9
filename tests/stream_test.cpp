#include "stream/streaming_lip_sync.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <sys/wait.h>

#include "align/streaming_recogniser.h"
#include "audio/audio.h"
#include "core/error.h"
#include "model/default_model.h"
#include "training/grid_corpus.h"
#include "phones/phone_set.h"
#include "synth/synthesize.h"
#include "text/english.h"
#include "test_support.h"

namespace vocalip {
namespace {

using testing::shared_data;

struct Utterance {
  std::vector<std::int16_t> pcm;
  Transcript transcript;
  double duration = 0;
};

// A held-out GRID s1 sentence (validation split: never trained on).
Utterance grid_held_out(size_t which) {
  const auto grid = shared_data() / "grid";
  const std::vector<GridUtteranceId> ids = grid_utterances(grid, GridSplit::ValidationSentences);
  const GridUtteranceId& id = ids.at(which);
  const Audio audio = load_audio(grid / id.speaker / "audio" / (id.id + ".flac"));
  return {to_pcm16(audio.samples), grid_transcript(id.transcript), audio.duration()};
}

// Every frame of the stream, the audio pushed in pieces of `chunk` samples, then finished.
std::vector<StreamFrame> stream_all(StreamingLipSync& sync, const std::vector<std::int16_t>& pcm, size_t chunk) {
  std::vector<StreamFrame> frames;
  for (size_t i = 0; i < pcm.size(); i += chunk) {
    auto out = sync.push(std::span(pcm).subspan(i, std::min(chunk, pcm.size() - i)));
    frames.insert(frames.end(), out.begin(), out.end());
  }
  auto out = sync.finish();
  frames.insert(frames.end(), out.begin(), out.end());
  return frames;
}

std::vector<StreamFrame> stream(const Utterance& u, size_t chunk, const StreamOptions& options = {}) {
  StreamingLipSync sync(default_model(), u.transcript, options);
  return stream_all(sync, u.pcm, chunk);
}

Audio as_audio(const std::vector<std::int16_t>& pcm) {
  Audio audio;
  audio.samples.resize(pcm.size());
  for (size_t i = 0; i < pcm.size(); ++i) audio.samples[i] = float(pcm[i]) / 32767;
  return audio;
}

// Frames out in pieces of 1 sample, one frame shift, 4096 samples and all at once are the same frames.
TEST(Stream, FramesDoNotDependOnChunkSize) {
  VOCALIP_REQUIRE_SHARED_DATA("grid");
  const Utterance u = grid_held_out(1);
  const std::vector<StreamFrame> whole = stream(u, u.pcm.size());
  ASSERT_FALSE(whole.empty());
  for (size_t chunk : {size_t(1), size_t(160), size_t(4096), size_t(333)}) {
    const std::vector<StreamFrame> frames = stream(u, chunk);
    ASSERT_EQ(frames.size(), whole.size()) << chunk;
    for (size_t k = 0; k < frames.size(); ++k) {
      ASSERT_EQ(frames[k].index, whole[k].index);
      ASSERT_EQ(frames[k].weights, whole[k].weights) << "chunk " << chunk << " frame " << k;
      ASSERT_EQ(frames[k].lip, whole[k].lip);
    }
  }
}

// Frame k is out as soon as the audio to k / fps + lookahead is in, never before; finish() gives the rest, as
// many frames as synthesize() would for the whole audio.
TEST(Stream, FramesComeOutAfterTheLookaheadAndFinishFlushes) {
  VOCALIP_REQUIRE_SHARED_DATA("grid");
  const Utterance u = grid_held_out(2);
  for (double lookahead : {0.0, 0.15, 0.4}) {
    StreamOptions options;
    options.lookahead = lookahead;
    StreamingLipSync sync(default_model(), u.transcript, options);
    size_t out = 0, pushed = 0;
    for (size_t chunk = 1; pushed < u.pcm.size(); chunk = chunk * 3 % 997 + 1) {
      const size_t n = std::min(chunk, u.pcm.size() - pushed);
      for (const StreamFrame& f : sync.push(std::span(u.pcm).subspan(pushed, n))) ASSERT_EQ(f.index, out++);
      pushed += n;
      const double arrived = double(pushed) / kAlignSampleRate;
      // Every frame with t + lookahead <= arrived is out, and none later than that.
      const double due = std::floor((arrived - lookahead) * 30 + 1e-9) + 1;
      ASSERT_EQ(double(out), std::max(0.0, due)) << "after " << pushed << " samples, lookahead " << lookahead;
    }
    for (const StreamFrame& f : sync.finish()) ASSERT_EQ(f.index, out++);
    EXPECT_EQ(out, size_t(std::floor(u.duration * 30 + 1e-9)) + 1);
  }
}

// Weights within [0, 1] that move as lips do (no jump where synthesis windows meet), the mouth closed at the
// p/b/m (of the offline alignment), and close to the offline result of the same audio and text.
TEST(Stream, WeightsAreBoundedContinuousCloseAtBilabialsAndFollowOffline) {
  VOCALIP_REQUIRE_SHARED_DATA("grid");
  Aligner aligner;
  std::vector<double> streamed_height, offline_height;
  size_t bilabials = 0, closed = 0;
  // Sum of squared second differences of the weights: where one synthesis window's result meets the next
  // without blending, the frames jump and this triples (measured: 3.0 times the offline result's with no
  // blending, 1.5 times with the default seam time).
  double roughness = 0, offline_roughness = 0;
  for (size_t which : {3, 5, 7}) {
    const Utterance u = grid_held_out(which);
    const std::vector<StreamFrame> frames = stream(u, 512);
    const Timeline timeline = aligner.align(as_audio(u.pcm), u.transcript);
    const SynthesisResult offline = synthesize(timeline, default_model());
    ASSERT_EQ(frames.size(), offline.weights.frames());
    WeightTrack track{30, offline.weights.targets, std::vector<std::vector<double>>(offline.targets.size())};
    for (const StreamFrame& f : frames)
      for (size_t n = 0; n < f.weights.size(); ++n) {
        ASSERT_TRUE(f.weights[n] >= 0 && f.weights[n] <= 1) << f.weights[n];
        track.weights[n].push_back(f.weights[n]);
      }
    for (size_t k = 1; k + 1 < frames.size(); ++k)
      for (size_t n = 0; n < track.weights.size(); ++n) {
        roughness += std::pow(track.weights[n][k + 1] - 2 * track.weights[n][k] + track.weights[n][k - 1], 2);
        const auto& w = offline.weights.weights[n];
        offline_roughness += std::pow(w[k + 1] - 2 * w[k] + w[k - 1], 2);
      }
    const LipTrajectory shown = reproduce_lips(track, offline.targets);
    for (size_t k = 0; k < frames.size(); ++k) {
      streamed_height.push_back(shown.samples[k].height);
      offline_height.push_back(offline.reproduction.samples[k].height);
    }
    // At the middle of each offline p/b/m segment, the streamed mouth is closed or closing.
    for (size_t s = 0; s < timeline.segments.size(); ++s) {
      if (lip_group(timeline, s) != "bilabial") continue;
      ++bilabials;
      const PhoneSegment& b = timeline.segments[s];
      const size_t k = size_t(std::lround((b.start + b.end) / 2 * 30));
      double lowest = 1e9;
      for (size_t j = k > 2 ? k - 2 : 0; j <= std::min(k + 2, frames.size() - 1); ++j) lowest = std::min(lowest, shown.samples[j].height);
      closed += lowest <= 0.15;
    }
  }
  EXPECT_LT(roughness, 2 * offline_roughness) << roughness << " vs offline " << offline_roughness;
  // Every bilabial closes (6 of 6, and r 0.978, when this was written; a first word the stream misplaces is pinned by
  // Stream.TheFirstWordStartsWhereTheVoiceDoesNotWithTheStream).
  EXPECT_GE(bilabials, 6u);
  EXPECT_EQ(closed, bilabials);
  EXPECT_GT(testing::correlation(streamed_height, offline_height), 0.9);
}

// A stream's first frames are scored before its running cepstral mean has settled, and there the path starting in
// the first word can beat the leading pause for a few frames: committed, the word's first phone stretched over the
// whole pause and the mouth opened for its vowel before the speaker did (a bilabial first word lost its closure:
// GRID's "bin ..." of speakers s3 and s5). The first word starts where the offline alignment has it, for every
// utterance of the speakers s1 is not that begins with a bilabial, 0.4 s or more into the recording.
TEST(Stream, TheFirstWordStartsWhereTheVoiceDoesNotWithTheStream) {
  VOCALIP_REQUIRE_SHARED_DATA("grid");
  const auto grid = shared_data() / "grid";
  Aligner aligner;
  size_t checked = 0;
  for (const GridUtteranceId& id : grid_utterances(grid, GridSplit::Training)) {
    if (id.speaker == kGridMainSpeaker || id.transcript.rfind("b", 0) != 0) continue;
    const Audio audio = load_audio(grid / id.speaker / "audio" / (id.id + ".flac"));
    const Utterance u{to_pcm16(audio.samples), grid_transcript(id.transcript), audio.duration()};
    const Timeline offline = aligner.align(as_audio(u.pcm), u.transcript);
    if (offline.segments.front().phone != kPause || offline.segments.front().end < 0.4) continue;
    StreamingLipSync sync(default_model(), u.transcript);
    stream_all(sync, u.pcm, 1600);
    const Timeline streamed = sync.timeline();
    auto first_vowel = [](const Timeline& t) {
      return *std::find_if(t.segments.begin(), t.segments.end(), [&](const PhoneSegment& s) {
        return s.phone != kPause && phone_set(t.language).at(s.phone).kind == PhoneKind::Vowel;
      });
    };
    const PhoneSegment offline_first = first_vowel(offline), streamed_first = first_vowel(streamed);
    EXPECT_NEAR(streamed_first.start, offline_first.start, 0.05) << id.speaker << " " << id.id << ": " << id.transcript;
    ++checked;
  }
  EXPECT_GE(checked, 10u);
}

// Without a transcript, the lips come from the voice alone: the frames still do not depend on the pieces the audio
// comes in, stay in [0, 1], and follow the lips of the offline result with the transcript of the same audio better
// than the stream did before the live regression (the height, the lip trajectory and the one the weights show, on
// these sentences: r 0.850 and 0.771 when this was written, 0.843 for the shown height with the slower seam and
// fewer closures of before StreamOptions::live_seam_seconds; 0.731 and 0.736 with the expected lips on PocketSphinx's
// phones before).
TEST(Stream, WithoutTextTheLipsFromTheVoiceFollowTheTranscripts) {
  VOCALIP_REQUIRE_SHARED_DATA("grid");
  Aligner aligner;
  std::vector<double> streamed_height, shown_height, offline_height;
  for (size_t which : {4, 6, 8}) {
    const Utterance u = grid_held_out(which);
    auto recognised = [&](size_t chunk) {
      StreamingLipSync sync(default_model());
      return stream_all(sync, u.pcm, chunk);
    };
    const std::vector<StreamFrame> frames = recognised(160);
    for (size_t chunk : {size_t(1), size_t(333), u.pcm.size()}) {
      const std::vector<StreamFrame> other = recognised(chunk);
      ASSERT_EQ(frames.size(), other.size());
      for (size_t k = 0; k < frames.size(); ++k) {
        ASSERT_EQ(frames[k].weights, other[k].weights) << "chunk " << chunk << " frame " << k;
        ASSERT_EQ(frames[k].lip, other[k].lip) << "chunk " << chunk << " frame " << k;
      }
    }
    const SynthesisResult offline = synthesize(aligner.align(as_audio(u.pcm), u.transcript), default_model());
    ASSERT_EQ(frames.size(), offline.weights.frames());
    WeightTrack track{30, offline.weights.targets, std::vector<std::vector<double>>(offline.targets.size())};
    for (const StreamFrame& f : frames)
      for (size_t n = 0; n < f.weights.size(); ++n) {
        ASSERT_TRUE(f.weights[n] >= 0 && f.weights[n] <= 1);
        track.weights[n].push_back(f.weights[n]);
      }
    const LipTrajectory shown = reproduce_lips(track, offline.targets);
    for (size_t k = 0; k < frames.size(); ++k) {
      streamed_height.push_back(frames[k].lip.height);
      shown_height.push_back(shown.samples[k].height);
      offline_height.push_back(offline.lip.samples[k].height);
    }
  }
  EXPECT_GT(testing::correlation(streamed_height, offline_height), 0.8);
  EXPECT_GT(testing::correlation(shown_height, offline_height), 0.75);
}

// Without a transcript, frame k is made of the audio up to its decision (k / fps + the look-ahead) alone: whatever
// comes after does not change it (the live regression's taps read only posteriors scored by then).
TEST(Stream, WithoutTextAFrameDependsOnNoAudioAfterItsDecision) {
  VOCALIP_REQUIRE_SHARED_DATA("grid");
  const Utterance u = grid_held_out(5), other = grid_held_out(7);
  StreamingLipSync sync(default_model());
  const std::vector<StreamFrame> frames = stream_all(sync, u.pcm, 1600);
  for (double cut : {0.9, 1.37, 2.0}) {
    std::vector<std::int16_t> changed(u.pcm.begin(), u.pcm.begin() + long(cut * kAlignSampleRate));
    changed.insert(changed.end(), other.pcm.begin(), other.pcm.end());
    StreamingLipSync changed_sync(default_model());
    const std::vector<StreamFrame> changed_frames = stream_all(changed_sync, changed, 1600);
    size_t same = 0;
    for (size_t k = 0; k < frames.size() && k < changed_frames.size(); ++k) {
      if (frames[k].time + StreamOptions{}.lookahead > cut + 1e-9) break;
      ASSERT_EQ(frames[k].weights, changed_frames[k].weights) << "cut " << cut << " frame " << k;
      ASSERT_EQ(frames[k].lip, changed_frames[k].lip) << "cut " << cut << " frame " << k;
      ++same;
    }
    EXPECT_EQ(same, size_t(std::floor((cut - 0.15) * 30 + 1e-9)) + 1);
    // And the frames after it do change (the test would pass trivially otherwise).
    bool differs = false;
    for (size_t k = same; k < frames.size() && k < changed_frames.size(); ++k) differs |= frames[k].lip != changed_frames[k].lip;
    EXPECT_TRUE(differs) << cut;
  }
}

// The share of the time in [from, to) that is speech (not a pause) in both timelines, over the time that is
// speech in `reference`.
double shared_speech(const Timeline& streamed, const Timeline& reference, double from, double to) {
  auto speaking = [](const Timeline& t, double time) {
    for (const PhoneSegment& s : t.segments)
      if (time >= s.start && time < s.end) return s.phone != kPause;
    return false;
  };
  int speech = 0, both = 0;
  for (double time = from; time < to; time += 0.01)
    if (speaking(reference, time)) {
      ++speech;
      both += speaking(streamed, time);
    }
  return speech ? double(both) / speech : 0;
}

TEST(Stream, WithoutTextLongStreamsKeepTheirTimesAcrossRecognitionRestarts) {
  // Recognition restarts its utterance at a pause after 10 s; the phones after a restart once came out shifted
  // by the length of the utterances before it (PocketSphinx's allphone search numbers frames on).
  VOCALIP_REQUIRE_SHARED_DATA("grid");
  Utterance joined;
  for (size_t which = 0; which < 7; ++which) {
    const Utterance u = grid_held_out(which);
    joined.pcm.insert(joined.pcm.end(), u.pcm.begin(), u.pcm.end());
    joined.transcript.words.insert(joined.transcript.words.end(), u.transcript.words.begin(), u.transcript.words.end());
  }
  ASSERT_GT(joined.pcm.size(), size_t(18 * kAlignSampleRate));
  StreamingLipSync sync(default_model());
  stream_all(sync, joined.pcm, 1600);
  const Timeline offline = Aligner().align(as_audio(joined.pcm), joined.transcript);
  const double end = double(joined.pcm.size()) / kAlignSampleRate;
  EXPECT_GT(shared_speech(sync.timeline(), offline, 0, 10), 0.8);
  EXPECT_GT(shared_speech(sync.timeline(), offline, 10, end), 0.8);
}

TEST(Stream, ADamagedPhoneRecogniserModelIsAnErrorAndLeaksNothing) {
  // The acoustic model with its model definition cut short: PocketSphinx refuses it, and what was allocated
  // before (its configuration) is released although the constructor throws (LeakSanitizer checks that in
  // CI; it leaked 13 kB). (A damaged means file would leak inside PocketSphinx's own ps_init.)
  const std::filesystem::path model = acoustic_model_directory({});
  testing::TempDir dir;
  std::filesystem::create_directories(dir / "en-us");
  for (const auto& entry : std::filesystem::directory_iterator(model))
    if (entry.path().filename() != "mdef") std::filesystem::create_symlink(entry.path(), dir / "en-us" / entry.path().filename().string());
  std::filesystem::create_symlink(model.parent_path() / "en-us-phone.lm.bin", dir / "en-us-phone.lm.bin");
  testing::write_file(dir / "en-us" / "mdef", testing::read_file(model / "mdef").substr(0, 100));
  AlignerOptions options;
  options.model_dir = dir / "en-us";
  const std::string error = testing::error_of([&] { StreamingRecogniser recogniser(options); });
  EXPECT_NE(error.find("cannot load the phone recogniser"), std::string::npos) << error;
}

TEST(Stream, RefusesBadOptionsAndMisuse) {
  const Transcript transcript{Language::English, {{"ba", {"B", "AA"}}}};
  StreamOptions options;
  options.lookahead = -0.1;
  EXPECT_NE(testing::error_of([&] { StreamingLipSync(default_model(), transcript, options); }).find("look-ahead"), std::string::npos);
  options = {};
  options.synthesis.fps = 1000;
  EXPECT_NE(testing::error_of([&] { StreamingLipSync(default_model(), transcript, options); }).find("frame rate"), std::string::npos);
  EXPECT_NE(testing::error_of([&] { StreamingLipSync(default_model(), Transcript{}, StreamOptions{}); }), "");
  StreamingLipSync empty(default_model(), transcript);
  EXPECT_NE(testing::error_of([&] { empty.finish(); }).find("no audio"), std::string::npos);
  StreamingLipSync sync(default_model(), transcript);
  const std::vector<float> silence(1600, 0.0f);
  sync.push(std::span(silence));
  const auto rest = sync.finish();
  EXPECT_EQ(rest.size(), 4u);  // 0.1 s at 30 fps: frames 0 .. 3
  for (const StreamFrame& f : rest)
    for (double w : f.weights) EXPECT_LE(w, 0.2);
  EXPECT_NE(testing::error_of([&] { sync.push(std::span(silence)); }).find("after finish"), std::string::npos);
}

// Raw s16le bytes of the samples.
std::string s16le(const std::vector<std::int16_t>& pcm) {
  std::string bytes(pcm.size() * 2, '\0');
  for (size_t i = 0; i < pcm.size(); ++i) {
    bytes[2 * i] = char(std::uint16_t(pcm[i]) & 0xff);
    bytes[2 * i + 1] = char(std::uint16_t(pcm[i]) >> 8);
  }
  return bytes;
}

testing::CommandResult run_stream_cli(const std::filesystem::path& input, const std::string& args) {
  // Through a pipe that passes the audio on in pieces of 1000 bytes, as a live source would.
  return testing::run_shell("dd if='" + input.string() + "' bs=1000 status=none | '" VOCALIP_CLI_PATH "' stream " +
                            args);
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  size_t start = 0;
  for (size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1) lines.push_back(text.substr(start, end - start));
  return lines;
}

// `vocalip stream` on CMU ARCTIC a0009 piped in as raw PCM: one JSON line a frame, the library's frames.
TEST(StreamCli, PipedPcmGivesTheLibrarysFramesAsJsonLinesAndCsv) {
  VOCALIP_REQUIRE_SHARED_DATA("cmu-arctic/arctic_a0009.wav");
  const std::string text = "He turned sharply, and faced Gregson across the table.";
  const Audio audio = load_audio(shared_data() / "cmu-arctic" / "arctic_a0009.wav");
  const Utterance u{to_pcm16(audio.samples), EnglishFrontEnd().read(text), audio.duration()};
  const std::vector<StreamFrame> expected = stream(u, 4096);
  testing::TempDir dir;
  testing::write_file(dir / "a0009.pcm", s16le(u.pcm));
  testing::write_file(dir / "a0009.txt", text);

  const auto json = run_stream_cli(dir / "a0009.pcm", "--text-file '" + (dir / "a0009.txt").string() + "'");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const std::vector<std::string> lines = lines_of(json.out);
  ASSERT_EQ(lines.size(), expected.size());
  for (size_t k = 0; k < lines.size(); ++k) {
    char want[256];
    std::snprintf(want, sizeof want, "{\"t\":%.4f,\"a\":%.4f,\"i\":%.4f,\"u\":%.4f,\"e\":%.4f,\"o\":%.4f,", expected[k].time,
                  expected[k].weights[0], expected[k].weights[1], expected[k].weights[2], expected[k].weights[3], expected[k].weights[4]);
    ASSERT_EQ(lines[k].rfind(want, 0), 0u) << lines[k] << " vs " << want;
  }

  const auto csv = run_stream_cli(dir / "a0009.pcm", "--text '" + text + "' --format csv --fps 60 --lookahead 0.3");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  const std::vector<std::string> rows = lines_of(csv.out);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.front(), "time,a,i,u,e,o,width,height");
  EXPECT_EQ(rows.size() - 1, size_t(std::floor(u.duration * 60 + 1e-9)) + 1);
}

// No transcript: phones recognised, the same number of frames.
TEST(StreamCli, WithoutTextRecognisesPhones) {
  VOCALIP_REQUIRE_SHARED_DATA("cmu-arctic/arctic_a0009.wav");
  const Audio audio = load_audio(shared_data() / "cmu-arctic" / "arctic_a0009.wav");
  testing::TempDir dir;
  testing::write_file(dir / "a0009.pcm", s16le(to_pcm16(audio.samples)));
  const auto result = run_stream_cli(dir / "a0009.pcm", "--fps 25");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");  // PocketSphinx's log (its configuration) stays off the terminal
  const std::vector<std::string> lines = lines_of(result.out);
  ASSERT_EQ(lines.size(), size_t(std::floor(audio.duration() * 25 + 1e-9)) + 1);
  EXPECT_EQ(lines[1].rfind("{\"t\":0.0400,\"a\":", 0), 0u) << lines[1];
  // The speaker opens the mouth somewhere: not every frame is the closed, neutral mouth.
  EXPECT_TRUE(std::any_of(lines.begin(), lines.end(), [](const std::string& l) { return l.find("\"height\":0.0000") == std::string::npos; }));
}

TEST(StreamCli, BadInputIsOneClearLine) {
  testing::TempDir dir;
  testing::write_file(dir / "odd.pcm", std::string(3201, '\0'));
  testing::write_file(dir / "empty.pcm", "");
  auto result = run_stream_cli(dir / "odd.pcm", "--text 'hello'");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("odd number of bytes"), std::string::npos) << result.err;
  result = run_stream_cli(dir / "empty.pcm", "--text 'hello'");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_EQ(result.out, "");
  EXPECT_NE(result.err.find("no audio on stdin"), std::string::npos) << result.err;
  result = run_stream_cli(dir / "empty.pcm", "--text 'hello' --lookahead 5");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("look-ahead 5 s is out of range"), std::string::npos) << result.err;
  result = run_stream_cli(dir / "odd.pcm", "--text-file '" + (dir / "missing.txt").string() + "'");
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("missing.txt"), std::string::npos) << result.err;
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
}

}  // namespace
}  // namespace vocalip
