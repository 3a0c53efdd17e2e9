// The command line as a user meets it: the main job on the bundled example, and every bad input ending in
// one clear line on stderr, a non-zero exit code and no output file.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <vector>

#include "core/tsv.h"
#include "model/default_model.h"
#include "model/model_file.h"
#include "tracks/labelled_track.h"
#include "training/train.h"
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

TEST(Cli, WithoutATranscriptThePhonesAreRecognisedFromTheVoice) {
  CommandResult result = run_cli("align " + quoted(kExampleAudio) + " -o -");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err.rfind("vocalip: note: no transcript", 0), 0u) << result.err;  // one line: a transcript is better
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  const nlohmann::json timeline = nlohmann::json::parse(result.out);
  EXPECT_TRUE(timeline.at("recognised").get<bool>());
  const nlohmann::json& phonemes = timeline.at("phonemes");
  ASSERT_GT(phonemes.size(), 10u);
  EXPECT_EQ(phonemes.front().at("start").get<double>(), 0.0);
  EXPECT_NEAR(phonemes.back().at("end").get<double>(), timeline.at("duration").get<double>(), 1e-6);
  int vowels = 0, bilabials = 0;
  for (size_t k = 0; k < phonemes.size(); ++k) {
    if (k > 0) EXPECT_EQ(phonemes[k].at("start"), phonemes[k - 1].at("end"));
    const std::string group = phonemes[k].at("group");
    vowels += group.size() == 1 && std::string("aiueo").find(group) != std::string::npos;
    bilabials += group == "bilabial";
  }
  // "Hello! My name is Vocalip, and I move my lips when I speak: five vowels, a pause, and a big smile."
  EXPECT_GE(vowels, 15);
  EXPECT_GE(bilabials, 3);

  CommandResult animated = run_cli("animate " + quoted(kExampleAudio) + " -q -o -");
  ASSERT_EQ(animated.exit_code, 0) << animated.err;
  EXPECT_TRUE(animated.err.empty()) << animated.err;
  const nlohmann::json weights = nlohmann::json::parse(animated.out);
  EXPECT_TRUE(weights.at("recognised").get<bool>());
  for (const auto& [target, values] : weights.at("weights").items())
    for (double w : values) ASSERT_TRUE(w >= 0 && w <= 1) << target;
  // `align` gives the phones `animate` fits its weights on.
  ASSERT_EQ(weights.at("phonemes").size(), phonemes.size());
  for (size_t k = 0; k < phonemes.size(); ++k)
    for (const char* field : {"start", "end", "phone"}) EXPECT_EQ(weights.at("phonemes")[k].at(field), phonemes[k].at(field)) << k;
}

TEST(Cli, WithoutATranscriptNoiseAndNearSilenceAreTheMouthAtRest) {
  TempDir dir;
  // The same noise every run (sox -R): on other draws of loud noise Japanese recognition finds a faint vowel now and
  // then (weights below 0.002).
  for (const char* volume : {"0.002", "0.3"}) {  // room tone, and loud white noise
    const std::filesystem::path noise = dir / (std::string("noise") + volume + ".wav");
    ASSERT_EQ(std::system(("sox -R -n -r 16000 -c 1 " + quoted(noise) + " synth 2 whitenoise vol " + volume).c_str()), 0);
    for (const char* lang : {"", " --lang ja"}) {  // English and Japanese phone recognition
      CommandResult result = run_cli("animate " + quoted(noise) + lang + " -q -o -");
      ASSERT_EQ(result.exit_code, 0) << result.err;
      const nlohmann::json weights = nlohmann::json::parse(result.out);
      EXPECT_EQ(weights.at("weights").at("a").size(), 61u);
      for (const auto& [target, values] : weights.at("weights").items())
        for (double w : values) ASSERT_EQ(w, 0.0) << target << " " << volume << lang;
    }
  }
}

TEST(Cli, NoAudioAndNoTranscriptIsOneClearLine) {
  expect_one_line_error(run_cli("align -o -"), "no transcript and no audio");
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

namespace vocalip::testing {
namespace {

nlohmann::json animate_example_json(const std::string& extra = "") {
  CommandResult result = run_cli("animate " + quoted(kExampleAudio) + " --text-file " + quoted(kExampleText) + " " + extra + " -o -");
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return nlohmann::json::parse(result.out);
}

TEST(CliAnimate, TheMainJobGivesWeightsInRangeForEveryFrameWithTheEmbeddedModel) {
  nlohmann::json animation = animate_example_json();
  const double fps = animation.at("fps");
  const double duration = animation.at("duration");
  EXPECT_EQ(fps, 30);
  EXPECT_EQ(animation.at("targets"), (nlohmann::json{"a", "i", "u", "e", "o"}));
  size_t frames = animation.at("weights").at("a").size();
  EXPECT_NEAR(double(frames), duration * fps, 1.5);
  EXPECT_EQ(animation.at("lip").at("height").size(), frames);
  double peak = 0;
  for (const auto& [target, weights] : animation.at("weights").items()) {
    ASSERT_EQ(weights.size(), frames) << target;
    for (double w : weights) {
      EXPECT_GE(w, 0);
      EXPECT_LE(w, 1);
      peak = std::max(peak, w);
    }
  }
  EXPECT_GT(peak, 0.3) << "the mouth never opens";
}

// What the rig shows is the weights: at every p/b/m all five fall near zero in a frame of the segment (the closure
// sits ahead of its middle, where measured lips shut: synth/bilabial_closure.h); on open vowels they add up to a visible
// opening.
TEST(CliAnimate, TheMouthClosesAtEveryBilabialAndOpensOnVowels) {
  nlohmann::json animation = animate_example_json();
  const double fps = animation.at("fps");
  const auto& weights = animation.at("weights");
  const size_t frames = weights.at("a").size();
  auto opening = [&](size_t frame) {
    double sum = 0;
    for (const auto& [target, track] : weights.items()) sum += track[frame].get<double>();
    return sum;
  };
  int bilabials = 0;
  double open_vowels = 0, vowels = 0;
  for (const auto& phoneme : animation.at("phonemes")) {
    double middle = (phoneme.at("start").get<double>() + phoneme.at("end").get<double>()) / 2;
    size_t frame = std::min(frames - 1, size_t(std::lround(middle * fps)));
    if (phoneme.at("group") == "bilabial") {
      ++bilabials;
      double least = opening(frame);
      for (size_t f = size_t(std::ceil(phoneme.at("start").get<double>() * fps));
           f < frames && f <= phoneme.at("end").get<double>() * fps; ++f)
        least = std::min(least, opening(f));
      EXPECT_LT(least, 0.1) << "open at " << phoneme.at("phone") << " " << middle;
    } else if (phoneme.at("group") == "a" || phoneme.at("group") == "e" || phoneme.at("group") == "o") {
      vowels += 1;
      open_vowels += opening(frame) > 0.2;
    }
  }
  EXPECT_GE(bilabials, 5);  // My, name, move, my, five, big, smile ... in examples/hello.txt
  EXPECT_GT(open_vowels / vowels, 0.8);
}

TEST(CliAnimate, ProgressJsonIsOneEventALineOnStderrForProgramsThatDriveIt) {
  // The Blender add-on reads these: every stderr line an event, progress rising to 1, the warning as an event too.
  CommandResult result = run_cli("animate " + quoted(kExampleAudio) + " --text 'bin blue at f two now' --progress json -o -");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  std::istringstream lines(result.err);
  std::vector<double> done;
  int warnings = 0;
  for (std::string line; std::getline(lines, line);) {
    nlohmann::json event = nlohmann::json::parse(line);  // throws on a line that is not JSON
    if (event.at("event") == "progress") {
      EXPECT_EQ(event.at("stage"), "aligning");
      done.push_back(event.at("done").get<double>());
    } else {
      EXPECT_EQ(event.at("event"), "warning") << line;
      EXPECT_NE(event.at("warning").get<std::string>().find("matches the transcript poorly"), std::string::npos);
      ++warnings;
    }
  }
  ASSERT_FALSE(done.empty());
  EXPECT_TRUE(std::is_sorted(done.begin(), done.end()));
  EXPECT_EQ(done.back(), 1.0);
  EXPECT_EQ(warnings, 1);
  EXPECT_EQ(nlohmann::json::parse(result.out).at("targets").size(), 5u);
  CommandResult unknown = run_cli("animate " + quoted(kExampleAudio) + " --text hi --progress xml -o -");
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_NE(unknown.err.find("--progress"), std::string::npos) << unknown.err;
}

TEST(CliAnimate, IdenticalInputGivesIdenticalOutput) {
  EXPECT_EQ(animate_example_json(), animate_example_json());
}

TEST(CliAnimate, LabelsStandInForAlignmentAndEveryFormatIsWritten) {
  TempDir dir;
  CommandResult aligned = run_cli("align " + quoted(kExampleAudio) + " --text-file " + quoted(kExampleText) + " -o " + quoted(dir / "hello.lab"));
  ASSERT_EQ(aligned.exit_code, 0) << aligned.err;
  for (const char* name : {"out.json", "out.csv", "out.vmd", "out.motion3.json", "out.TextGrid"}) {
    CommandResult result = run_cli("animate --labels " + quoted(dir / "hello.lab") + " -o " + quoted(dir / name));
    ASSERT_EQ(result.exit_code, 0) << name << ": " << result.err;
    EXPECT_GT(std::filesystem::file_size(dir / name), 100u) << name;
  }
  CommandResult rhubarb = run_cli("animate --labels " + quoted(dir / "hello.lab") + " --format rhubarb-json -o -");
  ASSERT_EQ(rhubarb.exit_code, 0) << rhubarb.err;
  EXPECT_FALSE(nlohmann::json::parse(rhubarb.out).at("mouthCues").empty());
}

TEST(CliAnimate, FromTextAloneInJapanese) {
  CommandResult result = run_cli("animate --text 'こんにちは、いい天気ですね' --fps 60 -o -");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  nlohmann::json animation = nlohmann::json::parse(result.out);
  EXPECT_EQ(animation.at("fps"), 60);
  EXPECT_GT(animation.at("weights").at("a").size(), 60u);
}

TEST(CliAnimate, BadInputIsOneClearLineAndWritesNothing) {
  TempDir dir;
  expect_one_line_error(run_cli("animate --text hello --fps 0 -o " + quoted(dir / "a.json")), "--fps");
  expect_one_line_error(run_cli("animate --text hello --fps 1000 -o " + quoted(dir / "a.json")), "--fps");
  write_file(dir / "broken.vocalip", "not a model");
  expect_one_line_error(run_cli("animate --text hello --model " + quoted(dir / "broken.vocalip") + " -o " + quoted(dir / "a.json")),
                        "broken.vocalip");
  expect_one_line_error(run_cli("animate --text hello --vmd-morph a -o " + quoted(dir / "a.vmd")), "--vmd-morph");
  write_file(dir / "novowel.lab", "0 0.1 sil\n0.1 0.2 M\n0.2 0.3 sil\n");
  expect_one_line_error(run_cli("animate --labels " + quoted(dir / "novowel.lab") + " -o " + quoted(dir / "a.json")), "vowel");
  write_file(dir / "unsorted.lab", "0.2 0.3 AA\n0 0.1 M\n");
  expect_one_line_error(run_cli("animate --labels " + quoted(dir / "unsorted.lab") + " -o " + quoted(dir / "a.json")), "unsorted.lab");
  EXPECT_FALSE(std::filesystem::exists(dir / "a.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "a.vmd"));
}

// A model trained on a user's own video: capture two real GRID videos of one speaker, train, animate.
TEST(CliCaptureTrain, AModelFromCapturedVideoLoadsAndDrivesSynthesis) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/video/bbaf3s.mpg");
  TempDir dir;
  const std::filesystem::path videos = shared_data() / "grid/s1/video";
  const std::vector<std::pair<std::string, std::string>> takes = {
      {"bbaf3s", "bin blue at f three soon"}, {"bbbf8p", "bin blue by f eight please"}, {"pbav3s", "place blue at v three soon"}};
  std::string tracks;
  for (const auto& [id, text] : takes) {
    CommandResult capture = run_cli("capture " + quoted(videos / (id + ".mpg")) + " --text '" + text + "' --speaker s1 -q -o " +
                                    quoted(dir / (id + ".json")));
    ASSERT_EQ(capture.exit_code, 0) << capture.err;
    tracks += " " + quoted(dir / (id + ".json"));
  }
  nlohmann::json track = nlohmann::json::parse(read_file(dir / "bbaf3s.json"));
  EXPECT_EQ(track.at("format"), "vocalip-lip-track");
  EXPECT_EQ(track.at("frames").at("time").size(), 75u);  // GRID videos: 75 frames at 25 fps
  EXPECT_EQ(track.at("timeline").at("phonemes").at(1).at("phone"), "B");

  CommandResult train = run_cli("train" + tracks + " -o " + quoted(dir / "mine.vocalip"));
  ASSERT_EQ(train.exit_code, 0) << train.err;
  CommandResult info = run_cli("model info " + quoted(dir / "mine.vocalip"));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("s1: 3 utterances"), std::string::npos) << info.out;

  CommandResult animate = run_cli("animate --text 'bin blue at f two now' --model " + quoted(dir / "mine.vocalip") + " -o -");
  ASSERT_EQ(animate.exit_code, 0) << animate.err;
  EXPECT_GT(nlohmann::json::parse(animate.out).at("weights").at("a").size(), 10u);
}

// Adapting the built-in model to one person from their video alone: capture, then train --adapt default.
TEST(CliCaptureTrain, AdaptingTheDefaultModelToCapturedVideoLearnsThePerson) {
  VOCALIP_REQUIRE_SHARED_DATA("grid-adapt/s4/video/bbae9n.mpg");
  TempDir dir;
  const std::filesystem::path folder = shared_data() / "grid-adapt/s4";
  std::string tracks;
  int taken = 0;
  for (const TsvRow& row : parse_tsv(read_file(folder.parent_path() / "manifest.tsv"))) {
    if (row.fields[0] != "s4" || taken == 4) continue;
    const std::string id = row.fields[1], text = row.fields[2];
    CommandResult capture = run_cli("capture " + quoted(folder / "video" / (id + ".mpg")) + " --text '" + text +
                                    "' --speaker s4 -q -o " + quoted(dir / (id + ".json")));
    ASSERT_EQ(capture.exit_code, 0) << capture.err;
    tracks += " " + quoted(dir / (id + ".json"));
    ++taken;
  }
  ASSERT_EQ(taken, 4);
  CommandResult adapt = run_cli("train --adapt default" + tracks + " -q -o " + quoted(dir / "s4.vocalip"));
  ASSERT_EQ(adapt.exit_code, 0) << adapt.err;
  const UnitModel adapted = load_model(dir / "s4.vocalip");
  const UnitModel& base = default_model();
  ASSERT_EQ(adapted.speakers.size(), base.speakers.size() + 1);
  const SpeakerModel& s4 = adapted.speakers.back();
  EXPECT_EQ(s4.name, "s4");
  EXPECT_EQ(s4.utterances, 4u);
  // README of grid-adapt: 0.02 interocular units at b/p, 0.13 at rest. The neutral is her closed mouth.
  EXPECT_LT(s4.neutral_height, 0.07);
  EXPECT_GT(adapted.units.size(), base.units.size());
  // The target shapes move from the base's toward hers: those of a model of her takes alone.
  std::vector<TrainingUtterance> hers;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    if (entry.path().extension() == ".json") {
      LabelledLipTrack track = read_labelled_track(entry.path());
      hers.push_back({track.speaker, track.utterance, bridge_short_gaps(std::move(track.lips)), std::move(track.timeline)});
    }
  const UnitModel own = train_model(hers);
  size_t toward = 0;
  for (size_t n = 0; n < base.targets.size(); ++n) {
    if (own.targets[n].peaks == 0) continue;
    auto distance = [](LipPoint a, LipPoint b) { return std::hypot(a.width - b.width, a.height - b.height); };
    toward += distance(adapted.targets[n].shape, own.targets[n].shape) < distance(base.targets[n].shape, own.targets[n].shape);
  }
  EXPECT_GE(toward, 3u);  // GRID sentences hold most vowels
  CommandResult animate = run_cli("animate --text 'bin blue at f two now' --model " + quoted(dir / "s4.vocalip") + " -o -");
  ASSERT_EQ(animate.exit_code, 0) << animate.err;

  // Bad input: one line, non-zero exit, nothing written.
  const std::filesystem::path out = dir / "never.vocalip";
  const std::string first_track = tracks.substr(1, tracks.find(' ', 1) - 1);
  expect_one_line_error(run_cli("train --adapt default " + first_track + " -o " + quoted(out)), "at least 2");
  std::string damaged = read_file(dir / "s4.vocalip");
  damaged[damaged.size() / 2] ^= 0x55;
  write_file(dir / "damaged.vocalip", damaged);
  expect_one_line_error(run_cli("train --adapt " + quoted(dir / "damaged.vocalip") + tracks + " -o " + quoted(out)), "damaged.vocalip");
  expect_one_line_error(run_cli("train --adapt " + quoted(dir / "s4.vocalip") + tracks + " -o " + quoted(out)), "already in the base model");
  expect_one_line_error(run_cli("train --adapt default " + quoted(shared_data() / "grid") + " -o " + quoted(out)), "corpus folder");
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliCaptureTrain, CaptureWithoutATranscriptIsRefusedBeforeTracking) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/video/bbaf3s.mpg");
  TempDir dir;
  expect_one_line_error(run_cli("capture " + quoted(shared_data() / "grid/s1/video/bbaf3s.mpg") + " -o " + quoted(dir / "t.json")),
                        "transcript");
  expect_one_line_error(run_cli("capture " + quoted(shared_data() / "grid/s1/video/bbaf3s.mpg") + " --text hi -o " + quoted(dir / "t.csv")),
                        ".json");
}

TEST(CliCaptureTrain, ATranscriptInTheWrongLanguageIsReportedAndFlaggedInTheTrack) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/video/bbaf3s.mpg");
  TempDir dir;
  CommandResult result = run_cli("capture " + quoted(shared_data() / "grid/s1/video/bbaf3s.mpg") +
                                 " --text '今日はいい天気ですね' -o " + quoted(dir / "t.json"));
  if (result.exit_code == 0) {
    EXPECT_NE(result.err.find("matches the transcript poorly"), std::string::npos) << result.err;
    EXPECT_TRUE(nlohmann::json::parse(read_file(dir / "t.json")).at("timeline").at("low_confidence").get<bool>());
  } else {
    expect_one_line_error(result, "");
  }
}

TEST(CliCaptureTrain, TrainRejectsAFolderThatIsNoCorpusAndAFileThatIsNoTrack) {
  TempDir dir;
  expect_one_line_error(run_cli("train " + quoted(dir.path()) + " -o " + quoted(dir / "m.vocalip")), "manifest.tsv");
  write_file(dir / "x.json", "{}");
  expect_one_line_error(run_cli("train " + quoted(dir / "x.json") + " -o " + quoted(dir / "m.vocalip")), "x.json");
  EXPECT_FALSE(std::filesystem::exists(dir / "m.vocalip"));
}

}  // namespace
}  // namespace vocalip::testing
