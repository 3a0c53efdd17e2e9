// Japanese lip sync from the voice alone against the same with the transcript (issue 12): one table, one run.
//
//   japanese_voice_only [--ja-speech DIR] [--classes FILE | --classes-by-folder DIR]
//                       [--decoder SCALE,WEIGHT,ENTRY,MINIMUM[,BILABIAL[,M]]] [--seam SECONDS] [--diagnose] [--classes-only]
//
// --classes and --decoder try another class table (offline and live) or decoder parameters (offline only), --seam
// another seam for the live stream (StreamOptions::japanese_live_seam_seconds); --classes-only skips the other
// methods; --diagnose adds where live loses against offline, the phones synthesised as decoded: offline, the live front
// end's posteriors decoded offline (its running cepstral mean), the stream's committed phones synthesised offline
// (its fixed-lag commits), beside the stream's own frames (its windows and seams) with the same synthesis. --classes-by-folder
// DIR: each utterance's classes, offline and live, from DIR/FOLDER.tsv, FOLDER the ja-speech folder it is in (the embedded table
// has learnt from ja-speech: a fair figure takes each folder's from a table that left that folder out, `train_ja_phone_classes
// ... --leave-out FOLDER`), and the lips expected under the confusions of that table's recognition counted on the other folders
// (as scripts/train_phone_confusion.sh counts the embedded table's on all of ja-speech for data/recognition/ja_confusion.tsv);
// the live stream's cepstral mean starts from the other folders' utterances' (japanese_cepstral_mean_prior(), whose values the
// bench prints: all of them).
//
// Over the real utterances of ../shared/data/ja-speech (every .flac with its .txt transcript, in the folders
// below DIR): the reference is `vocalip animate AUDIO --text-file X.txt --lang ja` (forced alignment of the
// transcript, then synthesis with the built-in model at 30 fps); it is compared with `vocalip animate AUDIO`
// without the text, recognising English phones with the en-us phone model (what it did before --lang ja took
// effect without text), Japanese phone classes decoded from the phone posteriors (align/japanese_phone_decoder.h, what
// `animate --lang ja` does; PocketSphinx's phone search with a Japanese phone model, which it replaced, measured
// 45.0 % vowel, r 0.393, 52.2 % closed, and was deleted), and with `vocalip stream --lang ja` without the text (100 ms pieces,
// the default look-ahead of 150 ms; the same classes, live: align/streaming_japanese_decoder.h). Per utterance and pooled over
// all:
// - vowel: on speech frames (where the reference's weights are not at rest: some weight above kRest), the share
//   where the frame's dominant vowel (the largest weight, or rest if none is above kRest) is the reference's;
// - r: Pearson r of the weights, all five vowels' pooled, over the speech frames;
// - closed: the share of the transcript's m/b/p (and my/by/py) where the voice-only mouth is shut on a rig
//   (the height its weights show, sum K_n w_n, at most kRigClosedHeight: every vowel weight near 0, as
//   bench/synthesis_accuracy.cpp's "closure on a rig") within kClosureToleranceSeconds of the phone.
// And the Japanese recognition's real-time factor (its CPU time: one core, whatever else runs), and the live
// stream's CPU per second of audio and its slowest 100 ms piece.
// ../shared/data/ja-eval is never read.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "align/acoustic_model.h"
#include "align/aligner.h"
#include "align/japanese_phone_decoder.h"
#include "align/live_phone_posteriors.h"
#include "align/phone_posteriors.h"
#include "align/phone_recognition.h"
#include "align/streaming_japanese_decoder.h"
#include "audio/audio.h"
#include "core/error.h"
#include "core/input_limits.h"
#include "model/default_model.h"
#include "phones/phone_set.h"
#include "stream/streaming_lip_sync.h"
#include "synth/blend_weights.h"
#include "synth/phone_confusion.h"
#include "synth/synthesize.h"
#include "text/japanese.h"
#include "training/japanese_speech.h"
#include "training/phone_confusion_counts.h"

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

// confusion: null for the embedded table of the timeline's language.
Estimate offline(const Timeline& timeline, const UnitModel& model, const PhoneConfusion* confusion = nullptr) {
  SynthesisOptions options;
  options.confusion = confusion;
  SynthesisResult result = synthesize(timeline, model, options);
  return {std::move(result.weights), std::move(result.reproduction)};
}

// --diagnose: the phones synthesised as decoded, without the lips expected under the confusions (as the stream does).
Estimate as_decoded(const Timeline& timeline, const UnitModel& model) {
  SynthesisOptions options;
  options.recognition_samples = 0;
  SynthesisResult result = synthesize(timeline, model, options);
  return {std::move(result.weights), std::move(result.reproduction)};
}

struct LiveCost {
  double seconds = 0, slowest_piece = 0;
};

// committed: if not null, the phones the stream committed.
Estimate live(const Audio& audio, const UnitModel& model, StreamOptions options, LiveCost& cost, Timeline* committed = nullptr) {
  std::vector<std::int16_t> pcm = to_pcm16(audio.samples);
  options.recognised_language = Language::Japanese;
  StreamingLipSync sync(model, options);
  Estimate e{{options.synthesis.fps, sync.targets(), std::vector<std::vector<double>>(sync.targets().size())}, {}};
  auto add = [&e](const std::vector<StreamFrame>& frames) {
    for (const StreamFrame& f : frames)
      for (size_t n = 0; n < f.weights.size(); ++n) e.weights.weights[n].push_back(f.weights[n]);
  };
  constexpr size_t kPiece = kAlignSampleRate / 10;
  auto timed = [&cost](auto&& step) {
    const std::clock_t start = std::clock();
    auto frames = step();
    const double seconds = double(std::clock() - start) / CLOCKS_PER_SEC;
    cost.seconds += seconds, cost.slowest_piece = std::max(cost.slowest_piece, seconds);
    return frames;
  };
  for (size_t i = 0; i < pcm.size(); i += kPiece)
    add(timed([&] { return sync.push(std::span(pcm).subspan(i, std::min(kPiece, pcm.size() - i))); }));
  add(timed([&] { return sync.finish(); }));
  if (committed) *committed = sync.timeline();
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

constexpr int kMethods = 3;  // English phones, ja classes, ja live

void print_row(const std::string& name, double seconds, const Scores (&s)[kMethods]) {
  std::printf("| %s | %.1f | %zu |", name.c_str(), seconds, s[1].speech_frames);
  for (const Scores& x : s) std::printf(" %s |", percent(x.vowel_agrees, x.speech_frames).c_str());
  for (const Scores& x : s) std::printf(" %s |", fixed(x.weights.r()).c_str());
  std::printf(" %zu |", s[1].bilabials);
  for (const Scores& x : s) std::printf(" %s |", percent(x.closed, x.bilabials).c_str());
  std::printf("\n");
}

struct Settings {
  std::filesystem::path dir = std::filesystem::path(VOCALIP_SHARED_DATA_DEFAULT) / "ja-speech";
  std::optional<JapanesePhoneClasses> classes;
  std::filesystem::path classes_by_folder;
  JapaneseDecoderOptions decoder;
  bool classes_only = false;
  bool diagnose = false;
  double seam = StreamOptions{}.japanese_live_seam_seconds;
};

// One utterance of ja-speech, with what every method needs of it.
struct Utterance {
  std::filesystem::path file;
  Audio audio;
  Timeline aligned;              // the transcript's forced alignment
  FramePosteriors posteriors;    // the English phone posteriors the Japanese classes read
  double posterior_seconds = 0;  // CPU to score them
  std::vector<float> cepstral_mean;  // the mean its posteriors were normalised by
  std::string folder() const { return file.parent_path().filename().string(); }
};

// --classes-by-folder: each folder's class table, and the confusions of the recogniser with it as
// scripts/train_phone_confusion.sh counts the embedded table's on all of ja-speech, here on the other folders only
// (the embedded confusions have seen every folder).
struct FolderRecognition {
  JapanesePhoneClasses classes;
  PhoneConfusion confusion;
  std::vector<float> cepstral_prior;  // the live stream's (japanese_cepstral_mean_prior's, from the other folders)
};

// The mean of the utterances' cepstral means, those of `left_out` excepted: japanese_cepstral_mean_prior's values.
std::vector<float> cepstral_prior(const std::vector<Utterance>& utterances, const std::string& left_out = "") {
  std::vector<float> sum(utterances[0].cepstral_mean.size(), 0.0f);
  double n = 0;
  for (const Utterance& u : utterances)
    if (u.folder() != left_out) {
      for (size_t i = 0; i < sum.size(); ++i) sum[i] += u.cepstral_mean[i];
      n += 1;
    }
  for (float& s : sum) s = float(s / n);
  return sum;
}

std::map<std::string, FolderRecognition> by_folder(const std::vector<Utterance>& utterances, const Settings& settings) {
  std::map<std::string, FolderRecognition> out;
  for (const Utterance& u : utterances) {
    if (out.count(u.folder())) continue;
    const std::filesystem::path path = settings.classes_by_folder / (u.folder() + ".tsv");
    FolderRecognition& f = out[u.folder()];
    f.classes = parse_japanese_phone_classes(limits::read_limited_file(path, 64 << 20, "class table"), path.string());
    PhoneConfusionCounts counts;
    for (const Utterance& v : utterances)
      if (v.folder() != u.folder())
        count_phone_confusion(decode_japanese_phones(v.posteriors, v.audio.duration(), f.classes, settings.decoder), v.aligned,
                              counts);
    f.confusion = phone_confusion_from_counts(counts);
    f.cepstral_prior = cepstral_prior(utterances, u.folder());
  }
  return out;
}

int run(const Settings& settings) {
  const JapanesePhoneClasses& classes = settings.classes ? *settings.classes : default_japanese_phone_classes();
  const std::vector<std::filesystem::path> files = japanese_speech_files(settings.dir);
  if (files.empty()) throw Error("no .flac with its .txt under " + settings.dir.string());
  JapaneseFrontEnd front_end;
  Aligner aligner;
  const UnitModel& model = default_model();
  PhonePosteriorScorer scorer;
  align::AcousticModel acoustic(acoustic_model_directory({}));
  std::vector<Utterance> utterances;
  for (const std::filesystem::path& file : files) {
    JapaneseSpeech speech = load_japanese_speech(file, front_end, aligner);
    Utterance u{file, std::move(speech.audio), std::move(speech.aligned)};
    const std::clock_t start = std::clock();
    u.posteriors = scorer.score(u.audio);
    u.posterior_seconds = double(std::clock() - start) / CLOCKS_PER_SEC;
    const std::vector<int> senone{0};  // any: only the mean is read
    acoustic.score(
        u.audio.samples, [&]() -> const std::vector<int>& { return senone; }, [](const std::int16_t*) {});
    u.cepstral_mean = acoustic.cepstral_mean();
    utterances.push_back(std::move(u));
  }
  const std::map<std::string, FolderRecognition> folders =
      settings.classes_by_folder.empty() ? std::map<std::string, FolderRecognition>{} : by_folder(utterances, settings);
  Scores all[kMethods];
  double audio_seconds = 0, classes_seconds = 0;
  LiveCost live_cost;
  Scores steps[3];  // --diagnose
  std::printf(
      "| utterance | s | speech frames | vowel: en-us LM | ja classes | ja classes live | r: en-us LM | ja classes | ja classes "
      "live | m/b/p | closed: en-us LM | ja classes | ja classes live |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Utterance& u : utterances) {
    const SynthesisResult reference = synthesize(u.aligned, model);
    const FolderRecognition* own = folders.empty() ? nullptr : &folders.at(u.folder());
    Scores scores[kMethods];
    if (!settings.classes_only) {
      scores[0] = score(u.aligned, reference, offline(recognise_phones(u.audio), model));
      StreamOptions stream;
      stream.japanese_classes = own ? &own->classes : &classes;
      stream.synthesis.confusion = own ? &own->confusion : nullptr;
      stream.japanese_cepstral_prior = own ? &own->cepstral_prior : nullptr;
      stream.japanese_live_seam_seconds = settings.seam;
      Timeline committed;
      scores[2] = score(u.aligned, reference, live(u.audio, model, stream, live_cost, &committed));
      if (settings.diagnose) {
        const JapanesePhoneClasses& c = own ? own->classes : classes;
        LivePhonePosteriors front_end({}, own ? own->cepstral_prior : japanese_cepstral_mean_prior());
        const double d = u.audio.duration();
        steps[0].add(score(u.aligned, reference, as_decoded(decode_japanese_phones(u.posteriors, d, c), model)));
        steps[1].add(score(u.aligned, reference, as_decoded(decode_japanese_phones(front_end.score(u.audio), d, c), model)));
        steps[2].add(score(u.aligned, reference, as_decoded(committed, model)));
      }
    }
    const std::clock_t start = std::clock();
    const Timeline decoded =
        decode_japanese_phones(u.posteriors, u.audio.duration(), own ? own->classes : classes, settings.decoder);
    classes_seconds += u.posterior_seconds + double(std::clock() - start) / CLOCKS_PER_SEC;
    audio_seconds += u.audio.duration();
    scores[1] = score(u.aligned, reference, offline(decoded, model, own ? &own->confusion : nullptr));
    print_row(u.file.stem().string(), u.audio.duration(), scores);
    for (int m = 0; m < kMethods; ++m) all[m].add(scores[m]);
  }
  print_row("**all " + std::to_string(files.size()) + "**", audio_seconds, all);
  std::printf("\nreal-time factor, one core (%.1f s of audio): posteriors and the class decoder %.4f\n", audio_seconds,
              classes_seconds / audio_seconds);
  std::printf("cepstral mean of the utterances (japanese_cepstral_mean_prior):");
  for (float m : cepstral_prior(utterances)) std::printf(" %.2f", m);
  std::printf("\n");
  const char* step_names[3] = {"offline", "the live front end's posteriors, decoded offline",
                               "the stream's committed phones, synthesised offline"};
  for (int i = 0; settings.diagnose && i < 3; ++i)
    std::printf("where live loses, the phones as decoded (no confusions): %s: vowel %s, r %s, closed %s\n", step_names[i],
                percent(steps[i].vowel_agrees, steps[i].speech_frames).c_str(), fixed(steps[i].weights.r()).c_str(),
                percent(steps[i].closed, steps[i].bilabials).c_str());
  if (!settings.classes_only)
    std::printf("live stream (recognition and synthesis): %.4f s of CPU per second of audio, slowest 100 ms piece %.1f ms\n",
                live_cost.seconds / audio_seconds, 1000 * live_cost.slowest_piece);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Settings settings;
  try {
    for (int i = 1; i < argc; ++i) {
      if (std::strcmp(argv[i], "--ja-speech") == 0 && i + 1 < argc) {
        settings.dir = argv[++i];
      } else if (std::strcmp(argv[i], "--classes") == 0 && i + 1 < argc) {
        const std::string path = argv[++i];
        settings.classes = parse_japanese_phone_classes(limits::read_limited_file(path, 64 << 20, "class table"), path);
      } else if (std::strcmp(argv[i], "--classes-by-folder") == 0 && i + 1 < argc) {
        settings.classes_by_folder = argv[++i];
      } else if (std::strcmp(argv[i], "--decoder") == 0 && i + 1 < argc) {
        JapaneseDecoderOptions& d = settings.decoder;
        if (std::sscanf(argv[++i], "%lf,%lf,%lf,%d,%lf,%lf", &d.score_scale, &d.language_weight, &d.entry_cost, &d.minimum_frames,
                        &d.bilabial_bonus, &d.m_bonus) < 4)
          throw Error("--decoder takes SCALE,WEIGHT,ENTRY,MINIMUM[,BILABIAL[,M]]");
      } else if (std::strcmp(argv[i], "--seam") == 0 && i + 1 < argc) {
        settings.seam = std::atof(argv[++i]);
      } else if (std::strcmp(argv[i], "--diagnose") == 0) {
        settings.diagnose = true;
      } else if (std::strcmp(argv[i], "--classes-only") == 0) {
        settings.classes_only = true;
      } else {
        std::fprintf(stderr,
                     "usage: %s [--ja-speech DIR] [--classes FILE | --classes-by-folder DIR] [--decoder "
                     "SCALE,WEIGHT,ENTRY,MINIMUM[,BILABIAL[,M]]] [--seam SECONDS] [--diagnose] [--classes-only]\n",
                     argv[0]);
        return 2;
      }
    }
    return run(settings);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "japanese_voice_only: %s\n", e.what());
    return 1;
  }
}
