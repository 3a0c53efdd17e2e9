// The capture plugin: what `vocalip capture` runs (src/cli/capture_command.cpp registers its options).
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "capture/video_capture.h"
#include "cli/plugin_commands.h"
#include "core/error.h"
#include "tracks/labelled_track.h"

namespace vocalip::cli {
namespace {

int run_capture(const CaptureOptions& options) {
  if (std::filesystem::path(options.output).extension() != ".json")
    throw Error("the lip track is JSON: name the output TRACK.json");
  if (options.input.labels.empty() && options.input.text.empty() && options.input.text_file.empty())
    throw Error("no transcript: give --text \"...\", --text-file FILE or --labels FILE for what is said in the video");
  std::filesystem::path video = options.input.audio;
  LabelledLipTrack track;
  track.speaker = options.speaker.empty() ? "speaker" : options.speaker;
  track.utterance = video.stem().string();
  track.source = video.filename().string();
  {
    ProgressLine line("tracking the face", options.input, true);
    track.lips = capture_lips(video, {}, [&](const CaptureProgress& progress) {
      if (progress.frames_expected > 0) line(std::min(1.0, double(progress.frames_done) / progress.frames_expected));
    });
  }
  CaptureCounts counts = count_frames(track.lips);
  if (!options.input.quiet && counts.untracked > 0)
    warn("the face was not tracked in " + std::to_string(counts.untracked) + " of " + std::to_string(counts.frames) +
             " frames; those frames carry no lip data",
         options.input.json_progress);
  // The sound track is aligned with the text (or the labels are read) as for an audio file.
  UtteranceInput speech = options.input;
  speech.audio.clear();
  track.timeline =
      read_utterance(speech, options.input.labels.empty() ? std::optional(extract_audio(video)) : std::nullopt).timeline;
  write_labelled_track(track, options.output);
  return 0;
}

}  // namespace
}  // namespace vocalip::cli

extern "C" int vocalip_plugin_run(const void* options) {
  return vocalip::cli::run_capture(*static_cast<const vocalip::cli::CaptureOptions*>(options));
}
