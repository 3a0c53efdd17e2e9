#include "align/live_phone_posteriors.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "align/acoustic_model.h"
#include "align/phone_classes.h"
#include "audio/audio.h"
#include "core/error.h"

namespace vocalip {

struct LivePhonePosteriors::Impl {
  align::AcousticModel model;
  align::PhoneClasses classes;
  std::vector<float> values;  // frames [base, frames) x classes
  size_t base = 0;            // the first frame in values
  size_t first_kept = 0;      // frames before it are forgotten (they may still be in values)
  size_t frames = 0;
  bool finished = false;
  std::vector<float> prior;  // empty: the model's
  Impl(const AlignerOptions& options, std::vector<float> p)
      : model(acoustic_model_directory(options)), classes(model), prior(std::move(p)) {
    model.start_live(prior);
  }

  void scored(const std::int16_t* costs) {
    classes.append_posteriors(costs, 1, values);
    ++frames;
  }
};

LivePhonePosteriors::LivePhonePosteriors(const AlignerOptions& options, std::vector<float> cepstral_mean_prior)
    : impl_(std::make_unique<Impl>(options, std::move(cepstral_mean_prior))) {}
LivePhonePosteriors::~LivePhonePosteriors() = default;
LivePhonePosteriors::LivePhonePosteriors(LivePhonePosteriors&&) noexcept = default;
LivePhonePosteriors& LivePhonePosteriors::operator=(LivePhonePosteriors&&) noexcept = default;

void LivePhonePosteriors::push(std::span<const std::int16_t> samples) {
  Impl& s = *impl_;
  if (s.finished) throw Error("internal: audio pushed into live phone posteriors after their end");
  s.model.feed_live(
      samples, [&]() -> const std::vector<int>& { return s.classes.senones; }, [&](const std::int16_t* c) { s.scored(c); });
}

void LivePhonePosteriors::finish() {
  Impl& s = *impl_;
  if (s.finished) return;
  s.model.end_live([&]() -> const std::vector<int>& { return s.classes.senones; }, [&](const std::int16_t* c) { s.scored(c); });
  s.finished = true;
}

const std::vector<std::string>& LivePhonePosteriors::classes() const { return impl_->classes.phones; }
double LivePhonePosteriors::first_frame_time() const { return impl_->model.window_centre_offset(); }
size_t LivePhonePosteriors::frames() const { return impl_->frames; }
size_t LivePhonePosteriors::first_kept() const { return impl_->first_kept; }

const float* LivePhonePosteriors::frame(size_t i) const {
  const Impl& s = *impl_;
  return s.values.data() + (i - s.base) * s.classes.phones.size();
}

void LivePhonePosteriors::forget_before(size_t frame) {
  Impl& s = *impl_;
  s.first_kept = std::clamp(frame, s.first_kept, s.frames);
  // Erased in batches: each frame is moved a bounded number of times.
  if (s.first_kept - s.base >= 1024) {
    s.values.erase(s.values.begin(), s.values.begin() + long((s.first_kept - s.base) * s.classes.phones.size()));
    s.base = s.first_kept;
  }
}

FramePosteriors LivePhonePosteriors::since(size_t first) const {
  const Impl& s = *impl_;
  first = std::clamp(first, s.first_kept, s.frames);
  FramePosteriors out;
  out.classes = s.classes.phones;
  out.frame_seconds = align::kFrameSeconds;
  out.first_frame_time = first_frame_time() + double(first) * align::kFrameSeconds;
  out.values.assign(s.values.begin() + long((first - s.base) * out.classes.size()), s.values.end());
  return out;
}

FramePosteriors LivePhonePosteriors::score(const Audio& input) {
  std::optional<Audio> resampled;  // the input itself at 16 kHz: no copy
  if (input.sample_rate != kAlignSampleRate && !input.samples.empty())
    resampled = to_mono_resampled(input.samples, 1, input.sample_rate);
  const Audio& audio = resampled ? *resampled : input;
  const std::vector<std::int16_t> pcm = to_pcm16(audio.samples);
  Impl& s = *impl_;
  s.model.start_live(s.prior);
  s.values.clear();
  s.base = s.first_kept = s.frames = 0;
  s.finished = false;
  push(pcm);
  finish();
  return since(0);
}

}  // namespace vocalip
