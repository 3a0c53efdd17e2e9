// Capture rate of lip capture from video (decode, track, fit, measure), in frames per second on one core:
// capture_lips is single-threaded (ffmpeg's decoder runs one thread unless asked for more, dlib's detector and
// landmark model run on the calling thread). Uses a GRID video of ../shared/data (or $VOCALIP_SHARED_DATA).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "capture/video_capture.h"

namespace {

std::filesystem::path grid_video(const char* speaker, const char* id) {
  const char* env = std::getenv("VOCALIP_SHARED_DATA");
  // This file sits in <repo>/bench/; the shared data folder is beside the repository.
  std::filesystem::path shared = env && *env ? std::filesystem::path(env)
                                             : std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() / "shared" / "data";
  return shared / "grid" / speaker / "video" / (std::string(id) + ".mpg");
}

void capture_video(benchmark::State& state, const char* speaker, const char* id) {
  const std::filesystem::path video = grid_video(speaker, id);
  if (!std::filesystem::exists(video)) {
    state.SkipWithError(("shared data not found: " + video.string() + "; set VOCALIP_SHARED_DATA").c_str());
    return;
  }
  int64_t frames = 0;
  for (auto _ : state) {
    vocalip::LipTrack track = vocalip::capture_lips(video);
    frames += static_cast<int64_t>(track.frames.size());
    benchmark::DoNotOptimize(track);
  }
  state.counters["frames_per_second"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}

// A 3 s, 360x288, 25 fps GRID video of each tracked speaker type: s1 (male) and s31 (female).
BENCHMARK_CAPTURE(capture_video, grid_s1_bbaf3s, "s1", "bbaf3s")->Unit(benchmark::kMillisecond)->MinTime(3);
BENCHMARK_CAPTURE(capture_video, grid_s31_bgiq6p, "s31", "bgiq6p")->Unit(benchmark::kMillisecond)->MinTime(3);

}  // namespace
BENCHMARK_MAIN();
