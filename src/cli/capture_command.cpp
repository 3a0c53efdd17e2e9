// vocalip capture VIDEO (--text "..." | --text-file F | --labels FILE) [--speaker NAME] -o TRACK.json
// Lips from every frame of a talking-face video, and the phones of its audio aligned with the text: one
// labelled lip track that `vocalip train` learns from.
#include <algorithm>
#include <iostream>
#include <memory>

#include "capture/labelled_track.h"
#include "capture/video_capture.h"
#include "cli/commands.h"
#include "core/error.h"

namespace vocalip::cli {
namespace {

struct CaptureCommandOptions {
  UtteranceInput input;
  std::string speaker;
  std::string output;
};

int run_capture(const CaptureCommandOptions& options) {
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
    ProgressLine line("tracking the face", !options.input.quiet,
                      options.input.json_progress ? ProgressLine::Style::Json : ProgressLine::Style::Terminal);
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
  track.timeline = read_utterance(speech, options.input.labels.empty() ? std::optional(extract_audio(video)) : std::nullopt).timeline;
  write_labelled_track(track, options.output);
  return 0;
}

}  // namespace

Run add_capture_command(CLI::App& app) {
  auto options = std::make_shared<CaptureCommandOptions>();
  CLI::App* command = app.add_subcommand("capture", "Measure the lips in a talking-face video and align its speech: a labelled lip track for training");
  add_utterance_options(*command, options->input, true);
  command->get_option("audio")->description("Video file (any format ffmpeg reads) of one face speaking")->required();
  command->add_option("--speaker", options->speaker, "Speaker name recorded in the track (training normalises per speaker)");
  command->add_option("-o,--output", options->output, "Labelled lip track (.json)")->required();
  return [command, options] { return command->parsed() ? run_capture(*options) : -1; };
}

}  // namespace vocalip::cli
