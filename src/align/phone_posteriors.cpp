#include "align/phone_posteriors.h"

#include <algorithm>
#include <cmath>

#include "align/acoustic_model.h"

namespace vocalip {

struct PhonePosteriorScorer::Impl {
  align::AcousticModel model;
  std::vector<std::string> phones;
  std::vector<align::PhoneHmm> hmms;  // each phone's context-independent states
  std::vector<int> senones;           // every one of those states' senones: the scorer is asked for these alone
  explicit Impl(const AlignerOptions& options) : model(acoustic_model_directory(options)), phones(model.phone_names()) {
    for (int p = 0; p < int(phones.size()); ++p) {
      hmms.push_back(model.context_independent_hmm(p));
      senones.insert(senones.end(), hmms.back().senones.begin(), hmms.back().senones.end());
    }
  }
};

PhonePosteriorScorer::PhonePosteriorScorer(const AlignerOptions& options) : impl_(std::make_unique<Impl>(options)) {}
PhonePosteriorScorer::~PhonePosteriorScorer() = default;

FramePosteriors PhonePosteriorScorer::score(const Audio& input, double scale) {
  const Audio audio = input.sample_rate == kAlignSampleRate || input.samples.empty()
                          ? input
                          : to_mono_resampled(input.samples, 1, input.sample_rate);
  FramePosteriors out;
  out.classes = impl_->phones;
  out.first_frame_time = impl_->model.window_centre_offset();
  out.frame_seconds = align::kFrameSeconds;
  const size_t classes = out.classes.size();
  // Stretches start on the frame grid, so frames keep one 10 ms clock across them.
  const size_t hop = size_t(std::lround(align::kFrameSeconds * kAlignSampleRate));
  const size_t stretch = size_t(kPosteriorStretchSeconds * kAlignSampleRate) / hop * hop;
  std::vector<double> log_likelihood(classes);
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
        std::span<const float>(audio.samples).subspan(start, length), [&]() -> const std::vector<int>& { return impl_->senones; },
        [&](const std::int16_t* costs) {
          double best = -INFINITY;
          for (size_t p = 0; p < classes; ++p) {
            int cost = costs[impl_->hmms[p].senones[0]];
            for (int senone : impl_->hmms[p].senones) cost = std::min<int>(cost, costs[senone]);
            log_likelihood[p] = -cost * align::kScoreUnitNats * scale;
            best = std::max(best, log_likelihood[p]);
          }
          double total = 0;
          for (double& l : log_likelihood) total += (l = std::exp(l - best));
          for (double l : log_likelihood) out.values.push_back(float(l / total));
        });
  }
  return out;
}

std::optional<FramePosteriors> transcript_lip_posteriors(const Audio& audio, Language language, PhonePosteriorScorer* scorer) {
  if (language != Language::English || audio.samples.empty()) return std::nullopt;
  return scorer ? scorer->score(audio) : PhonePosteriorScorer().score(audio);
}

}  // namespace vocalip
