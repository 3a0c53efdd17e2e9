// Lip capture from video, on real GRID talking-face video (../shared/data/grid): the captured measurements are
// the corpus's own (its lip CSVs were made with the same detector and landmark model), the lips close on
// bilabials and open on vowels, the audio comes out on the same clock, and bad input gives clear errors.
#include "capture/video_capture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "audio/audio.h"
#include "core/error.h"
#include "test_support.h"

namespace vocalip {
namespace {

using testing::shared_data;
using testing::TempDir;

std::filesystem::path grid(const std::string& speaker) { return shared_data() / "grid" / speaker; }
std::filesystem::path grid_video(const std::string& speaker, const std::string& id) {
  return grid(speaker) / "video" / (id + ".mpg");
}

// Captures are the slow part (about a second per 3 s video): each video is captured once per test program.
const LipTrack& captured(const std::string& speaker, const std::string& id) {
  static std::map<std::string, LipTrack> cache;
  auto [it, inserted] = cache.try_emplace(speaker + "/" + id);
  if (inserted) it->second = capture_lips(grid_video(speaker, id));
  return it->second;
}

using ::vocalip::testing::correlation;

double mean_absolute_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0;
  for (size_t i = 0; i < a.size(); ++i) sum += std::abs(a[i] - b[i]);
  return sum / a.size();
}

// Per-frame measurements of the frames both the capture and the corpus tracked.
struct PairedFrames {
  std::vector<double> width, corpus_width, inner, corpus_inner, outer, corpus_outer, eyes, corpus_eyes;
  void add(const LipFrame& ours, const LipFrame& corpus) {
    width.push_back(ours.width), corpus_width.push_back(corpus.width);
    inner.push_back(ours.inner_height), corpus_inner.push_back(corpus.inner_height);
    outer.push_back(ours.outer_height), corpus_outer.push_back(corpus.outer_height);
    eyes.push_back(ours.face_scale), corpus_eyes.push_back(corpus.face_scale);
  }
};

struct GridVideo {
  std::string speaker, id;
};
std::string video_name(const ::testing::TestParamInfo<GridVideo>& info) { return info.param.speaker + "_" + info.param.id; }

class CaptureAgainstCorpus : public ::testing::TestWithParam<GridVideo> {};

// The first two s1 videos of the corpus in name order, two of other sentence types, and one video of each
// validation speaker.
INSTANTIATE_TEST_SUITE_P(Grid, CaptureAgainstCorpus,
                         ::testing::Values(GridVideo{"s1", "bbaf3s"}, GridVideo{"s1", "bbbf8p"}, GridVideo{"s1", "lrik5a"},
                                           GridVideo{"s1", "pbav3s"}, GridVideo{"s31", "bgiq6p"}, GridVideo{"s31", "lrau5s"}),
                         video_name);

TEST_P(CaptureAgainstCorpus, MeasuresWhatTheCorpusMeasured) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/" + GetParam().speaker + "/video/" + GetParam().id + ".mpg");
  const LipTrack& ours = captured(GetParam().speaker, GetParam().id);
  const LipTrack corpus = parse_grid_lip_csv(testing::read_file(grid(GetParam().speaker) / "lips" / (GetParam().id + ".csv")),
                                             GetParam().id);
  ASSERT_EQ(ours.frames.size(), corpus.frames.size()) << "one track frame per decoded video frame";
  PairedFrames paired;
  for (size_t i = 0; i < ours.frames.size(); ++i) {
    EXPECT_NEAR(ours.frames[i].time, corpus.frames[i].time, 1e-3) << "frame " << i;
    if (!corpus.frames[i].valid) continue;
    ASSERT_TRUE(ours.frames[i].valid && !ours.frames[i].bridged) << "frame " << i << " tracked by the corpus, not by capture";
    paired.add(ours.frames[i], corpus.frames[i]);
  }
  ASSERT_GE(paired.inner.size(), 60u);
  EXPECT_GE(correlation(paired.inner, paired.corpus_inner), 0.95);
  EXPECT_GE(correlation(paired.outer, paired.corpus_outer), 0.9);
  // Width moves by only a pixel or two within a GRID sentence while each fit has about 0.5 px of its own
  // noise (README), so per video its correlation is bounded by that noise; the level must agree.
  EXPECT_GE(correlation(paired.width, paired.corpus_width), 0.75);
  EXPECT_LT(mean_absolute_difference(paired.width, paired.corpus_width), 0.6);
  EXPECT_LT(mean_absolute_difference(paired.eyes, paired.corpus_eyes), 1.0);
}

// Over the videos of one speaker, where width varies with the sentence and the speaker's distance, width
// correlates as closely as the heights do.
TEST(Capture, WidthCorrelatesWithTheCorpusOverASpeakersVideos) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/video");
  PairedFrames paired;
  for (const char* id : {"bbaf3s", "bbbf8p", "lrik5a", "pbav3s"}) {
    const LipTrack& ours = captured("s1", id);
    const LipTrack corpus = parse_grid_lip_csv(testing::read_file(grid("s1") / "lips" / (std::string(id) + ".csv")), id);
    ASSERT_EQ(ours.frames.size(), corpus.frames.size());
    for (size_t i = 0; i < ours.frames.size(); ++i)
      if (ours.frames[i].valid && corpus.frames[i].valid) paired.add(ours.frames[i], corpus.frames[i]);
  }
  EXPECT_GE(correlation(paired.width, paired.corpus_width), 0.95);
  EXPECT_GE(correlation(paired.inner, paired.corpus_inner), 0.95);
}

struct Word {
  double start = 0, end = 0;  // seconds
  std::string text;
};

// GRID .align: "start end word" per line in 1/25000 s.
std::vector<Word> read_align(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<Word> words;
  double start, end;
  std::string text;
  while (in >> start >> end >> text) words.push_back({start / 25000, end / 25000, text});
  return words;
}

// Inner lip height over interocular distance, the smallest or largest in [from, to).
double extreme_opening(const LipTrack& track, double from, double to, bool largest) {
  double extreme = largest ? 0 : 1e9;
  for (const LipFrame& f : track.frames)
    if (f.valid && f.time >= from && f.time < to)
      extreme = largest ? std::max(extreme, f.inner_height / f.face_scale) : std::min(extreme, f.inner_height / f.face_scale);
  return extreme;
}

// The lips close at the /b/ and /p/ of word onsets and open on the vowels of the same utterance: s1 "bin blue by
// f eight please" and "place blue at v three soon", s31 "place red with a four now".
TEST(Capture, InnerLipClosesOnBilabialsAndOpensOnVowels) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/video/bbbf8p.mpg");
  struct Utterance {
    std::string speaker, id;
    std::vector<std::string> bilabial_onsets, open_vowel_words;
  };
  const Utterance utterances[] = {{"s1", "bbbf8p", {"bin", "blue", "by", "please"}, {"f"}},
                                  {"s1", "pbav3s", {"place", "blue"}, {"at"}},
                                  {"s31", "prwa4n", {"place"}, {"a", "now"}}};
  for (const Utterance& u : utterances) {
    const LipTrack& track = captured(u.speaker, u.id);
    std::map<std::string, Word> words;
    for (const Word& w : read_align(grid(u.speaker) / "align" / (u.id + ".align"))) words[w.text] = w;
    double widest_vowel = 0;
    for (const std::string& text : u.open_vowel_words) {
      ASSERT_TRUE(words.count(text)) << u.id << ": no word '" << text << "'";
      double open = extreme_opening(track, words[text].start, words[text].end, true);
      EXPECT_GT(open, 0.12) << u.id << ": mouth not open in '" << text << "'";
      widest_vowel = std::max(widest_vowel, open);
    }
    for (const std::string& text : u.bilabial_onsets) {
      ASSERT_TRUE(words.count(text)) << u.id << ": no word '" << text << "'";
      // The closure sits at the word onset; the window allows for the alignment's 10 ms steps and coarticulation.
      double closed = extreme_opening(track, words[text].start - 0.04, words[text].start + 0.1, false);
      // dlib's inner-lip points rarely meet: closed lips read as about 0.05 interocular (README).
      EXPECT_LT(closed, 0.1) << u.id << ": lips not closed at the onset of '" << text << "'";
      EXPECT_LT(closed, 0.5 * widest_vowel) << u.id << ": closure at '" << text << "' not clearly below the vowels";
    }
  }
}

TEST(Capture, ReportsProgressForEveryFrame) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/video/bbaf3s.mpg");
  std::vector<CaptureProgress> reports;
  LipTrack track = capture_lips(grid_video("s1", "bbaf3s"), {}, [&](const CaptureProgress& p) { reports.push_back(p); });
  ASSERT_EQ(reports.size(), track.frames.size());
  for (size_t i = 0; i < reports.size(); ++i) {
    EXPECT_EQ(reports[i].frames_done, int(i) + 1);
    EXPECT_EQ(reports[i].frames_expected, 75);
  }
}

TEST(Capture, ExtractsTheAudioOnTheVideoClock) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/video/bbaf3s.mpg");
  Audio audio = extract_audio(grid_video("s1", "bbaf3s"));
  EXPECT_EQ(audio.sample_rate, kAlignSampleRate);
  EXPECT_NEAR(audio.duration(), 3.0, 0.05);
  // The corpus's own 16 kHz extraction of the same file (ffmpeg): same samples at the same times.
  Audio corpus = load_audio(grid("s1") / "audio" / "bbaf3s.flac");
  size_t n = std::min(audio.samples.size(), corpus.samples.size());
  std::vector<double> ours(audio.samples.begin(), audio.samples.begin() + n), theirs(corpus.samples.begin(), corpus.samples.begin() + n);
  EXPECT_GT(correlation(ours, theirs), 0.98);
}

// Runs the ffmpeg program (installed by scripts/setup.sh) to make test videos.
void run_ffmpeg(const std::string& arguments) {
  std::string command = "ffmpeg -nostdin -v error -y " + arguments;
  ASSERT_EQ(std::system(command.c_str()), 0) << "failed: " << command << " (scripts/setup.sh installs ffmpeg)";
}

std::string capture_error(const std::filesystem::path& video) {
  try {
    capture_lips(video);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string audio_error(const std::filesystem::path& video) {
  try {
    extract_audio(video);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Capture, AFaceLostMidwayIsAPartialResult) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/video/bbaf3s.mpg");
  TempDir dir;
  // Two black frames (0.60, 0.64 s) and fifteen (1.60 .. 2.16 s): the first gap is bridged, the second is not.
  run_ffmpeg("-i '" + grid_video("s1", "bbaf3s").string() +
             "' -vf \"drawbox=enable='between(t,0.59,0.65)+between(t,1.59,2.19)':x=0:y=0:w=iw:h=ih:color=black:t=fill\" "
             "-c:v mpeg1video -q:v 2 -an '" + (dir / "lost.mpg").string() + "'");
  LipTrack track = capture_lips(dir / "lost.mpg");
  ASSERT_EQ(track.frames.size(), 75u);
  for (const LipFrame& f : track.frames) {
    bool in_short_gap = f.time > 0.59 && f.time < 0.65, in_long_gap = f.time > 1.59 && f.time < 2.19;
    EXPECT_EQ(f.valid, !in_long_gap) << "t=" << f.time;
    EXPECT_EQ(f.bridged, in_short_gap) << "t=" << f.time;
    if (in_long_gap) EXPECT_TRUE(std::isnan(f.inner_height)) << "no invented data across a long gap, t=" << f.time;
  }
  CaptureCounts counts = count_frames(track);
  EXPECT_EQ(counts.frames, 75);
  EXPECT_EQ(counts.bridged, 2);
  EXPECT_EQ(counts.untracked, 15);
  EXPECT_EQ(counts.measured, 58);
}

TEST(Capture, AVideoWithoutAFaceIsAnError) {
  TempDir dir;
  run_ffmpeg("-f lavfi -i testsrc=duration=1:size=320x240:rate=25 -c:v mpeg4 '" + (dir / "pattern.mp4").string() + "'");
  std::string error = capture_error(dir / "pattern.mp4");
  EXPECT_NE(error.find("no face found in any of the 25 frames"), std::string::npos) << error;
}

TEST(Capture, AVideoWithoutAudioCapturesButHasNoAudio) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/video/bbaf3s.mpg");
  TempDir dir;
  run_ffmpeg("-i '" + grid_video("s1", "bbaf3s").string() + "' -an -c:v copy '" + (dir / "silent.mpg").string() + "'");
  EXPECT_EQ(capture_lips(dir / "silent.mpg").frames.size(), 75u);
  std::string error = audio_error(dir / "silent.mpg");
  EXPECT_NE(error.find("video has no audio track"), std::string::npos) << error;
}

TEST(Capture, AnAudioFileHasNoVideoStream) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/audio/bbaf3s.flac");
  std::string error = capture_error(grid("s1") / "audio" / "bbaf3s.flac");
  EXPECT_NE(error.find("no video stream"), std::string::npos) << error;
}

TEST(Capture, ATruncatedVideoIsCorrupt) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/video/bbaf3s.mpg");
  TempDir dir;
  std::string video = testing::read_file(grid_video("s1", "bbaf3s"));
  // The pack and sequence headers survive, not a single whole picture.
  testing::write_file(dir / "truncated.mpg", video.substr(0, 2048));
  std::string error = capture_error(dir / "truncated.mpg");
  EXPECT_NE(error.find("corrupt or truncated"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << "one-line message";
}

TEST(Capture, ATextFileIsNotAVideo) {
  TempDir dir;
  testing::write_file(dir / "notes.mpg", "bin blue at f two now\nplace red by s five soon\n");
  std::string error = capture_error(dir / "notes.mpg");
  EXPECT_NE(error.find("not a video file that can be read"), std::string::npos) << error;
  EXPECT_NE(audio_error(dir / "notes.mpg").find("not a video file that can be read"), std::string::npos);
}

TEST(Capture, AMissingFileIsNamed) {
  std::string error = capture_error("/nonexistent/talk.mp4");
  EXPECT_NE(error.find("video file not found: '/nonexistent/talk.mp4'"), std::string::npos) << error;
  EXPECT_NE(audio_error("/nonexistent/talk.mp4").find("video file not found"), std::string::npos);
}

TEST(Capture, AMissingLandmarkModelSaysWhatToInstall) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/video/bbaf3s.mpg");
  CaptureOptions options;
  options.landmark_model = "/nonexistent/shape_predictor_68_face_landmarks.dat";
  try {
    capture_lips(grid_video("s1", "bbaf3s"), options);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("libdlib-data"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vocalip
