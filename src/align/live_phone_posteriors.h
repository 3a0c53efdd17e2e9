#pragma once
// Frame-level phone posteriors of a live stream: phone_posteriors.h's, from the same senone scorer, but fed as the
// audio arrives, with the running cepstral mean of the live front end (AcousticModel::feed_live, as the streaming
// aligner's): what the live lips are regressed from (stream/), and what their regression is learnt on
// (live_phone_posteriors() below, tools/train_lip_regression --live), so that both see the same values.
//
// Frame i (its analysis window centred at first_frame_time() + i * 10 ms) is scored once the audio reaches the end of
// frame i + 3's analysis window (the delta features look 3 frames ahead): the posteriors lag the newest audio by
// kLivePosteriorLagSeconds and more, never less. A frame's values do not depend on the audio after that point, nor on
// how the audio is cut into pieces.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "align/aligner.h"
#include "audio/audio.h"
#include "core/frame_posteriors.h"

namespace vocalip {

class LivePhonePosteriors {
 public:
  // Loads the acoustic model; throws Error. cepstral_mean_prior: where the running cepstral mean starts
  // (AcousticModel::start_live; empty: the model's own, measured on English).
  explicit LivePhonePosteriors(const AlignerOptions& options = {}, std::vector<float> cepstral_mean_prior = {});
  ~LivePhonePosteriors();
  LivePhonePosteriors(LivePhonePosteriors&&) noexcept;
  LivePhonePosteriors& operator=(LivePhonePosteriors&&) noexcept;

  // The next samples (16 kHz mono): scores every frame they complete.
  void push(std::span<const std::int16_t> samples);
  // The audio has ended: scores the frames its end completes.
  void finish();

  const std::vector<std::string>& classes() const;
  double first_frame_time() const;  // seconds: the time frame 0 stands for
  size_t frames() const;            // scored since the start of the stream
  // Frames before this one are no longer kept (forget_before).
  size_t first_kept() const;
  const float* frame(size_t i) const;  // i in [first_kept(), frames())
  void forget_before(size_t frame);
  // The kept frames from `first` on (at least first_kept()), as plain data: first_frame_time is that frame's time.
  FramePosteriors since(size_t first) const;

  // A whole recording as a live stream scores it (resampled to 16 kHz if need be): every frame, the last ones at its
  // end. Forgets the stream before and leaves this one finished.
  FramePosteriors score(const Audio& audio);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// How far the newest scored frame's time lies behind the audio fed at least (pocketsphinx-en-us: frame i, centred at
// i * 10 ms + 12.8 ms, is scored once the audio reaches (i + 3) * 10 ms + 25.6 ms, the end of frame i + 3's window).
inline constexpr double kLivePosteriorLagSeconds = 0.0428125;

}  // namespace vocalip
