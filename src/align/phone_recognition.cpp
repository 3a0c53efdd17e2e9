#include "align/phone_recognition.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "align/streaming_recogniser.h"
#include "audio/audio.h"
#include "core/error.h"

namespace vocalip {
namespace {

// Narrow band: the share of the energy above kNarrowBandHz (telephone audio has next to nothing above 4 kHz): a
// high-pass FIR (windowed sinc, Blackman: -74 dB below about kNarrowBandHz - 350 Hz) over the whole recording.
constexpr double kNarrowBandHz = 4600;
// Measured: GRID (43 recordings of its six speakers), ja-speech's 18 and the bundled example 1.6e-4 and more; GRID and
// ja-speech resampled to 8 kHz and back 1.1e-8 and less.
constexpr double kNarrowBandShare = 1e-6;

double share_above(const std::vector<float>& samples, double hz) {
  constexpr int kTaps = 127, kMiddle = kTaps / 2;
  const double pi = std::acos(-1.0), cutoff = hz / kAlignSampleRate;
  std::vector<double> taps(kTaps);
  for (int n = 0; n < kTaps; ++n) {
    const double m = n - kMiddle;
    const double low_pass = m == 0 ? 2 * cutoff : std::sin(2 * pi * cutoff * m) / (pi * m);
    const double window = 0.42 - 0.5 * std::cos(2 * pi * n / (kTaps - 1)) + 0.08 * std::cos(4 * pi * n / (kTaps - 1));
    taps[size_t(n)] = (n == kMiddle ? 1.0 : 0.0) - low_pass * window;
  }
  // Every 4th output sample: as good an estimate of the share, at a quarter of the cost.
  double above = 0, total = 0;
  for (size_t i = kTaps; i < samples.size(); i += 4) {
    double y = 0;
    for (int n = 0; n < kTaps; ++n) y += taps[size_t(n)] * samples[i - size_t(n)];
    above += y * y;
    total += double(samples[i - kMiddle]) * samples[i - kMiddle];
  }
  return total > 0 ? above / total : 0;
}

}  // namespace

Timeline recognise_phones(const Audio& input, const AlignerOptions& options, const Progress& progress) {
  if (input.samples.empty() || input.sample_rate <= 0) throw Error("the audio is empty: there is nothing to recognise");
  std::optional<Audio> resampled;  // the input itself at 16 kHz: no copy
  if (input.sample_rate != kAlignSampleRate) resampled = to_mono_resampled(input.samples, 1, input.sample_rate);
  const Audio& audio = resampled ? *resampled : input;
  StreamingRecogniser recogniser(options);
  // One second at a time, committing as it goes, as a live stream would: long recognition utterances restart at
  // pauses, which keeps the hypothesis's traceback (and so the time per second of audio) bounded. Phones are fixed
  // a second behind the audio, with that much right context (on GRID's held-out sentences vowels agree with the
  // forced alignment on 81.8 % of frames so, 80.8 % fixed at the edge; more lag changes nothing).
  constexpr size_t kPiece = kAlignSampleRate;
  constexpr double kDecisionLagSeconds = 1.0;
  for (size_t start = 0; start < audio.samples.size(); start += kPiece) {
    const size_t end = std::min(audio.samples.size(), start + kPiece);
    recogniser.push(to_pcm16(std::span(audio.samples).subspan(start, end - start)));
    recogniser.commit(recogniser.scored_until() - kDecisionLagSeconds);
    if (progress) progress(double(end) / double(audio.samples.size()) * 0.99);
  }
  recogniser.finish();
  Timeline timeline;
  timeline.recognised = true;
  timeline.language = Language::English;
  const double duration = audio.duration();
  // The last frame's analysis window reaches past the end of the audio: the timeline ends where the audio does.
  for (PhoneSegment& s : recogniser.phones(0).segments)
    if (s.start < duration) timeline.segments.push_back({s.start, std::min(s.end, duration), s.phone, ""});
  if (timeline.segments.empty()) timeline.segments.push_back({0, duration, kPause, ""});
  timeline.segments.front().start = 0;
  if (timeline.segments.back().end < duration) {
    if (timeline.segments.back().phone == kPause)
      timeline.segments.back().end = duration;
    else
      timeline.segments.push_back({timeline.segments.back().end, duration, kPause, ""});
  }
  if (progress) progress(1.0);
  return timeline;
}

bool narrow_band(const Audio& audio) {
  if (audio.sample_rate != kAlignSampleRate) return narrow_band(to_mono_resampled(audio.samples, 1, audio.sample_rate));
  return share_above(audio.samples, kNarrowBandHz) < kNarrowBandShare;
}

}  // namespace vocalip
