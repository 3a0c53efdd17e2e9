#include "voice_only_methods.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "align/phone_recognition.h"
#include "audio/audio.h"
#include "labels/labels.h"
#include "stream/streaming_lip_sync.h"
#include "synth/blend_weights.h"
#include "training/phone_confusion_counts.h"

namespace vocalip::bench {

Timeline recognised_timeline(const std::filesystem::path& audio_file, const std::filesystem::path& cache_file) {
  if (!cache_file.empty() && std::filesystem::exists(cache_file)) {
    Timeline timeline = read_labels(cache_file);
    timeline.recognised = true;
    return timeline;
  }
  Timeline timeline = recognise_phones(load_audio(audio_file));
  if (!cache_file.empty()) write_labels(timeline, cache_file);
  return timeline;
}

PhoneConfusion confusion_without(const std::vector<TrainingUtterance>& training, const std::vector<Timeline>& recognised,
                                 const std::string& left_out) {
  PhoneConfusionCounts counts;
  for (size_t i = 0; i < training.size(); ++i)
    if (training[i].speaker != left_out && !training[i].timeline.low_confidence)
      count_phone_confusion(recognised[i], training[i].timeline, counts);
  return phone_confusion_from_counts(counts);
}

Estimate from_live_stream(const std::filesystem::path& audio_file, const UnitModel& model, const SynthesisOptions& options,
                          double lookahead) {
  const Audio audio = load_audio(audio_file);
  std::vector<std::int16_t> pcm(audio.samples.size());
  std::transform(audio.samples.begin(), audio.samples.end(), pcm.begin(),
                 [](float s) { return std::int16_t(std::lround(std::clamp(s, -1.0f, 1.0f) * 32767)); });
  StreamOptions stream_options;
  stream_options.lookahead = lookahead;
  stream_options.synthesis = options;
  StreamingLipSync sync(model, stream_options);
  std::vector<StreamFrame> frames;
  constexpr size_t kPiece = kAlignSampleRate / 10;  // 100 ms, as a live source delivers
  for (size_t i = 0; i < pcm.size(); i += kPiece) {
    auto out = sync.push(std::span(pcm).subspan(i, std::min(kPiece, pcm.size() - i)));
    frames.insert(frames.end(), out.begin(), out.end());
  }
  auto last = sync.finish();
  frames.insert(frames.end(), last.begin(), last.end());

  auto trajectory = std::make_shared<LipTrajectory>(LipTrajectory{0, options.fps, {}});
  WeightTrack weights{options.fps, sync.targets(), std::vector<std::vector<double>>(sync.targets().size())};
  for (const StreamFrame& frame : frames) {
    trajectory->samples.push_back(frame.lip);
    for (size_t n = 0; n < frame.weights.size(); ++n) weights.weights[n].push_back(frame.weights[n]);
  }
  auto shown = std::make_shared<LipTrajectory>(reproduce_lips(weights, vowel_blend_targets(model)));
  return {[trajectory](double t) { return trajectory->at(t); }, [shown](double t) { return shown->at(t); }};
}

}  // namespace vocalip::bench
