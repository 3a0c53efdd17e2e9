#include "grid_sets.h"

#include <algorithm>
#include <cstdio>

#include "align/aligner.h"
#include "capture/video_capture.h"
#include "labels/labels.h"
#include "training/speaker_normalisation.h"

namespace vocalip::bench {

Measured normalise(const LipTrack& track, const SpeakerModel& speaker) {
  Measured out;
  for (const LipFrame& f : track.frames) {
    out.times.push_back(f.time);
    out.lips.push_back({(f.width / f.face_scale - speaker.neutral_width) / speaker.width_scale,
                        (f.inner_height / f.face_scale - speaker.neutral_height) / speaker.height_scale});
    out.valid.push_back(f.valid);
  }
  return out;
}

SpeakerModel own_normalisation(const std::string& name, const std::vector<TrainingUtterance>& utterances) {
  std::vector<std::vector<ScaledFrame>> frames;
  frames.reserve(utterances.size());
  std::vector<SpeakerTake> takes;
  for (const TrainingUtterance& u : utterances) {
    frames.push_back(scaled_frames(u.lips));
    if (!u.timeline.low_confidence) takes.push_back({&frames.back(), &u.timeline});
  }
  return speaker_normalisation(name, takes);
}

Utterance make_utterance(const std::filesystem::path& grid, TrainingUtterance data, const SpeakerModel& normalisation) {
  Utterance u;
  u.measured = normalise(data.lips, normalisation);
  double first = 1e9, last = -1e9;
  for (const TimedWord& w : read_grid_alignment(grid, {data.speaker, data.id, ""}))
    if (!w.phones.empty()) first = std::min(first, w.start), last = std::max(last, w.end);
  u.speech_begin = first - kSpeechMarginSeconds, u.speech_end = last + kSpeechMarginSeconds;
  u.audio = grid / data.speaker / "audio" / (data.id + ".flac");
  if (!std::filesystem::exists(u.audio)) u.audio = grid / data.speaker / "video" / (data.id + ".mpg");
  u.data = std::move(data);
  return u;
}

TrainingUtterance load_aligned(const std::filesystem::path& grid, const GridUtteranceId& id, const std::filesystem::path& cache) {
  const std::filesystem::path cached = cache.empty() ? cache : cache / (id.speaker + "_" + id.id + ".json");
  if (!cache.empty() && std::filesystem::exists(cached)) {
    TrainingUtterance u = load_grid_utterance(grid, id);  // lips (and word timings, replaced here)
    u.timeline = read_labels(cached);
    return u;
  }
  Aligner aligner;
  TrainingUtterance u = load_grid_utterance(grid, id, &aligner);
  if (!cache.empty()) write_labels(u.timeline, cached);
  return u;
}

std::vector<TrainingUtterance> load_all(const std::filesystem::path& grid, const std::vector<GridUtteranceId>& ids,
                                        const std::filesystem::path& cache, const char* what) {
  std::vector<TrainingUtterance> out;
  for (size_t i = 0; i < ids.size(); ++i) {
    out.push_back(load_aligned(grid, ids[i], cache));
    if ((i + 1) % 100 == 0 || i + 1 == ids.size()) std::fprintf(stderr, "\raligning %s: %zu/%zu", what, i + 1, ids.size());
  }
  std::fprintf(stderr, "\n");
  return out;
}

std::vector<TrainingUtterance> load_captured_speaker(const std::filesystem::path& speaker_dir) {
  std::vector<std::filesystem::path> videos;
  for (const auto& entry : std::filesystem::directory_iterator(speaker_dir / "video"))
    if (entry.path().extension() == ".mpg") videos.push_back(entry.path());
  std::sort(videos.begin(), videos.end());
  std::vector<TrainingUtterance> out;
  for (const std::filesystem::path& video : videos) {
    const std::string id = video.stem().string();
    std::string words;
    for (const TimedWord& w : read_grid_alignment(speaker_dir.parent_path(), {speaker_dir.filename().string(), id, ""}))
      if (!w.phones.empty()) words += (words.empty() ? "" : " ") + w.text;
    TrainingUtterance u;
    u.speaker = speaker_dir.filename().string();
    u.id = id;
    u.lips = capture_lips(video);
    Aligner aligner;
    u.timeline = aligner.align(extract_audio(video),
                               grid_transcript(words));  // on the clock of the capture
    std::fprintf(stderr, "\rcapturing and aligning %s: %zu/%zu", u.speaker.c_str(), out.size() + 1, videos.size());
    out.push_back(std::move(u));
  }
  std::fprintf(stderr, "\n");
  return out;
}

}  // namespace vocalip::bench
