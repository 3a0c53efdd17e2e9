#include "tracks/labelled_track.h"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>

#include "core/error.h"
#include "test_support.h"

namespace vocalip {
namespace {

using ::vocalip::testing::error_of;

LabelledLipTrack sample_track() {
  LabelledLipTrack track;
  track.speaker = "anna";
  track.utterance = "take01";
  track.source = "take01.mp4";
  for (int k = 0; k < 5; ++k) {
    LipFrame frame;
    frame.time = k * 0.04;
    frame.valid = k != 2;
    frame.width = 40 + k;
    frame.inner_height = 2.5 + k;
    frame.outer_height = 11;
    frame.face_scale = 46.125;
    track.lips.frames.push_back(frame);
  }
  track.timeline = {Language::English, {{0, 0.05, "sil", ""}, {0.05, 0.1, "B", "bin"}, {0.1, 0.2, "IH", "bin"}}};
  return track;
}

TEST(LabelledTrack, RoundTripKeepsLipsValidityAndTimeline) {
  LabelledLipTrack original = sample_track();
  LabelledLipTrack read = parse_labelled_track(format_labelled_track(original), "t.json");
  EXPECT_EQ(read.speaker, "anna");
  EXPECT_EQ(read.utterance, "take01");
  ASSERT_EQ(read.lips.frames.size(), 5u);
  EXPECT_FALSE(read.lips.frames[2].valid);
  EXPECT_DOUBLE_EQ(read.lips.frames[4].inner_height, 6.5);
  EXPECT_DOUBLE_EQ(read.lips.frames[3].face_scale, 46.125);
  EXPECT_EQ(read.timeline.segments, original.timeline.segments);
}

// Numbers as people write them: 55.931 (a thousandth of a pixel), not 55.931000000000004.
TEST(LabelledTrack, NumbersCarryTheDigitsTheyMeanAndNoMore) {
  LabelledLipTrack track = sample_track();
  track.lips.frames[0].width = 55.9309999;
  track.lips.frames[1].width = 55.931;
  track.lips.frames[3].inner_height = 0.1 + 0.2;
  track.lips.frames[4].time = 0.16000000000000003;
  track.lips.frames[4].face_scale = -0.0001;
  const std::string text = format_labelled_track(track);
  EXPECT_NE(text.find("55.931,"), std::string::npos) << text;
  EXPECT_NE(text.find("0.3,"), std::string::npos) << text;
  EXPECT_NE(text.find("0.16\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("-0"), std::string::npos) << text;
  for (size_t dot = text.find('.'); dot != std::string::npos; dot = text.find('.', dot + 1)) {
    size_t digits = 0;
    while (dot + 1 + digits < text.size() && std::isdigit(static_cast<unsigned char>(text[dot + 1 + digits]))) ++digits;
    EXPECT_LE(digits, 6u) << text.substr(dot - 3, 20);
  }
}

TEST(LabelledTrack, InvalidFramesAreWrittenAsNullNotAsNumbers) {
  LabelledLipTrack track = sample_track();
  track.lips.frames[2].width = NAN;
  std::string text = format_labelled_track(track);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_NE(text.find("null"), std::string::npos);
}

TEST(LabelledTrack, RejectsWhatIsNotATrackWithTheSourceName) {
  for (const char* text : {"", "{}", "[1,2]", R"({"format":"vocalip-lip-track","version":7})",
                           R"({"format":"vocalip-lip-track","version":1,"speaker":"a","frames":{"time":[0,1]}})",
                           // Found by fuzz/lip_track_fuzzer: header members of the wrong type.
                           R"({"format":{"time":[0]},"version":1})", R"({"format":"vocalip-lip-track","version":"1"})"}) {
    try {
      parse_labelled_track(text, "take.json");
      FAIL() << text;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("take.json: ", 0), 0u) << e.what();
    }
  }
}

// fuzz/findings/lip_track_labelled_float_to_int_overflow: a flag of 1e99 was converted to int (undefined).
TEST(LabelledTrack, FlagsOtherThanZeroOrOneAreRejected) {
  std::string text = format_labelled_track(sample_track());
  const size_t at = text.find("\"valid\": [");
  ASSERT_NE(at, std::string::npos);
  for (const char* bad : {"1e99", "2", "-1", "0.5", "\"1\""}) {
    std::string broken = text;
    broken.insert(at + 10, std::string(bad) + ",");
    broken.replace(broken.find("\"time\": ["), 9, "\"time\": [-1,");
    broken.replace(broken.find("\"width\": ["), 10, "\"width\": [null,");
    broken.replace(broken.find("\"inner_height\": ["), 17, "\"inner_height\": [null,");
    broken.replace(broken.find("\"outer_height\": ["), 17, "\"outer_height\": [null,");
    broken.replace(broken.find("\"face_scale\": ["), 15, "\"face_scale\": [null,");
    broken.replace(broken.find("\"bridged\": ["), 12, "\"bridged\": [0,");
    EXPECT_NE(error_of([&] { parse_labelled_track(broken, "t.json"); }).find("must be 0 or 1"), std::string::npos) << bad;
  }
}

TEST(LabelledTrack, RejectsColumnsOfDifferentLengthAndTimesThatGoBack) {
  std::string text = format_labelled_track(sample_track());
  std::string shorter = text;
  shorter.replace(shorter.find("\"bridged\": ["), 12, "\"bridged\": [0,");
  EXPECT_THROW(parse_labelled_track(shorter, "t.json"), Error);
  LabelledLipTrack backwards = sample_track();
  backwards.lips.frames[3].time = 0.01;
  EXPECT_THROW(parse_labelled_track(format_labelled_track(backwards), "t.json"), Error);
}

}  // namespace
}  // namespace vocalip
