// Japanese lip sync from the voice alone against the same with the transcript (issue 12): one table, one run.
//
//   japanese_voice_only [--ja-speech DIR]
//
// Over the real utterances of ../shared/data/ja-speech (every .flac with its .txt transcript, in the folders
// below DIR): the reference is `vocalip animate AUDIO --text-file X.txt --lang ja` (forced alignment of the
// transcript, then synthesis with the built-in model at 30 fps); it is compared with `vocalip animate AUDIO`
// without the text, recognising English phones with the en-us phone model (what it did before --lang ja took
// effect without text) and Japanese ones (`--lang ja`), and with `vocalip stream --lang ja` without the text (100 ms
// pieces, the default look-ahead of 150 ms). Per utterance and pooled over all:
// - vowel: on speech frames (where the reference's weights are not at rest: some weight above kRest), the share
//   where the frame's dominant vowel (the largest weight, or rest if none is above kRest) is the reference's;
// - r: Pearson r of the weights, all five vowels' pooled, over the speech frames;
// - closed: the share of the transcript's m/b/p (and my/by/py) where the voice-only mouth is shut on a rig
//   (the height its weights show, sum K_n w_n, at most kRigClosedHeight: every vowel weight near 0, as
//   bench/synthesis_accuracy.cpp's "closure on a rig") within kClosureToleranceSeconds of the phone.
// And the voice-only recognition's real-time factor (its CPU time: one core, whatever else runs).
// ../shared/data/ja-eval is never read.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "align/aligner.h"
#include "align/phone_recognition.h"
#include "audio/audio.h"
#include "core/error.h"
#include "core/input_limits.h"
#include "model/default_model.h"
#include "phones/phone_set.h"
#include "stream/streaming_lip_sync.h"
#include "synth/blend_weights.h"
#include "synth/synthesize.h"
#include "text/japanese.h"

namespace {

using namespace vocalip;

constexpr double kRest = 0.05;                     // a weight at most this is at rest
constexpr double kRigClosedHeight = 0.05;          // as bench/synthesis_accuracy.cpp
constexpr double kClosureToleranceSeconds = 0.04;  // as bench/synthesis_accuracy.cpp

// Sums for Pearson r.
struct Correlation {
  double n = 0, x = 0, y = 0, xx = 0, yy = 0, xy = 0;
  void add(double a, double b) { n += 1, x += a, y += b, xx += a * a, yy += b * b, xy += a * b; }
  double r() const {
    const double cov = xy - x * y / n, vx = xx - x * x / n, vy = yy - y * y / n;
    return vx > 0 && vy > 0 ? cov / std::sqrt(vx * vy) : NAN;
  }
};

struct Scores {
  size_t speech_frames = 0, vowel_agrees = 0, bilabials = 0, closed = 0;
  Correlation weights;
  void add(const Scores& o) {
    speech_frames += o.speech_frames, vowel_agrees += o.vowel_agrees, bilabials += o.bilabials, closed += o.closed;
    weights.n += o.weights.n, weights.x += o.weights.x, weights.y += o.weights.y;
    weights.xx += o.weights.xx, weights.yy += o.weights.yy, weights.xy += o.weights.xy;
  }
};

// The dominant vowel of frame k: the index of the largest weight, or -1 at rest.
int dominant(const WeightTrack& w, size_t k) {
  int best = -1;
  double top = kRest;
  for (size_t n = 0; n < w.weights.size(); ++n)
    if (k < w.weights[n].size() && w.weights[n][k] > top) top = w.weights[n][k], best = int(n);
  return best;
}

// The voice-only estimate: its weights and the lips they show.
struct Estimate {
  WeightTrack weights;
  LipTrajectory shown;
};

Estimate offline(const Timeline& timeline, const UnitModel& model) {
  SynthesisResult result = synthesize(timeline, model);
  return {std::move(result.weights), std::move(result.reproduction)};
}

Estimate live(const Audio& audio, const UnitModel& model) {
  std::vector<std::int16_t> pcm(audio.samples.size());
  std::transform(audio.samples.begin(), audio.samples.end(), pcm.begin(),
                 [](float s) { return std::int16_t(std::lround(std::clamp(s, -1.0f, 1.0f) * 32767)); });
  StreamOptions options;
  options.recognised_language = Language::Japanese;
  StreamingLipSync sync(model, options);
  Estimate e{{options.synthesis.fps, sync.targets(), std::vector<std::vector<double>>(sync.targets().size())}, {}};
  auto add = [&e](const std::vector<StreamFrame>& frames) {
    for (const StreamFrame& f : frames)
      for (size_t n = 0; n < f.weights.size(); ++n) e.weights.weights[n].push_back(f.weights[n]);
  };
  constexpr size_t kPiece = kAlignSampleRate / 10;
  for (size_t i = 0; i < pcm.size(); i += kPiece) add(sync.push(std::span(pcm).subspan(i, std::min(kPiece, pcm.size() - i))));
  add(sync.finish());
  e.shown = reproduce_lips(e.weights, vowel_blend_targets(model));
  return e;
}

Scores score(const Timeline& aligned, const SynthesisResult& reference, const Estimate& voice_only) {
  Scores s;
  const WeightTrack& ref = reference.weights;
  const WeightTrack& est = voice_only.weights;
  const size_t frames = std::min(ref.weights[0].size(), est.weights[0].size());
  for (size_t k = 0; k < frames; ++k) {
    const int truth = dominant(ref, k);
    if (truth < 0) continue;
    ++s.speech_frames;
    s.vowel_agrees += dominant(est, k) == truth;
    for (size_t n = 0; n < ref.weights.size(); ++n) s.weights.add(ref.weights[n][k], est.weights[n][k]);
  }
  const double fps = est.fps;
  for (size_t i = 0; i < aligned.segments.size(); ++i) {
    if (lip_group(aligned, i) != "bilabial") continue;
    ++s.bilabials;
    const double from = aligned.segments[i].start - kClosureToleranceSeconds,
                 to = aligned.segments[i].end + kClosureToleranceSeconds;
    bool shut = false;
    for (size_t k = size_t(std::max(0.0, std::ceil(from * fps))); k < voice_only.shown.samples.size() && k / fps <= to; ++k)
      shut = shut || voice_only.shown.samples[k].height <= kRigClosedHeight;
    s.closed += shut;
  }
  return s;
}

std::string percent(size_t part, size_t whole) {
  if (whole == 0) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f %%", 100.0 * double(part) / double(whole));
  return buffer;
}

std::string fixed(double v) {
  if (std::isnan(v)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", v);
  return buffer;
}

// One row: the English-recognition, Japanese and Japanese live scores.
void print_row(const std::string& name, double seconds, const Scores (&s)[3]) {
  std::printf("| %s | %.1f | %zu |", name.c_str(), seconds, s[0].speech_frames);
  for (const Scores& x : s) std::printf(" %s |", percent(x.vowel_agrees, x.speech_frames).c_str());
  for (const Scores& x : s) std::printf(" %s |", fixed(x.weights.r()).c_str());
  std::printf(" %zu |", s[0].bilabials);
  for (const Scores& x : s) std::printf(" %s |", percent(x.closed, x.bilabials).c_str());
  std::printf("\n");
}

std::vector<std::filesystem::path> utterances(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir))
    if (entry.path().extension() == ".flac" &&
        std::filesystem::exists(std::filesystem::path(entry.path()).replace_extension(".txt")))
      out.push_back(entry.path());
  std::sort(out.begin(), out.end());
  return out;
}

int run(const std::filesystem::path& dir) {
  const std::vector<std::filesystem::path> files = utterances(dir);
  if (files.empty()) throw Error("no .flac with its .txt under " + dir.string());
  JapaneseFrontEnd front_end;
  Aligner aligner;
  const UnitModel& model = default_model();
  Scores all[3];
  double audio_seconds = 0, recognition_seconds = 0;
  std::printf(
      "| utterance | s | speech frames | vowel: en-us LM | ja | ja live | r: en-us LM | ja | ja live | m/b/p | closed: en-us LM "
      "| ja "
      "| ja live |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::filesystem::path& file : files) {
    const Audio audio = load_audio(file);
    const std::string text =
        limits::read_limited_file(std::filesystem::path(file).replace_extension(".txt"), limits::kTranscriptBytes, "text file");
    const Timeline aligned = aligner.align(audio, front_end.read(text));
    const SynthesisResult reference = synthesize(aligned, model);
    const Estimate english = offline(recognise_phones(audio), model);
    const std::clock_t start = std::clock();
    const Timeline recognised = recognise_phones(audio, {}, {}, Language::Japanese);
    recognition_seconds += double(std::clock() - start) / CLOCKS_PER_SEC;
    audio_seconds += audio.duration();
    const Scores scores[3] = {score(aligned, reference, english), score(aligned, reference, offline(recognised, model)),
                              score(aligned, reference, live(audio, model))};
    print_row(file.stem().string(), audio.duration(), scores);
    for (int m = 0; m < 3; ++m) all[m].add(scores[m]);
  }
  print_row("**all " + std::to_string(files.size()) + "**", audio_seconds, all);
  std::printf("\n--lang ja recognition: real-time factor %.4f (%.1f s of audio)\n", recognition_seconds / audio_seconds,
              audio_seconds);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path dir = std::filesystem::path(VOCALIP_SHARED_DATA_DEFAULT) / "ja-speech";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--ja-speech") == 0 && i + 1 < argc) {
      dir = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s [--ja-speech DIR]\n", argv[0]);
      return 2;
    }
  }
  try {
    return run(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "japanese_voice_only: %s\n", e.what());
    return 1;
  }
}
