// Soak benchmark of live lip sync (issue 15): an hour of real speech (the GRID s1 recordings of
// ../shared/data/grid, repeated in order until the hour is full) streamed through the `vocalip stream` program in
// 100 ms pieces, with the transcript and without. The pieces go in as fast as the program takes them: each is
// written once the frames the previous one made final are out, so a piece's latency is the time from writing it
// to the last frame it makes final (what a live caller waits beyond the look-ahead; the first piece's apart, as it
// includes the program's start-up). Reports the memory of the
// process (resident set) after the first minute and at the end, its peak, the worst and the 99.9th percentile piece
// latency, and whether any frame is missing or out of order (every frame k at k / fps, none skipped, the last
// one as the offline count says).
//
// A piece's latency on the wall clock counts whatever else the machine runs; its CPU time (the program's main
// thread, from /proc/PID/schedstat, over the same span) is what one core spends on it. Given several programs
// (e.g. this build and an earlier one), they run side by side in lockstep: each piece goes to every one in turn,
// so that all see the same load on the machine; the table has one row each, and the load average before and after.
//
//   stream_soak VOCALIP [VOCALIP ...] [--grid DIR] [--minutes M] [--only text|no-text]
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "audio/audio.h"
#include "core/error.h"
#include "training/grid_corpus.h"

extern char** environ;

namespace {

using namespace vocalip;
using Clock = std::chrono::steady_clock;

constexpr double kPieceSeconds = 0.1;
constexpr double kLookahead = 0.15;  // vocalip stream's default
constexpr double kFps = 30;          // vocalip stream's default
constexpr double kHangSeconds = 30;  // a piece that makes no frame final for this long is reported as a hang

// Resident and peak resident memory of a process, MB, from /proc.
std::pair<double, double> memory_of(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  double rss = 0, peak = 0;
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) rss = std::stod(line.substr(6)) / 1024;
    if (line.rfind("VmHWM:", 0) == 0) peak = std::stod(line.substr(6)) / 1024;
  }
  return {rss, peak};
}

struct Child {
  pid_t pid = -1;
  int in = -1, out = -1;
};

Child spawn(const std::vector<std::string>& args) {
  int to_child[2], from_child[2];
  // Close-on-exec: a program started later must not hold the pipes of one started before (its end of input would never come).
  if (pipe2(to_child, O_CLOEXEC) != 0 || pipe2(from_child, O_CLOEXEC) != 0) throw Error("cannot create pipes");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, to_child[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, from_child[1], STDOUT_FILENO);
  for (int fd : {to_child[0], to_child[1], from_child[0], from_child[1]}) posix_spawn_file_actions_addclose(&actions, fd);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  Child child;
  if (posix_spawn(&child.pid, argv[0], &actions, nullptr, argv.data(), environ) != 0) throw Error("cannot start " + args[0]);
  posix_spawn_file_actions_destroy(&actions);
  close(to_child[0]), close(from_child[1]);
  child.in = to_child[1], child.out = from_child[0];
  return child;
}

struct Result {
  double audio_seconds = 0, wall_seconds = 0;
  double rss_after_minute = 0, rss_end = 0, peak = 0;
  double first_piece = 0;         // s: the first piece that makes a frame final, with the program's start-up
  std::vector<double> latencies;  // s, one per later piece
  std::vector<double> cpu;        // s of CPU time, one per later piece
  size_t frames = 0, expected_frames = 0, out_of_order = 0;
  bool hang = false;
  int exit_code = -1;
};

// Reads the program's CSV lines as they come; counts frames and checks their order.
class FrameReader {
 public:
  explicit FrameReader(int fd) : fd_(fd) {}
  // Reads until `frames` lines are in (or the stream ends, or the timeout passes). False on timeout.
  bool wait_for(size_t frames, double timeout_seconds, Result& result) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_seconds);
    while (result.frames < frames) {
      const int left = static_cast<int>(std::chrono::duration<double, std::milli>(deadline - Clock::now()).count());
      if (left <= 0) return false;
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, left) <= 0) continue;
      char buffer[65536];
      const ssize_t n = read(fd_, buffer, sizeof buffer);
      if (n <= 0) return result.frames >= frames;
      for (ssize_t i = 0; i < n; ++i) {
        if (buffer[i] != '\n') {
          line_ += buffer[i];
          continue;
        }
        if (header_) {
          header_ = false;
        } else {
          const double t = std::stod(line_);
          if (std::abs(t - static_cast<double>(result.frames) / kFps) > 1e-3) ++result.out_of_order;
          ++result.frames;
        }
        line_.clear();
      }
    }
    return true;
  }
  void drain(Result& result) {
    while (wait_for(static_cast<size_t>(-1), kHangSeconds, result)) {
    }
  }

 private:
  int fd_;
  std::string line_;
  bool header_ = true;
};

// CPU time the process's main thread has run, s (the first field of /proc/PID/schedstat, in ns).
double cpu_seconds_of(pid_t pid) {
  std::ifstream schedstat("/proc/" + std::to_string(pid) + "/schedstat");
  double ns = 0;
  schedstat >> ns;
  return ns * 1e-9;
}

std::string load_average() {
  std::ifstream loadavg("/proc/loadavg");
  double one = 0, five = 0, fifteen = 0;
  loadavg >> one >> five >> fifteen;
  char text[64];
  std::snprintf(text, sizeof text, "%.2f, %.2f, %.2f", one, five, fifteen);
  return text;
}

// One program being soaked.
struct Run {
  Child child;
  FrameReader reader;
  Result result;
  bool done = false;  // hung or stopped reading
};

// Streams pcm through each program in lockstep, piece by piece.
std::vector<Result> soak(const std::vector<std::string>& programs, const std::vector<std::int16_t>& pcm,
                         const std::filesystem::path& text) {
  signal(SIGPIPE, SIG_IGN);
  std::vector<std::unique_ptr<Run>> runs;
  for (const std::string& vocalip : programs) {
    std::vector<std::string> args = {vocalip, "stream", "--format", "csv"};
    if (!text.empty()) args.insert(args.end(), {"--text-file", text.string()});
    const Child child = spawn(args);
    runs.push_back(std::make_unique<Run>(Run{child, FrameReader(child.out), {}}));
    runs.back()->result.audio_seconds = static_cast<double>(pcm.size()) / kAlignSampleRate;
  }
  const size_t piece = static_cast<size_t>(kPieceSeconds * kAlignSampleRate);
  const auto start = Clock::now();
  for (size_t offset = 0; offset < pcm.size(); offset += piece) {
    const size_t count = std::min(piece, pcm.size() - offset);
    // The frames final once the audio to `received` is in: k / fps + lookahead <= received.
    const double received = static_cast<double>(offset + count) / kAlignSampleRate;
    const double last_final = std::floor((received - kLookahead) * kFps + 1e-6);
    for (auto& run : runs) {
      if (run->done) continue;
      Result& result = run->result;
      const double cpu_before = cpu_seconds_of(run->child.pid);
      const auto written = Clock::now();
      const char* bytes = reinterpret_cast<const char*>(pcm.data() + offset);
      for (size_t done = 0; done < count * 2;) {
        const ssize_t n = write(run->child.in, bytes + done, count * 2 - done);
        if (n <= 0) throw Error("vocalip stream stopped reading its input");
        done += static_cast<size_t>(n);
      }
      if (last_final < 1) continue;  // no frame final yet
      if (!run->reader.wait_for(static_cast<size_t>(last_final), kHangSeconds, result)) {
        result.hang = run->done = true;
        continue;
      }
      const double latency = std::chrono::duration<double>(Clock::now() - written).count();
      const double cpu = cpu_seconds_of(run->child.pid) - cpu_before;
      if (result.first_piece == 0) {
        result.first_piece = latency;
      } else {
        result.latencies.push_back(latency);
        result.cpu.push_back(cpu);
      }
      if (result.rss_after_minute == 0 && received >= 60) result.rss_after_minute = memory_of(run->child.pid).first;
    }
  }
  std::vector<Result> results;
  for (auto& run : runs) {
    Result& result = run->result;
    std::tie(result.rss_end, result.peak) = memory_of(run->child.pid);
    close(run->child.in);
    run->reader.drain(result);
    result.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
    int status = 0;
    waitpid(run->child.pid, &status, 0);
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    close(run->child.out);
    result.expected_frames = static_cast<size_t>(std::floor(result.audio_seconds * kFps + 1e-9)) + 1;
    results.push_back(std::move(result));
  }
  return results;
}

// Milliseconds at quantile q of sorted values (q = 1: the largest).
double quantile_ms(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  return sorted[std::min(sorted.size() - 1, static_cast<size_t>(q * static_cast<double>(sorted.size())))] * 1000;
}

void report(const std::string& name, Result r) {
  std::sort(r.latencies.begin(), r.latencies.end());
  std::sort(r.cpu.begin(), r.cpu.end());
  double cpu_total = 0;
  for (double c : r.cpu) cpu_total += c;
  const double cpu_mean = r.cpu.empty() ? 0 : cpu_total / static_cast<double>(r.cpu.size()) * 1000;
  std::printf(
      "| %s | %.1f | %.1f | %.1f | %+.1f | %.1f | %.0f | %.1f / %.1f | %.1f / %.1f / %.1f / %.1f | %zu of %zu%s | %zu | %s |\n",
      name.c_str(), r.audio_seconds / 60, r.rss_after_minute, r.rss_end, r.rss_end - r.rss_after_minute, r.peak,
      r.first_piece * 1000, quantile_ms(r.latencies, 0.999), quantile_ms(r.latencies, 1), cpu_mean, quantile_ms(r.cpu, 0.99),
      quantile_ms(r.cpu, 0.999), quantile_ms(r.cpu, 1), r.frames, r.expected_frames,
      r.frames == r.expected_frames ? "" : " (MISSING)", r.out_of_order,
      r.hang             ? "hung"
      : r.exit_code == 0 ? "0"
                         : std::to_string(r.exit_code).c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const char* usage = "usage: stream_soak VOCALIP [VOCALIP ...] [--grid DIR] [--minutes M] [--only text|no-text]\n";
  std::vector<std::string> programs;
  std::string only;
  std::filesystem::path grid = std::filesystem::path(VOCALIP_SHARED_DATA_DEFAULT) / "grid";
  double minutes = 60;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--grid" && i + 1 < argc)
      grid = argv[++i];
    else if (arg == "--minutes" && i + 1 < argc)
      minutes = std::stod(argv[++i]);
    else if (arg == "--only" && i + 1 < argc)
      only = argv[++i];
    else if (arg.rfind("--", 0) == 0) {
      std::cerr << "stream_soak: unknown argument '" << arg << "'\n" << usage;
      return 2;
    } else {
      programs.push_back(arg);
    }
  }
  if (programs.empty()) {
    std::cerr << usage;
    return 2;
  }
  try {
    // An hour of real speech: the s1 recordings in order, repeated; the transcript their words in the same order.
    std::vector<std::int16_t> pcm;
    std::string words;
    const auto ids = grid_speaker_utterances(grid, kGridMainSpeaker);
    for (size_t i = 0; static_cast<double>(pcm.size()) < minutes * 60 * kAlignSampleRate; i = (i + 1) % ids.size()) {
      const Audio audio = load_audio(grid / ids[i].speaker / "audio" / (ids[i].id + ".flac"));
      const std::vector<std::int16_t> piece = to_pcm16(audio.samples);
      pcm.insert(pcm.end(), piece.begin(), piece.end());
      words += ids[i].transcript + "\n";
    }
    const std::filesystem::path text =
        std::filesystem::temp_directory_path() / ("stream_soak_" + std::to_string(getpid()) + ".txt");
    std::ofstream(text) << words;
    std::printf(
        "vocalip stream, %.0f minutes of GRID s1 speech in 100 ms pieces, look-ahead %.2f s, %.0f fps; load average %s (1, 5, 15 "
        "min) at the start\n\n",
        minutes, kLookahead, kFps, load_average().c_str());
    std::printf(
        "| run | minutes | RSS after 1 min, MB | RSS at the end, MB | growth, MB | peak, MB | first piece (start-up), ms "
        "| later pieces' latency 99.9 %% / worst, ms | CPU a piece: mean / 99 %% / 99.9 %% / worst, ms | frames out | out of "
        "order | exit |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    const auto rows = [&](const char* what, const std::filesystem::path& transcript) {
      const std::vector<Result> results = soak(programs, pcm, transcript);
      for (size_t p = 0; p < programs.size(); ++p)
        report(programs.size() == 1 ? std::string(what) : std::string(what) + ", " + programs[p], results[p]);
    };
    if (only.empty() || only == "text") rows("with the transcript", text);
    if (only.empty() || only == "no-text") rows("without (voice only)", {});
    std::printf("\nload average %s at the end\n", load_average().c_str());
    std::filesystem::remove(text);
  } catch (const Error& e) {
    std::cerr << "stream_soak: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
