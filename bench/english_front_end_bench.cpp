// Speed of the English front end and of English timing from text: dictionary loading (once per process),
// reading text (dictionary words, and words only espeak-ng knows), and a timeline from text alone.
#include <benchmark/benchmark.h>

#include "text/english.h"
#include "timing/english_timing.h"

namespace {

using vocalip::EnglishFrontEnd;

const char* const kSentence = "The quick brown fox jumps over the lazy dog near the river bank, doesn't it?";

const EnglishFrontEnd& front_end() {
  static const EnglishFrontEnd instance;
  return instance;
}

void BM_LoadDictionary(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(EnglishFrontEnd());
}
BENCHMARK(BM_LoadDictionary)->Unit(benchmark::kMillisecond);

void BM_ReadDictionaryWords(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(front_end().read(kSentence));
}
BENCHMARK(BM_ReadDictionaryWords)->Unit(benchmark::kMicrosecond);

void BM_ReadUnknownWord(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(front_end().read("zorgleflap"));
}
BENCHMARK(BM_ReadUnknownWord)->Unit(benchmark::kMicrosecond);

void BM_TimelineFromText(benchmark::State& state) {
  auto transcript = front_end().read(kSentence);
  for (auto _ : state) benchmark::DoNotOptimize(vocalip::english_timeline_from_text(kSentence, transcript));
}
BENCHMARK(BM_TimelineFromText)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
