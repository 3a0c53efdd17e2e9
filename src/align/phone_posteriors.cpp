#include "align/phone_posteriors.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "align/acoustic_model.h"
#include "align/phone_classes.h"

namespace vocalip {
namespace {
constexpr size_t kProgressEveryFrames = 500;  // frames (5 s of audio) between progress reports
}  // namespace

namespace align {

PhoneClasses::PhoneClasses(const AcousticModel& model) : phones(model.phone_names()) {
  for (int p = 0; p < int(phones.size()); ++p) {
    hmms.push_back(model.context_independent_hmm(p));
    senones.insert(senones.end(), hmms.back().senones.begin(), hmms.back().senones.end());
  }
}

void PhoneClasses::append_posteriors(const std::int16_t* costs, double scale, std::vector<float>& out) const {
  thread_local std::vector<double> log_likelihood;
  log_likelihood.resize(phones.size());
  double best = -INFINITY;
  for (size_t p = 0; p < phones.size(); ++p) {
    int cost = costs[hmms[p].senones[0]];
    for (int senone : hmms[p].senones) cost = std::min<int>(cost, costs[senone]);
    log_likelihood[p] = -cost * kScoreUnitNats * scale;
    best = std::max(best, log_likelihood[p]);
  }
  double total = 0;
  for (double& l : log_likelihood) total += (l = std::exp(l - best));
  for (double l : log_likelihood) out.push_back(float(l / total));
}

}  // namespace align

struct PhonePosteriorScorer::Impl {
  align::AcousticModel model;
  align::PhoneClasses classes;
  explicit Impl(const AlignerOptions& options) : model(acoustic_model_directory(options)), classes(model) {}
};

PhonePosteriorScorer::PhonePosteriorScorer(const AlignerOptions& options) : impl_(std::make_unique<Impl>(options)) {}
PhonePosteriorScorer::~PhonePosteriorScorer() = default;

FramePosteriors PhonePosteriorScorer::score(const Audio& input, double scale, const Progress& progress) {
  std::optional<Audio> resampled;  // the input itself at 16 kHz: no copy
  if (input.sample_rate != kAlignSampleRate && !input.samples.empty())
    resampled = to_mono_resampled(input.samples, 1, input.sample_rate);
  const Audio& audio = resampled ? *resampled : input;
  FramePosteriors out;
  out.classes = impl_->classes.phones;
  out.first_frame_time = impl_->model.window_centre_offset();
  out.frame_seconds = align::kFrameSeconds;
  const size_t classes = out.classes.size();
  // Stretches start on the frame grid, so frames keep one 10 ms clock across them.
  const size_t hop = size_t(std::lround(align::kFrameSeconds * kAlignSampleRate));
  const size_t stretch = size_t(kPosteriorStretchSeconds * kAlignSampleRate) / hop * hop;
  for (size_t start = 0; start < audio.samples.size(); start += stretch) {
    const size_t length = std::min(stretch, audio.samples.size() - start);
    const size_t first = start / hop;  // this stretch's frame 0 on the whole recording's clock
    // The stretch before may end a few frames short of this one's first (its last analysis window) or reach
    // past it (the padded end): its last frame stands in for the missing ones, the ones past it are dropped.
    while (start > 0 && out.frames() < first) {
      const std::vector<float> last(out.values.end() - long(classes), out.values.end());
      out.values.insert(out.values.end(), last.begin(), last.end());
    }
    out.values.resize(first * classes);
    impl_->model.score(
        std::span<const float>(audio.samples).subspan(start, length),
        [&]() -> const std::vector<int>& { return impl_->classes.senones; },
        [&](const std::int16_t* costs) {
          impl_->classes.append_posteriors(costs, scale, out.values);
          if (progress && out.frames() % kProgressEveryFrames == 0)
            progress(std::min(1.0, double(out.frames()) * align::kFrameSeconds / audio.duration()));
        });
  }
  if (progress) progress(1.0);
  return out;
}

std::optional<FramePosteriors> transcript_lip_posteriors(const Audio& audio, Language language, PhonePosteriorScorer* scorer,
                                                         const Progress& progress) {
  if (language != Language::English || audio.samples.empty()) return std::nullopt;
  return scorer ? scorer->score(audio, kPosteriorScale, progress)
                : PhonePosteriorScorer().score(audio, kPosteriorScale, progress);
}

}  // namespace vocalip
