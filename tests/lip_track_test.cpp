#include "tracks/lip_track.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <functional>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/tsv.h"
#include "test_support.h"

namespace vocalip {
namespace {

using ::vocalip::testing::error_of;

constexpr const char* kGridHeader = "frame,time_s,mouth_width,inner_height,outer_height,interocular,face_ok\n";

TEST(LipTrack, GridCsvKeepsPixelsAndFlagsFailedFrames) {
  LipTrack t = parse_grid_lip_csv(std::string(kGridHeader) +
                                      "0,0.000,39.403,1.101,10.928,46.043,1\n"
                                      "1,0.040,nan,nan,nan,nan,0\n"
                                      "2,0.080,39.424,1.5,10.383,46.062,1\n",
                                  "g.csv");
  ASSERT_EQ(t.frames.size(), 3u);
  EXPECT_DOUBLE_EQ(t.frames[0].width, 39.403);
  EXPECT_DOUBLE_EQ(t.frames[0].face_scale, 46.043);
  EXPECT_TRUE(t.frames[0].valid);
  EXPECT_FALSE(t.frames[1].valid);
  EXPECT_DOUBLE_EQ(t.frames[2].time, 0.08);
}

TEST(LipTrack, ShortGapsAreBridgedLongOnesAndEdgesAreNot) {
  LipTrack t;
  for (int i = 0; i < 14; ++i) t.frames.push_back({i * 0.04, 10.0 + i, 2.0, 5.0, 40.0, true, false});
  for (int i : {0, 3, 4, 7, 8, 9, 10, 13}) t.frames[i].valid = false;  // edge, gap of 2, gap of 4, edge
  LipTrack b = bridge_short_gaps(t, 3);
  EXPECT_FALSE(b.frames[0].valid);
  EXPECT_TRUE(b.frames[3].valid && b.frames[3].bridged);
  EXPECT_NEAR(b.frames[4].width, 14.0, 1e-9);  // linear between frames 2 and 5
  for (int i : {7, 8, 9, 10}) EXPECT_FALSE(b.frames[i].valid) << i;
  EXPECT_FALSE(b.frames[13].valid);
  EXPECT_FALSE(b.frames[5].bridged);
}

TEST(LipTrack, PlainCsvWithAndWithoutHeader) {
  LipTrack a = parse_plain_lip_csv("time,width,height\n0,1.0,0.2\n0.04,1.1,\n0.08,1.2,0.4\n", "p.csv");
  LipTrack b = parse_plain_lip_csv("0,1.0,0.2\n0.04,1.1,nan\n0.08,1.2,0.4\n", "p.csv");
  ASSERT_EQ(a.frames.size(), 3u);
  EXPECT_FALSE(a.frames[1].valid);
  EXPECT_DOUBLE_EQ(a.frames[2].inner_height, 0.4);
  EXPECT_EQ(a.frames.size(), b.frames.size());
  EXPECT_EQ(a.frames[1].valid, b.frames[1].valid);
  EXPECT_EQ(detect_lip_track_format("time,width,height\n"), LipTrackFormat::Plain);
}

// An OpenFace row with a mouth of known geometry: corners 30 px apart, inner lips 6 px, outer 14 px, eyes
// 50 px apart (eye centres at x = 25 and 75).
std::string openface_csv(const std::vector<std::pair<double, int>>& rows) {
  std::ostringstream out;
  out << "frame, face_id, timestamp, confidence, success";
  for (int i = 0; i < 68; ++i) out << ", x_" << i;
  for (int i = 0; i < 68; ++i) out << ", y_" << i;
  out << ", X_0\n";
  int frame = 1;
  for (auto [time, success] : rows) {
    std::map<int, std::pair<double, double>> p = {{36, {20, 40}}, {39, {30, 40}}, {42, {70, 40}}, {45, {80, 40}},
                                                   {48, {35, 100}}, {54, {65, 100}}, {51, {50, 93}}, {57, {50, 107}},
                                                   {62, {50, 97}}, {66, {50, 103}}};
    out << frame++ << ", 0, " << time << ", 0.98, " << success;
    for (int i = 0; i < 68; ++i) out << ", " << (p.count(i) ? p[i].first : 1.0);
    for (int i = 0; i < 68; ++i) out << ", " << (p.count(i) ? p[i].second : 1.0);
    out << ", 7\n";
  }
  return out.str();
}

TEST(LipTrack, OpenFaceLandmarksGiveMouthMeasures) {
  LipTrack t = parse_openface_csv(openface_csv({{0.0, 1}, {0.04, 0}, {0.08, 1}}), "of.csv");
  ASSERT_EQ(t.frames.size(), 3u);
  EXPECT_NEAR(t.frames[0].width, 30, 1e-9);
  EXPECT_NEAR(t.frames[0].inner_height, 6, 1e-9);
  EXPECT_NEAR(t.frames[0].outer_height, 14, 1e-9);
  EXPECT_NEAR(t.frames[0].face_scale, 50, 1e-9);
  EXPECT_FALSE(t.frames[1].valid);
  EXPECT_EQ(detect_lip_track_format(openface_csv({{0, 1}})), LipTrackFormat::OpenFace);
}

TEST(LipTrack, MalformedInputNamesTheProblem) {
  auto bad_number = error_of([] { parse_grid_lip_csv(std::string(kGridHeader) + "0,0.0,1,1,1,40,1\n1,0.04,abc,1,1,40,1\n", "g.csv"); });
  EXPECT_NE(bad_number.find("g.csv line 3"), std::string::npos) << bad_number;
  EXPECT_NE(bad_number.find("abc"), std::string::npos) << bad_number;
  auto short_row = error_of([] { parse_grid_lip_csv(std::string(kGridHeader) + "0,0.0,1,1\n", "g.csv"); });
  EXPECT_NE(short_row.find("line 2"), std::string::npos) << short_row;
  auto missing = error_of([] { parse_grid_lip_csv("frame,time_s,mouth_width\n0,0,1\n", "g.csv"); });
  EXPECT_NE(missing.find("missing column 'inner_height'"), std::string::npos) << missing;
  auto openface_missing = error_of([] { parse_openface_csv("frame, timestamp, confidence, success, x_0\n", "of.csv"); });
  EXPECT_NE(openface_missing.find("missing column"), std::string::npos) << openface_missing;
  auto backwards = error_of([] { parse_plain_lip_csv("0.1,1,1\n0.05,1,1\n", "p.csv"); });
  EXPECT_NE(backwards.find("p.csv line 2"), std::string::npos) << backwards;
  auto no_valid = error_of([] { parse_grid_lip_csv(std::string(kGridHeader) + "0,0.0,nan,nan,nan,nan,0\n", "g.csv"); });
  EXPECT_NE(no_valid.find("no valid frame"), std::string::npos) << no_valid;
  auto empty = error_of([] { parse_plain_lip_csv("", "p.csv"); });
  EXPECT_FALSE(empty.empty());
  auto openface_no_face = error_of([] { parse_openface_csv(openface_csv({{0.0, 0}, {0.04, 0}}), "of.csv"); });
  EXPECT_NE(openface_no_face.find("no valid frame"), std::string::npos) << openface_no_face;
  for (const std::string& message : {bad_number, short_row, missing, backwards, no_valid})
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_THROW(read_lip_track("/nonexistent/lips.csv"), Error);
}

struct ManifestRow {
  std::string speaker, id;
  size_t frames = 0, face_ok = 0;
};

std::vector<ManifestRow> grid_manifest() {
  std::vector<ManifestRow> rows;
  for (const TsvRow& row : parse_tsv(testing::read_file(testing::shared_data() / "grid/manifest.tsv"))) {
    if (row.fields[0] == "speaker") continue;
    rows.push_back({row.fields[0], row.fields[1], std::stoul(row.fields[5]), std::stoul(row.fields[6])});
  }
  return rows;
}

TEST(LipTrackOnGrid, EveryCsvImportsWithTheManifestFrameCounts) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/manifest.tsv");
  // The corpus grows: every manifest row must import with its own counts, and every lip CSV of a speaker
  // folder must have a row (nothing measured goes unlisted).
  auto manifest = grid_manifest();
  ASSERT_FALSE(manifest.empty());
  std::set<std::string> listed;
  for (const ManifestRow& row : manifest) {
    EXPECT_TRUE(listed.insert(row.speaker + "/" + row.id).second) << "listed twice: " << row.speaker << "/" << row.id;
    auto path = testing::shared_data() / "grid" / row.speaker / "lips" / (row.id + ".csv");
    LipTrack raw = parse_grid_lip_csv(testing::read_file(path), path.string());
    ASSERT_EQ(raw.frames.size(), row.frames) << row.speaker << "/" << row.id;
    size_t valid = std::count_if(raw.frames.begin(), raw.frames.end(), [](const LipFrame& f) { return f.valid; });
    EXPECT_EQ(valid, row.face_ok) << row.speaker << "/" << row.id;
    EXPECT_NEAR(raw.frames[1].time - raw.frames[0].time, 0.04, 1e-9);
  }
  for (const auto& speaker : std::filesystem::directory_iterator(testing::shared_data() / "grid")) {
    if (!std::filesystem::is_directory(speaker.path() / "lips")) continue;
    for (const auto& csv : std::filesystem::directory_iterator(speaker.path() / "lips"))
      EXPECT_TRUE(listed.count(speaker.path().filename().string() + "/" + csv.path().stem().string())) << csv.path();
  }
}

TEST(LipTrackOnGrid, DamagedFramesStayInvalidAfterBridging) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/lips/pbio7a.csv");
  LipTrack t = read_lip_track(testing::shared_data() / "grid/s1/lips/pbio7a.csv");
  for (int i = 0; i < 36; ++i) EXPECT_FALSE(t.frames[i].valid) << i;  // 1.44 s lost: nothing invented
  EXPECT_TRUE(t.frames[36].valid);
  LipTrack other = read_lip_track(testing::shared_data() / "grid/s1/lips/bbizzn.csv");
  EXPECT_FALSE(other.frames[11].valid);
  EXPECT_TRUE(other.frames[12].valid);
}

TEST(LipTrackOnGrid, MouthOpensInVowelsAndClosesAtRest) {
  VOCALIP_REQUIRE_SHARED_DATA("grid/s1/lips/bbaf2n.csv");
  // "bin blue at f two now": silence until 0.95 s; /eh/ of "f" 1.42-1.56 s (README: 9.4 px there, 2.5 px at b).
  LipTrack t = read_lip_track(testing::shared_data() / "grid/s1/lips/bbaf2n.csv");
  double rest = 1e9, vowel = 0;
  for (const LipFrame& f : t.frames) {
    if (f.time < 0.6) rest = std::min(rest, f.inner_height / f.face_scale);
    if (f.time > 1.42 && f.time < 1.56) vowel = std::max(vowel, f.inner_height / f.face_scale);
  }
  EXPECT_LT(rest, 0.06);
  EXPECT_GT(vowel, 3 * rest);
}

}  // namespace
}  // namespace vocalip
