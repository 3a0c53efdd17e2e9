#include "voice_only_methods.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "align/phone_recognition.h"
#include "audio/audio.h"
#include "core/error.h"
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

std::map<std::string, LipRegressionSums> lip_regression_sums(
    const std::filesystem::path& grid, const std::vector<TrainingUtterance>& training, const std::vector<SpeakerModel>& speakers,
    const std::function<FramePosteriors(const Audio&)>& score,
    const std::function<LipRegression(const std::vector<std::string>&)>& layout) {
  std::map<std::string, LipRegressionSums> sums;
  for (const TrainingUtterance& u : training) {
    if (u.timeline.low_confidence) continue;
    const FramePosteriors p = score(load_audio(grid / u.speaker / "audio" / (u.id + ".flac")));
    auto speaker = std::find_if(speakers.begin(), speakers.end(), [&](const SpeakerModel& s) { return s.name == u.speaker; });
    if (speaker == speakers.end()) throw Error("internal: no normalisation for speaker " + u.speaker);
    sums.try_emplace(u.speaker, layout(p.classes)).first->second.add(u, *speaker, p);
  }
  return sums;
}

LipRegression lip_regression_without(const std::map<std::string, LipRegressionSums>& sums, const std::string& left_out,
                                     double ridge) {
  std::optional<LipRegressionSums> total;
  for (const auto& [speaker, s] : sums)
    if (speaker != left_out) total ? void(*total += s) : void(total.emplace(s));
  if (!total) throw Error("no speaker left to learn the lip regression from");
  return total->solve(ridge);
}

Estimate from_live_stream(const std::filesystem::path& audio_file, const UnitModel& model, const SynthesisOptions& options,
                          double lookahead, StreamOptions stream_options, const Transcript* transcript) {
  const Audio audio = load_audio(audio_file);
  std::vector<std::int16_t> pcm = to_pcm16(audio.samples);
  stream_options.lookahead = lookahead;
  stream_options.synthesis = options;
  StreamingLipSync sync =
      transcript ? StreamingLipSync(model, *transcript, stream_options) : StreamingLipSync(model, stream_options);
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
