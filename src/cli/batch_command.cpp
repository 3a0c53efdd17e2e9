// vocalip batch MANIFEST [--jobs N] [--progress json] [--fps 30] [--model FILE] [--force] [--output-dir DIR]
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "batch/batch_runner.h"
#include "cli/commands.h"
#include "core/error.h"
#include "synth/synthesize.h"

namespace vocalip::cli {
namespace {

struct BatchOptions {
  std::string manifest;
  int jobs = 0;  // 0: all cores
  std::string progress;
  double fps = 30;
  std::string model;
  bool force = false;
  std::string output_dir;
};

// --progress json: one object a line on stderr, for tools that drive the batch.
void emit(const nlohmann::ordered_json& event) { std::cerr << event.dump() << "\n" << std::flush; }

nlohmann::ordered_json line_event(const LineOutcome& outcome) {
  using Status = LineOutcome::Status;
  const char* name = outcome.status == Status::Failed ? "failed" : outcome.status == Status::Done ? "done" : "skipped";
  nlohmann::ordered_json event = {{"event", name}, {"line", outcome.line_number}, {"audio", outcome.audio}};
  if (outcome.status == Status::Failed) {
    event["error"] = outcome.error;
    return event;
  }
  event["output"] = outcome.output;
  if (outcome.status == Status::Done) {
    event["seconds"] = std::round(outcome.seconds * 1000) / 1000;  // wall time to the millisecond, not 0.41223567
    if (!outcome.warning.empty()) event["warning"] = outcome.warning;
  }
  return event;
}

int run_batch_command(const BatchOptions& options) {
  if (!(options.fps >= kMinFps && options.fps <= kMaxFps))
    throw Error("--fps " + std::to_string(options.fps) + " is out of range; give " + std::to_string(int(kMinFps)) + " to " +
                std::to_string(int(kMaxFps)));
  if (!options.output_dir.empty() && !std::filesystem::is_directory(options.manifest))
    throw Error("--output-dir is for a folder of audio files; a manifest names each output itself");
  const ChosenModel chosen_model(options.model);
  const UnitModel& model = chosen_model.get();

  Manifest manifest = read_manifest(options.manifest, options.output_dir);
  if (!options.output_dir.empty()) std::filesystem::create_directories(options.output_dir);
  BatchResources resources(model, options.fps);
  BatchRunOptions run_options;
  run_options.jobs = options.jobs > 0 ? options.jobs : int(std::max(1u, std::thread::hardware_concurrency()));
  run_options.force = options.force;

  const bool json = options.progress == "json";
  if (json) emit({{"event", "start"}, {"lines", manifest.size()}});
  ProgressLine progress_line("batch", !json);
  size_t finished = 0;
  BatchSummary summary = run_batch(manifest, resources, run_options, [&](const LineOutcome& outcome) {
    ++finished;
    if (json)
      emit(line_event(outcome));
    else
      progress_line(double(finished) / double(manifest.size()));
  });
  if (json)
    emit({{"event", "finished"}, {"succeeded", summary.succeeded}, {"failed", summary.failed}, {"skipped", summary.skipped}});

  std::cerr << "vocalip: batch of " << manifest.size() << " lines: " << summary.succeeded - summary.skipped << " done, "
            << summary.skipped << " unchanged (skipped), " << summary.failed << " failed\n";
  for (const LineOutcome& failure : summary.failures)
    std::cerr << "vocalip: line " << failure.line_number << (failure.audio.empty() ? "" : " (" + failure.audio + ")") << ": "
              << failure.error << "\n";
  return summary.failed == 0 ? 0 : 1;
}

}  // namespace

Run add_batch_command(CLI::App& app) {
  auto options = std::make_shared<BatchOptions>();
  CLI::App* command =
      app.add_subcommand("batch", "Animate every line of a manifest (CSV or JSON lines) or a folder of audio + .txt");
  command
      ->add_option("manifest", options->manifest,
                   "CSV (header: audio,text,text_file,lang,output,format), JSON lines with those keys, or a folder")
      ->required();
  command->add_option("-j,--jobs", options->jobs, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  command->add_option("--progress", options->progress, "json: one JSON event a line on stderr")->check(CLI::IsMember({"json"}));
  command->add_option("--fps", options->fps, "Output frame rate (1 to 240)")->capture_default_str();
  command->add_option("--model", options->model, "Unit model file (default: the built-in model trained on GRID)");
  command->add_flag("--force", options->force, "Run every line, even those whose inputs did not change");
  command->add_option("--output-dir", options->output_dir, "Folder form: where the .json outputs go (default: the folder)");
  return [command, options] { return command->parsed() ? run_batch_command(*options) : -1; };
}

}  // namespace vocalip::cli
