// Streaming lip sync against the offline result of the same audio and text (issue 6): how much the bounded
// look-ahead costs, with the transcript and without it (lips from the voice alone; against the same offline result). For each
// utterance, the offline pipeline (Aligner on the whole audio, then synthesize) and the stream (StreamingLipSync fed 100 ms
// pieces as they would arrive live) give weights at 30 fps; compared over every frame: Pearson correlation and RMSE of the
// weights (all five targets pooled), of the mouth height the weights show (sum K_n w_n) and of the estimated lip height; phone
// boundaries: the share of the stream's committed phone starts within 20 / 50 ms of the offline alignment's. Speed: processing
// time of the stream per second of audio (real-time factor, one core) and per 100 ms piece (mean, max). The look-ahead latency
// itself is exact by construction: a frame is out when the audio to its time + lookahead is in, plus the
// processing time of that piece.
//
//   stream_accuracy [--grid DIR] [--librivox DIR] [--lookahead S ...] [--only TEXT]
//
// --only TEXT runs the rows whose name contains TEXT ("LibriVox", "no text", "s31"). Without text: the stream's phone
// loop, the lips regressed from the live posteriors.
//
// Sets: GRID s1 held-out sentences (training/grid_corpus.h validation split), speakers s26 and s31 (streamed
// against offline, so whether a speaker trained the model matters little here),
// and a longer recording: the five LibriVox utterances of Debian's pocketsphinx-testdata joined into one
// (~25 s, one transcript). data/grid-eval is never read.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "align/aligner.h"
#include "audio/audio.h"
#include "core/error.h"
#include "model/default_model.h"
#include "stream/streaming_lip_sync.h"
#include "synth/synthesize.h"
#include "text/english.h"
#include "training/grid_corpus.h"

namespace {

using namespace vocalip;

constexpr size_t kPiece = kAlignSampleRate / 10;  // 100 ms

struct Input {
  std::string name;
  Audio audio;
  Transcript transcript;
};

struct Series {
  std::vector<double> a, b;
  void add(double x, double y) { a.push_back(x), b.push_back(y); }
  double correlation() const {
    const double n = double(a.size());
    double ma = 0, mb = 0;
    for (size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
    ma /= n, mb /= n;
    double sab = 0, saa = 0, sbb = 0;
    for (size_t i = 0; i < a.size(); ++i)
      sab += (a[i] - ma) * (b[i] - mb), saa += (a[i] - ma) * (a[i] - ma), sbb += (b[i] - mb) * (b[i] - mb);
    return sab / std::sqrt(saa * sbb);
  }
  double rmse() const {
    double sum = 0;
    for (size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(sum / double(a.size()));
  }
};

struct Totals {
  Series weights, shown_height, lip_height;
  size_t boundaries = 0, within20 = 0, within50 = 0, utterances = 0, mismatched = 0;
  double audio_seconds = 0, processing_seconds = 0, max_piece_seconds = 0;
  size_t pieces = 0;
};

std::vector<double> phone_starts(const Timeline& timeline) {
  std::vector<double> starts;
  for (const PhoneSegment& s : timeline.segments)
    if (s.phone != kPause) starts.push_back(s.start);
  return starts;
}

void measure(const Input& input, double lookahead, bool with_text, Aligner& aligner, Totals& totals) {
  const UnitModel& model = default_model();
  const Timeline offline_timeline = aligner.align(input.audio, input.transcript);
  const SynthesisResult offline = synthesize(offline_timeline, model);

  std::vector<std::int16_t> pcm = to_pcm16(input.audio.samples);
  StreamOptions options;
  options.lookahead = lookahead;
  const auto started = std::chrono::steady_clock::now();
  StreamingLipSync sync = with_text ? StreamingLipSync(model, input.transcript, options) : StreamingLipSync(model, options);
  totals.processing_seconds -=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();  // model loading aside
  std::vector<StreamFrame> frames;
  for (size_t i = 0; i < pcm.size(); i += kPiece) {
    const auto t0 = std::chrono::steady_clock::now();
    auto out = sync.push(std::span(pcm).subspan(i, std::min(kPiece, pcm.size() - i)));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    totals.max_piece_seconds = std::max(totals.max_piece_seconds, seconds);
    ++totals.pieces;
    frames.insert(frames.end(), out.begin(), out.end());
  }
  auto rest = sync.finish();
  frames.insert(frames.end(), rest.begin(), rest.end());
  totals.processing_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  totals.audio_seconds += input.audio.duration();
  ++totals.utterances;
  if (frames.size() != offline.weights.frames())
    throw Error("internal: stream and offline frame counts differ for " + input.name);

  WeightTrack streamed{offline.weights.fps, offline.weights.targets, std::vector<std::vector<double>>(offline.targets.size())};
  for (const StreamFrame& f : frames)
    for (size_t n = 0; n < f.weights.size(); ++n) streamed.weights[n].push_back(f.weights[n]);
  const LipTrajectory shown = reproduce_lips(streamed, offline.targets);
  for (size_t k = 0; k < frames.size(); ++k) {
    for (size_t n = 0; n < streamed.weights.size(); ++n)
      totals.weights.add(streamed.weights[n][k], offline.weights.weights[n][k]);
    totals.shown_height.add(shown.samples[k].height, offline.reproduction.samples[k].height);
    totals.lip_height.add(frames[k].lip.height, offline.lip.samples[k].height);
  }
  const std::vector<double> streamed_starts = phone_starts(sync.timeline()), offline_starts = phone_starts(offline_timeline);
  if (!with_text) return;  // recognised phones are other phones: no boundaries to pair
  if (streamed_starts.size() != offline_starts.size()) {
    ++totals.mismatched;
    return;
  }
  for (size_t i = 0; i < offline_starts.size(); ++i) {
    const double error = std::abs(streamed_starts[i] - offline_starts[i]);
    ++totals.boundaries;
    totals.within20 += error <= 0.02 + 1e-9;
    totals.within50 += error <= 0.05 + 1e-9;
  }
}

void print_row(const std::string& set, double lookahead, const Totals& t) {
  char boundaries[64] = "-";
  if (t.boundaries > 0)
    std::snprintf(boundaries, sizeof boundaries, "%.1f / %.1f %%", 100.0 * double(t.within20) / double(t.boundaries),
                  100.0 * double(t.within50) / double(t.boundaries));
  std::printf("| %s | %.2f | %zu | %.0f | %.3f | %.3f | %.3f | %.3f | %.3f | %s | %.3f | %.1f / %.1f |\n", set.c_str(), lookahead,
              t.utterances, t.audio_seconds, t.weights.correlation(), t.weights.rmse(), t.shown_height.correlation(),
              t.shown_height.rmse(), t.lip_height.correlation(), boundaries, t.processing_seconds / t.audio_seconds,
              1000 * t.processing_seconds / double(t.pieces), 1000 * t.max_piece_seconds);
  if (t.mismatched) std::printf("(%zu utterances' phone counts differ; their boundaries are left out)\n", t.mismatched);
  std::fflush(stdout);
}

std::vector<Input> grid_inputs(const std::filesystem::path& grid, const std::vector<GridUtteranceId>& ids) {
  std::vector<Input> inputs;
  for (const GridUtteranceId& id : ids) {
    inputs.push_back(
        {id.speaker + "/" + id.id, load_audio(grid / id.speaker / "audio" / (id.id + ".flac")), grid_transcript(id.transcript)});
  }
  return inputs;
}

// The LibriVox utterances of pocketsphinx-testdata, joined into one recording and one transcript.
std::vector<Input> librivox_input(const std::filesystem::path& dir) {
  std::ifstream in(dir / "transcription");
  if (!in) return {};
  EnglishFrontEnd english;
  Input joined{"librivox", {}, {}};
  std::string line, text;
  while (std::getline(in, line)) {
    const size_t open = line.rfind('('), close = line.rfind(')');
    if (open == std::string::npos || close < open) continue;
    const auto wav = dir / (line.substr(open + 1, close - open - 1) + ".wav");
    if (!std::filesystem::exists(wav)) continue;
    std::string words = line.substr(0, open);
    for (const char* tag : {"<s>", "</s>"})
      if (auto at = words.find(tag); at != std::string::npos) words.erase(at, std::strlen(tag));
    text += words + " ";
    const Audio audio = load_audio(wav);
    joined.audio.samples.insert(joined.audio.samples.end(), audio.samples.begin(), audio.samples.end());
  }
  if (joined.audio.samples.empty()) return {};
  joined.transcript = english.read(text);
  return {joined};
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path grid = std::filesystem::path(VOCALIP_SHARED_DATA_DEFAULT) / "grid";
  std::filesystem::path librivox = "/usr/share/pocketsphinx/test/data/librivox";
  std::vector<double> lookaheads;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--grid" && i + 1 < argc)
      grid = argv[++i];
    else if (arg == "--librivox" && i + 1 < argc)
      librivox = argv[++i];
    else if (arg == "--lookahead" && i + 1 < argc)
      lookaheads.push_back(std::stod(argv[++i]));
    else if (arg == "--only" && i + 1 < argc)
      only = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--grid DIR] [--librivox DIR] [--lookahead S ...] [--only TEXT]\n", argv[0]);
      return 2;
    }
  }
  if (lookaheads.empty()) lookaheads = {0.15};
  try {
    struct Set {
      std::string name;
      std::vector<Input> inputs;
    };
    std::vector<Set> sets = {
        {"GRID s1 held-out sentences", grid_inputs(grid, grid_utterances(grid, GridSplit::ValidationSentences))},
        {"GRID s31", grid_inputs(grid, grid_speaker_utterances(grid, "s31"))},
        {"GRID s26", grid_inputs(grid, grid_speaker_utterances(grid, "s26"))},
        {"LibriVox, 5 utterances joined", librivox_input(librivox)}};
    std::printf(
        "| set | look-ahead s | utterances | audio s | weights r | weights RMSE | shown height r | shown height RMSE | "
        "lip height r | phone starts within 20 / 50 ms | real-time factor | ms per 100 ms piece (mean / max) |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    Aligner aligner;
    const std::vector<std::string> variants = {"", ", no text (voice only)"};
    for (size_t v = 0; v < variants.size(); ++v)
      for (double lookahead : lookaheads)
        for (const Set& set : sets) {
          const std::string name = set.name + variants[v];
          if (name.find(only) == std::string::npos) continue;
          if (set.inputs.empty()) {
            std::printf("| %s | (no data) |\n", name.c_str());
            continue;
          }
          Totals totals;
          for (const Input& input : set.inputs) measure(input, lookahead, v == 0, aligner, totals);
          print_row(name, lookahead, totals);
        }
  } catch (const Error& e) {
    std::fprintf(stderr, "stream_accuracy: %s\n", e.what());
    return 1;
  }
  return 0;
}
