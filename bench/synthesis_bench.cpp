// Speed of synthesis alone (timeline + model -> lip motion -> blend weights at 30 fps) for 10 s, 60 s and
// 600 s of speech: GRID timelines concatenated. The "speech_per_s" counter is seconds of speech synthesised
// per second of CPU time, i.e. how many times faster than real time (goal: at least 5000, and flat across
// lengths, because the cost is linear). The model is trained once from every 4th utterance of the GRID
// training split (../shared/data/grid, or $VOCALIP_SHARED_DATA/grid).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "training/grid_corpus.h"
#include "training/train.h"
#include "synth/synthesize.h"

namespace {

using namespace vocalip;

std::filesystem::path grid_dir() {
  const char* env = std::getenv("VOCALIP_SHARED_DATA");
  const std::filesystem::path shared = env && *env ? std::filesystem::path(env)
                                                   : std::filesystem::path(__FILE__).parent_path() / "../../shared/data";
  return shared / "grid";
}

struct Corpus {
  UnitModel model;
  std::vector<Timeline> timelines;
};

const Corpus& corpus() {
  static const Corpus instance = [] {
    Corpus c;
    std::vector<TrainingUtterance> training;
    const auto ids = grid_utterances(grid_dir(), GridSplit::Training);
    for (size_t i = 0; i < ids.size(); i += 4) training.push_back(load_grid_utterance(grid_dir(), ids[i]));
    c.model = train_model(training);
    for (const TrainingUtterance& u : training) c.timelines.push_back(u.timeline);
    return c;
  }();
  return instance;
}

// Utterances one after another until `seconds` of timeline; a pause that ends one and the pause that starts
// the next become one pause. The utterances are spread evenly over the corpus, so that every length sees the
// same mix of sentences and the times per second compare.
Timeline concatenated(double seconds) {
  const auto& all = corpus().timelines;
  const double typical = all.front().segments.back().end;
  const size_t wanted = static_cast<size_t>(std::ceil(seconds / typical));
  const size_t stride = std::max<size_t>(1, all.size() / wanted);
  Timeline out;
  double offset = 0;
  for (size_t i = 0; offset < seconds; i = (i + stride) % all.size()) {
    for (PhoneSegment s : all[i].segments) {
      s.start += offset, s.end += offset;
      if (!out.segments.empty() && s.phone == kPause && out.segments.back().phone == kPause) out.segments.back().end = s.end;
      else out.segments.push_back(s);
    }
    offset = out.segments.back().end;
  }
  return out;
}

void BM_Synthesize(benchmark::State& state) {
  const Timeline timeline = concatenated(static_cast<double>(state.range(0)));
  const double speech = timeline.segments.back().end;
  for (auto _ : state) benchmark::DoNotOptimize(synthesize(timeline, corpus().model));
  state.counters["speech_per_s"] = benchmark::Counter(speech, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Synthesize)->Arg(10)->Arg(60)->Arg(600)->Unit(benchmark::kMillisecond);

// Second argument 0: the least-E instances alone (selection_temperature 0), what the mean over instances costs.
void BM_LipMotionOnly(benchmark::State& state) {
  const Timeline timeline = concatenated(static_cast<double>(state.range(0)));
  const double speech = timeline.segments.back().end;
  LipMotionOptions options;
  if (state.range(1) == 0) options.selection_temperature = 0;
  for (auto _ : state) benchmark::DoNotOptimize(estimate_lip_motion(timeline, corpus().model, options));
  state.counters["speech_per_s"] = benchmark::Counter(speech, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_LipMotionOnly)->Args({10, 1})->Args({10, 0})->Args({600, 1})->Args({600, 0})->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  if (!std::filesystem::exists(grid_dir() / "manifest.tsv")) {
    std::cerr << "synthesis_bench: GRID data not found at " << grid_dir() << "; set VOCALIP_SHARED_DATA\n";
    return 1;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
