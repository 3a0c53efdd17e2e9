#include "align/aligner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <span>
#include <string>

#include "align/acoustic_model.h"
#include "align/alignment_graph.h"
#include "align/viterbi_search.h"
#include "core/error.h"

namespace vocalip {
namespace {

using align::kFrameSeconds;
using align::kScoreUnitNats;

// Confidence compares the aligned path with the best context-independent phone state on every this many
// frames (scoring those states costs time, and a sample of the frames measures the match as well).
constexpr size_t kReferenceEvery = 4;

constexpr size_t kProgressEvery = 500;  // frames (5 s of audio) between progress reports

// Timeline::confidence is the mean log-likelihood per frame of the aligned states relative to the best
// context-independent state (nats; can be above 0, as context-dependent states fit better). Calibrated on
// LibriVox (pocketsphinx-testdata) and CMU ARCTIC: matched transcripts -0.4 .. 0.9, another utterance's
// transcript -8 .. -5.5 (or no alignment at all); emuR's Australian speech, matched, -1.6 .. 0.6.
constexpr double kLowConfidence = -3.0;

// Audio is scored in stretches of at most this length, cut in the quietest spot of the last part, so that
// features (and their per-stretch mean normalisation) stay close to what the model saw in training and the
// memory for features stays bounded. Shorter inputs are one stretch.
constexpr double kLongestStretch = 40;
constexpr double kCutSearchFrom = 20;  // seconds into a stretch where the search for a quiet cut begins
constexpr double kCutSearchTo = 30;
constexpr double kQuietWindow = 0.2;  // seconds of lowest energy that a cut is centred in

}  // namespace

std::filesystem::path acoustic_model_directory(const AlignerOptions& options) {
  std::filesystem::path dir = options.model_dir;
  if (dir.empty()) {
    const char* env = std::getenv("VOCALIP_POCKETSPHINX_MODEL");
    dir = env && *env ? std::filesystem::path(env) : std::filesystem::path(VOCALIP_POCKETSPHINX_MODEL_DIR);
  }
  // Accept both the package folder (which holds the dictionary and en-us/) and the acoustic model itself.
  if (!std::filesystem::exists(dir / "mdef") && std::filesystem::exists(dir / "en-us" / "mdef")) dir /= "en-us";
  return dir;
}

namespace {

// Start samples of the stretches the audio is scored in (each a multiple of the frame shift, so frames
// keep one 10 ms grid across stretches).
std::vector<size_t> stretch_starts(std::span<const float> samples) {
  const size_t rate = kAlignSampleRate, hop = size_t(kFrameSeconds * rate);
  const size_t window = size_t(kQuietWindow * rate) / hop;
  std::vector<size_t> starts{0};
  while (samples.size() - starts.back() > size_t(kLongestStretch * rate)) {
    const size_t from = starts.back() + size_t(kCutSearchFrom * rate), to = starts.back() + size_t(kCutSearchTo * rate);
    // Energy per frame, then the window of frames with the least total energy.
    std::vector<double> energy;
    for (size_t i = from; i + hop <= to; i += hop) {
      double sum = 0;
      for (size_t k = i; k < i + hop; ++k) sum += double(samples[k]) * samples[k];
      energy.push_back(sum);
    }
    double running = 0, quietest = INFINITY;
    size_t cut = from;
    for (size_t f = 0; f < energy.size(); ++f) {
      running += energy[f] - (f >= window ? energy[f - window] : 0);
      if (f + 1 >= window && running < quietest) quietest = running, cut = from + (f + 1 - window / 2) * hop;
    }
    starts.push_back(cut);
  }
  return starts;
}

// The time a phone change between frame-1 and frame happens: halfway between the two frames' centres.
double boundary_time(double frame_start, double window_centre_offset) {
  return frame_start + window_centre_offset - kFrameSeconds / 2;
}

// Segments of the transcript's phones (and pauses) from the best path. The acoustic phones of one
// transcript phone (Japanese ts = T S) make one segment.
Timeline timeline_of_path(const align::SearchResult& best, const align::AlignmentGraph& graph,
                          const Transcript& transcript, const std::vector<double>& frame_start,
                          double window_centre_offset, double duration) {
  Timeline timeline;
  timeline.language = transcript.language;
  auto& segments = timeline.segments;
  const align::GraphNode* previous = nullptr;
  for (const align::NodeSpan& span : best.path) {
    const align::GraphNode& node = graph.nodes[size_t(span.node)];
    const bool same_phone = previous && node.word >= 0 && previous->word == node.word && previous->phone == node.phone;
    previous = &node;
    if (same_phone) continue;
    const double start = span.first_frame == 0 ? 0.0 : boundary_time(frame_start[size_t(span.first_frame)], window_centre_offset);
    if (!segments.empty()) segments.back().end = start;
    if (node.word < 0) {
      segments.push_back({start, 0, kPause, ""});
    } else {
      const Word& word = transcript.words[size_t(node.word)];
      segments.push_back({start, 0, word.phones[size_t(node.phone)], word.text});
    }
  }
  segments.back().end = duration;
  return timeline;
}

// Why no path reached the end: too little audio for the phones (each needs 3 frames), or a mismatch.
[[noreturn]] void throw_unalignable(const align::AlignmentGraph& graph, size_t frames, double duration) {
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.2f s", duration);
  if (frames < 3 * size_t(graph.acoustic_phones))
    throw Error(std::string("the audio (") + seconds + ") is too short for its transcript; check that the text belongs to this recording");
  throw Error(std::string("the transcript does not match the audio (") + seconds +
              "): no alignment fits; check that the text belongs to this recording and the language is right");
}

}  // namespace

struct Aligner::Impl {
  align::AcousticModel model;
  explicit Impl(const AlignerOptions& options) : model(acoustic_model_directory(options)) {}

  Timeline align(const Audio& input, const Transcript& transcript, const Progress& progress);
};

Aligner::Aligner(const AlignerOptions& options) : impl_(std::make_unique<Impl>(options)) {}
Aligner::~Aligner() = default;
Aligner::Aligner(Aligner&&) noexcept = default;
Aligner& Aligner::operator=(Aligner&&) noexcept = default;

Timeline Aligner::align(const Audio& audio, const Transcript& transcript, const Progress& progress) {
  return impl_->align(audio, transcript, progress);
}

Timeline Aligner::Impl::align(const Audio& input, const Transcript& transcript, const Progress& progress) {
  if (input.samples.empty()) throw Error("cannot align: the audio is empty");
  Audio resampled;  // only for input at another rate; 16 kHz input is used in place
  if (input.sample_rate != kAlignSampleRate) resampled = to_mono_resampled(input.samples, 1, input.sample_rate);
  const Audio& audio = input.sample_rate == kAlignSampleRate ? input : resampled;
  const align::AlignmentGraph graph = align::build_alignment_graph(transcript, model);
  align::ViterbiSearch search(graph, align::kAlignmentSearch);

  const std::span<const float> samples(audio.samples);
  const std::vector<size_t> starts = stretch_starts(samples);
  std::vector<double> frame_start;  // seconds
  std::vector<int> wanted;
  for (size_t i = 0; i < starts.size(); ++i) {
    const size_t end = i + 1 < starts.size() ? starts[i + 1] : samples.size();
    const double offset = double(starts[i]) / kAlignSampleRate;
    const size_t first_frame = frame_start.size();
    auto is_reference_frame = [&] { return frame_start.size() % kReferenceEvery == 0; };
    model.score(
        samples.subspan(starts[i], end - starts[i]),
        [&]() -> const std::vector<int>& {
          wanted = search.wanted_senones();
          if (is_reference_frame())
            for (int senone = 0; senone < model.context_independent_senones(); ++senone) wanted.push_back(senone);
          return wanted;
        },
        [&](const std::int16_t* costs) {
          std::optional<float> reference;
          if (is_reference_frame())
            reference = *std::min_element(costs, costs + model.context_independent_senones());
          frame_start.push_back(offset + double(frame_start.size() - first_frame) * kFrameSeconds);
          search.step(costs, reference);
          if (progress && frame_start.size() % kProgressEvery == 0)
            progress(std::min(1.0, frame_start.back() / audio.duration()));
        });
    if (progress) progress(double(end) / double(samples.size()));
  }

  const align::SearchResult best = search.best_path();
  if (best.path.empty()) throw_unalignable(graph, frame_start.size(), audio.duration());
  Timeline timeline = timeline_of_path(best, graph, transcript, frame_start, model.window_centre_offset(),
                                       audio.duration());
  timeline.confidence = best.reference_frames > 0 ? -best.excess_cost * kScoreUnitNats / best.reference_frames : 0;
  timeline.low_confidence = timeline.confidence < kLowConfidence;
  return timeline;
}

}  // namespace vocalip
