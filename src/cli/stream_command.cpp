// vocalip stream [--text "..." | --text-file F] [--lang] [--lookahead 0.15] [--fps 30] [--model FILE]
//                [--format jsonl|csv] [--vmc HOST:PORT [--vmc-names vrm0|vrm1|A,I,U,E,O]]
// Raw 16 kHz mono s16le PCM on stdin, in whatever pieces it arrives; one line per final frame on stdout, flushed
// at once, e.g. `ffmpeg -i line.wav -f s16le -ar 16000 -ac 1 - | vocalip stream --text-file line.txt`. Without a
// transcript, phones are recognised (less accurate). With --vmc, each frame also goes to a VTuber app as VMC
// protocol messages (OSC over UDP) as soon as it is out.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "audio/audio.h"
#include "cli/commands.h"
#include "core/error.h"
#include "stream/stream_warnings.h"
#include "stream/streaming_lip_sync.h"
#include "stream/vmc_sender.h"

namespace vocalip::cli {
namespace {

struct StreamCommandOptions {
  UtteranceInput input;
  double lookahead = 0.15;
  double fps = 30;
  std::string model;
  std::string format = "jsonl";
  std::string vmc;
  std::string vmc_names = "vrm0";
};

void write_frames(const std::vector<StreamFrame>& frames, const std::vector<std::string>& targets, bool csv, VmcSender* vmc) {
  for (const StreamFrame& f : frames) {
    if (vmc) vmc->send(f);
    if (csv) {
      std::printf("%.4f", f.time);
      for (double w : f.weights) std::printf(",%.4f", w);
      std::printf(",%.4f,%.4f\n", f.lip.width, f.lip.height);
    } else {
      std::printf("{\"t\":%.4f", f.time);
      for (size_t n = 0; n < targets.size(); ++n) std::printf(",\"%s\":%.4f", targets[n].c_str(), f.weights[n]);
      std::printf(",\"width\":%.4f,\"height\":%.4f}\n", f.lip.width, f.lip.height);
    }
  }
  if (!frames.empty() && std::fflush(stdout) != 0) throw Error("cannot write to stdout: " + std::string(std::strerror(errno)));
}

int run_stream(const StreamCommandOptions& options) {
  if (isatty(STDIN_FILENO))
    throw Error(
        "stream reads raw 16 kHz mono 16-bit PCM on stdin; pipe it in, e.g. ffmpeg -i line.wav -f s16le -ar 16000 -ac 1 - | "
        "vocalip stream ...");
  if (options.vmc.empty() && options.vmc_names != "vrm0") throw Error("--vmc-names goes with --vmc HOST:PORT");
  const ChosenModel chosen_model(options.model);
  StreamOptions stream_options;
  stream_options.lookahead = options.lookahead;
  stream_options.synthesis.fps = options.fps;
  // Without a transcript, the phones come from recognition.
  const bool with_text = !options.input.text.empty() || !options.input.text_file.empty();
  stream_options.recognised_language = recognition_language(options.input.lang);
  StreamingLipSync sync = with_text ? StreamingLipSync(chosen_model.get(), transcript_of(options.input), stream_options)
                                    : StreamingLipSync(chosen_model.get(), stream_options);
  const bool csv = options.format == "csv";
  const std::vector<std::string>& targets = sync.targets();
  std::optional<VmcSender> vmc;
  if (!options.vmc.empty()) vmc.emplace(parse_vmc_address(options.vmc), vmc_blend_names(options.vmc_names, targets));
  if (csv) {
    std::printf("time");
    for (const std::string& t : targets) std::printf(",%s", t.c_str());
    std::printf(",width,height\n");
    std::fflush(stdout);
  }
  // Without a transcript: the warnings of the stream's first seconds (stream/stream_warnings.h), on stderr, once each.
  std::optional<StreamWarnings> warnings;
  if (!with_text) warnings.emplace(stream_options.aligner);
  auto warn_all = [](const std::vector<std::string>& lines) {
    for (const std::string& line : lines) warn(line, false);
  };
  std::vector<unsigned char> bytes(8192);
  std::vector<std::int16_t> samples;
  bool odd = false;  // a byte of the next sample is waiting for its partner
  unsigned char held = 0;
  for (;;) {
    const ssize_t n = ::read(STDIN_FILENO, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw Error("cannot read stdin: " + std::string(std::strerror(errno)));
    if (n == 0) break;
    samples.clear();
    for (ssize_t i = 0; i < n; ++i) {
      if (odd)
        samples.push_back(std::int16_t(std::uint16_t(held) | std::uint16_t(bytes[size_t(i)]) << 8));
      else
        held = bytes[size_t(i)];
      odd = !odd;
    }
    write_frames(sync.push(samples), targets, csv, vmc ? &*vmc : nullptr);
    if (warnings) warn_all(warnings->push(samples));
  }
  if (odd) throw Error("the input ended in the middle of a sample (an odd number of bytes): stream reads 16-bit PCM, s16le");
  if (sync.received_seconds() == 0)
    throw Error("no audio on stdin; pipe in raw 16 kHz mono s16le PCM, e.g. ffmpeg -i line.wav -f s16le -ar 16000 -ac 1 -");
  if (warnings) warn_all(warnings->finish());
  write_frames(sync.finish(), targets, csv, vmc ? &*vmc : nullptr);
  return 0;
}

}  // namespace

Run add_stream_command(CLI::App& app) {
  auto options = std::make_shared<StreamCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "stream",
      "Live lip sync: raw 16 kHz mono s16le PCM on stdin -> one line of weights per frame on stdout, with a bounded look-ahead");
  auto* text =
      command->add_option("--text", options->input.text, "Transcript (without one, phones are recognised: less accurate)");
  auto* text_file = command->add_option("--text-file", options->input.text_file, "Transcript file (UTF-8)");
  text->excludes(text_file);
  command->add_option("--lang", options->input.lang, kLanguageHelp)->check(CLI::IsMember({"en", "ja", "auto"}));
  command->add_option("--lookahead", options->lookahead, "Seconds of audio after a frame before it is out (0 to 2)")
      ->capture_default_str();
  command->add_option("--fps", options->fps, "Output frame rate (1 to 240)")->capture_default_str();
  command->add_option("--model", options->model, "Unit model file (default: the built-in model trained on GRID)");
  command->add_option("--format", options->format, "Output lines: jsonl (one JSON object a frame) or csv")
      ->check(CLI::IsMember({"jsonl", "csv"}))
      ->capture_default_str();
  command->add_option("--vmc", options->vmc,
                      "Also send each frame to a VTuber app over the VMC protocol (OSC/UDP), e.g. 127.0.0.1:39539");
  command
      ->add_option("--vmc-names", options->vmc_names,
                   "Blend shapes for a i u e o over VMC: vrm0 (A I U E O), vrm1 (aa ih ou ee oh) or NAME,NAME,...")
      ->capture_default_str();
  return [command, options] { return command->parsed() ? run_stream(*options) : -1; };
}

}  // namespace vocalip::cli
