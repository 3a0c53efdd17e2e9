// The preview video: frame-exact with the audio, with its sound, and a mouth that opens as the weights say,
// measured from the decoded video, not from the drawing code.
#include <gtest/gtest.h>

#include <cairo.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numeric>

#include "audio/audio.h"
#include "labels/labels.h"
#include "model/default_model.h"
#include "render/preview.h"
#include "synth/synthesize.h"
#include "test_support.h"

namespace vocalip {
namespace {

using testing::CommandResult;
using testing::run_cli;
using testing::TempDir;

const char* kArcticText = "He turned sharply, and faced Gregson across the table.";
constexpr unsigned char kDark = 70;  // the mouth's inside is darker than this; skin, lips and nose are lighter

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

std::string shell_output(const std::string& command) {
  std::unique_ptr<FILE, decltype(&pclose)> pipe(popen(command.c_str(), "r"), pclose);
  std::string out;
  char buffer[1 << 16];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe.get())) out.append(buffer, n);
  return out;
}

std::string probe(const std::filesystem::path& video, const std::string& stream, const std::string& entries) {
  std::string out = shell_output("ffprobe -v error -count_frames -select_streams " + stream + " -show_entries stream=" +
                                 entries + " -of csv=p=0 " + quoted(video));
  while (!out.empty() && (out.back() == '\n' || out.back() == ',')) out.pop_back();
  return out;
}

// The mouth's opening in each decoded frame: the tallest column of dark pixels in the mouth box.
std::vector<int> mouth_openings(const std::filesystem::path& video, const PreviewLayout& layout) {
  const std::string gray = shell_output("ffmpeg -v error -i " + quoted(video) + " -f rawvideo -pix_fmt gray -");
  const size_t frame_size = size_t(layout.width) * layout.height;
  const PixelBox box = preview_mouth_box(layout);
  std::vector<int> openings;
  for (size_t offset = 0; offset + frame_size <= gray.size(); offset += frame_size) {
    int tallest = 0;
    for (int x = box.x; x < box.x + box.width; ++x) {
      int column = 0;
      for (int y = box.y; y < box.y + box.height; ++y)
        column += static_cast<unsigned char>(gray[offset + size_t(y) * layout.width + x]) < kDark;
      tallest = std::max(tallest, column);
    }
    openings.push_back(tallest);
  }
  return openings;
}

using ::vocalip::testing::correlation;

size_t centre_frame(const PhoneSegment& segment, double fps) { return size_t(std::lround((segment.start + segment.end) / 2 * fps)); }

TEST(PreviewFrameCount, CoversTheAudioToWithinOneFrame) {
  EXPECT_EQ(preview_frame_count(3.0, 30), 90u);  // an exact multiple gains no frame
  EXPECT_EQ(preview_frame_count(3.01, 30), 91u);
  EXPECT_EQ(preview_frame_count(1.0 / 3, 30), 10u);
  EXPECT_EQ(preview_frame_count(0, 30), 0u);
}

TEST(PreviewFrame, MouthOpensWithTheReproducedHeight) {
  PreviewLayout layout{320, 240, true};
  PreviewContent content;
  content.weights = {30, {"a", "i", "u", "e", "o"}, std::vector<std::vector<double>>(5, std::vector<double>(3, 0.0))};
  content.mouth = {0, 30, {{0, 0}, {0, 0.3}, {0, 0.9}}};
  content.duration = 0.1;
  content.timeline.segments = {{0, 0.1, "AA", "ah"}};
  auto surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, layout.width, layout.height), cairo_surface_destroy);
  const PixelBox box = preview_mouth_box(layout);
  std::vector<int> dark_pixels;
  for (size_t frame = 0; frame < 3; ++frame) {
    draw_preview_frame(surface.get(), content, layout, frame);
    const unsigned char* data = cairo_image_surface_get_data(surface.get());
    const int stride = cairo_image_surface_get_stride(surface.get());
    int dark = 0;
    for (int y = box.y; y < box.y + box.height; ++y)
      for (int x = box.x; x < box.x + box.width; ++x) {
        const unsigned char* bgra = data + y * stride + x * 4;
        dark += 0.114 * bgra[0] + 0.587 * bgra[1] + 0.299 * bgra[2] < kDark;
      }
    dark_pixels.push_back(dark);
  }
  EXPECT_EQ(dark_pixels[0], 0) << "closed lips are a line, with no dark inside";
  EXPECT_GT(dark_pixels[1], 20);
  EXPECT_GT(dark_pixels[2], 2 * dark_pixels[1]);
}

// The strip names the words under their phones: a frame changes when only the words change.
TEST(PreviewFrame, StripShowsTheWordsOfThePhones) {
  const PreviewLayout layout{640, 480, true};
  auto frame_pixels = [&](const std::string& first_word, const std::string& second_word) {
    PreviewContent content;
    content.weights = {30, {"a", "i", "u", "e", "o"}, std::vector<std::vector<double>>(5, std::vector<double>(30, 0.0))};
    content.mouth = {0, 30, std::vector<LipSample>(30)};
    content.duration = 1;
    content.timeline.segments = {{0, 0.2, "sil", ""},       {0.2, 0.3, "HH", first_word}, {0.3, 0.45, "AH", first_word},
                                 {0.45, 0.6, "L", first_word}, {0.6, 0.8, "OW", second_word}, {0.8, 1, "sil", ""}};
    auto surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>(
        cairo_image_surface_create(CAIRO_FORMAT_ARGB32, layout.width, layout.height), cairo_surface_destroy);
    draw_preview_frame(surface.get(), content, layout, 15);
    cairo_surface_flush(surface.get());
    const unsigned char* data = cairo_image_surface_get_data(surface.get());
    return std::string(reinterpret_cast<const char*>(data), size_t(cairo_image_surface_get_stride(surface.get())) * layout.height);
  };
  const std::string hello = frame_pixels("hello", "hello");
  EXPECT_NE(hello, frame_pixels("", "")) << "words draw a band";
  EXPECT_NE(hello, frame_pixels("hallo", "hallo")) << "the band shows the word's text";
  EXPECT_NE(hello, frame_pixels("hello", "o")) << "a new word starts a new box";
  EXPECT_NE(hello, frame_pixels("こんにちは", "こんにちは")) << "non-ASCII words are drawn too";
}

TEST(Render, PreviewOfRealSpeechIsFrameExactWithItsAudioAndItsMouthFollowsTheWeights) {
  VOCALIP_REQUIRE_SHARED_DATA("cmu-arctic/arctic_a0009.wav");
  const std::filesystem::path wav = testing::shared_data() / "cmu-arctic/arctic_a0009.wav";
  TempDir dir;
  CommandResult render = run_cli("render " + quoted(wav) + " --text '" + kArcticText + "' -q -o " + quoted(dir / "preview.mp4"));
  ASSERT_EQ(render.exit_code, 0) << render.err;
  // The same timeline as the render aligned (alignment is deterministic), to compute the lips the weights show.
  CommandResult align = run_cli("align " + quoted(wav) + " --text '" + kArcticText + "' -o " + quoted(dir / "labels.json"));
  ASSERT_EQ(align.exit_code, 0) << align.err;

  const double fps = 30;
  const double duration = load_audio(wav).duration();
  const size_t frames = preview_frame_count(duration, fps);
  EXPECT_EQ(probe(dir / "preview.mp4", "v:0", "nb_read_frames,r_frame_rate"), "30/1," + std::to_string(frames));
  EXPECT_LT(std::abs(double(frames) / fps - duration), 1 / fps);
  EXPECT_EQ(probe(dir / "preview.mp4", "a:0", "codec_name"), "aac");

  const Timeline timeline = read_labels(dir / "labels.json");
  SynthesisOptions options;
  options.fps = fps;
  const SynthesisResult synthesis = synthesize(timeline, default_model(), options);
  const PreviewLayout layout;  // the default size, with the strip
  const std::vector<int> openings = mouth_openings(dir / "preview.mp4", layout);
  ASSERT_EQ(openings.size(), frames);
  std::vector<double> measured, reproduced;
  for (size_t k = 0; k < frames; ++k) {
    measured.push_back(openings[k]);
    reproduced.push_back(std::max(0.0, synthesis.reproduction.at(double(k) / fps).height));
  }
  const double r = correlation(measured, reproduced);
  std::printf("mouth opening (pixels) vs reproduced height over %zu frames: r = %.3f\n", frames, r);
  EXPECT_GT(r, 0.8);

  // The widest vowel against the bilabial of "table", and the first and last frames: the clip starts and ends
  // with the mouth at rest. The model anticipates speech, so the middle of a short pause need not be closed;
  // where the weights do close the mouth, the drawn mouth is closed too (below).
  int widest_vowel = 0, bilabial = -1;
  for (const PhoneSegment& segment : timeline.segments) {
    const int opening = openings[std::min(centre_frame(segment, fps), frames - 1)];
    if (segment.phone == "B") bilabial = opening;
    if (segment.phone == "AA" || segment.phone == "AE" || segment.phone == "EY" || segment.phone == "AH")
      widest_vowel = std::max(widest_vowel, opening);
  }
  std::printf("opening at the widest vowel %d px, the bilabial of \"table\" %d px, the first / last frame %d / %d px\n",
              widest_vowel, bilabial, openings.front(), openings.back());
  ASSERT_GE(bilabial, 0);
  EXPECT_GT(widest_vowel, 2 * bilabial + 10);
  EXPECT_EQ(openings.front(), 0);
  EXPECT_EQ(openings.back(), 0);
  double full_open = 0;
  for (const BlendTarget& target : synthesis.targets) full_open = std::max(full_open, target.shape.height);
  int closed_frames = 0;
  for (size_t k = 0; k < frames; ++k)
    if (reproduced[k] < 0.01 * full_open) {
      ++closed_frames;
      EXPECT_EQ(openings[k], 0) << "frame " << k << ": the weights close the mouth";
    }
  EXPECT_GT(closed_frames, 0);
}

TEST(Render, LabelsAtAnotherFrameRateToANonAsciiPathStayFrameExact) {
  VOCALIP_REQUIRE_SHARED_DATA("cmu-arctic/arctic_a0009_phone.lab");
  const std::filesystem::path arctic = testing::shared_data() / "cmu-arctic";
  TempDir dir;
  const std::filesystem::path output = dir / "プレビュー.mp4";
  CommandResult result = run_cli("render " + quoted(arctic / "arctic_a0009.wav") + " --labels " +
                                 quoted(arctic / "arctic_a0009_phone.lab") + " --fps 25 --no-strip -o " + quoted(output));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const double duration = load_audio(arctic / "arctic_a0009.wav").duration();
  const size_t frames = preview_frame_count(duration, 25);
  EXPECT_EQ(probe(output, "v:0", "nb_read_frames,r_frame_rate"), "25/1," + std::to_string(frames));
  EXPECT_LT(std::abs(double(frames) / 25 - duration), 1.0 / 25);
}

TEST(Render, TextAloneGivesAVideoWithoutSound) {
  TempDir dir;
  CommandResult result = run_cli("render --text 'Hello there.' --size 320x240 --no-strip --fps 24 -o " + quoted(dir / "hello.mp4"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(probe(dir / "hello.mp4", "v:0", "width,height,r_frame_rate"), "320,240,24/1");
  EXPECT_EQ(probe(dir / "hello.mp4", "a", "codec_name"), "");
}

TEST(Render, RefusesBadSizesAndUnwritableOutputsWithoutLeavingAFile) {
  TempDir dir;
  for (const char* size : {"640x", "641x480", "10x10", "big"}) {
    CommandResult result = run_cli(std::string("render --text 'Hello.' --size ") + size + " -o " + quoted(dir / "a.mp4"));
    EXPECT_NE(result.exit_code, 0) << size;
    EXPECT_NE(result.err.find("--size"), std::string::npos) << result.err;
  }
  CommandResult missing_folder = run_cli("render --text 'Hello.' -o " + quoted(dir / "no/such/folder/a.mp4"));
  EXPECT_NE(missing_folder.exit_code, 0);
  EXPECT_NE(missing_folder.err.find("cannot write"), std::string::npos) << missing_folder.err;
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(Render, SaysSoWhenFfmpegIsMissingAndLeavesAnExistingOutputAlone) {
  TempDir dir;
  testing::write_file(dir / "a.mp4", "an earlier preview");
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  setenv("PATH", "", 1);  // the shell and the CLI are run by absolute path
  CommandResult result = run_cli("render --text 'Hello.' -o " + quoted(dir / "a.mp4"));
  setenv("PATH", path.c_str(), 1);
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.err.find("ffmpeg"), std::string::npos) << result.err;
  EXPECT_EQ(testing::read_file(dir / "a.mp4"), "an earlier preview");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1) << "no partial file left beside it";
}

}  // namespace
}  // namespace vocalip
