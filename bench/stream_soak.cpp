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
//   stream_soak VOCALIP [--grid DIR] [--minutes M] [--only text|no-text]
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
  if (pipe(to_child) != 0 || pipe(from_child) != 0) throw Error("cannot create pipes");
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

Result soak(const std::string& vocalip, const std::vector<std::int16_t>& pcm, const std::filesystem::path& text) {
  std::vector<std::string> args = {vocalip, "stream", "--format", "csv"};
  if (!text.empty()) args.insert(args.end(), {"--text-file", text.string()});
  signal(SIGPIPE, SIG_IGN);
  Child child = spawn(args);
  FrameReader reader(child.out);
  Result result;
  result.audio_seconds = static_cast<double>(pcm.size()) / kAlignSampleRate;
  const size_t piece = static_cast<size_t>(kPieceSeconds * kAlignSampleRate);
  const auto start = Clock::now();
  for (size_t offset = 0; offset < pcm.size(); offset += piece) {
    const size_t count = std::min(piece, pcm.size() - offset);
    const auto written = Clock::now();
    const char* bytes = reinterpret_cast<const char*>(pcm.data() + offset);
    for (size_t done = 0; done < count * 2;) {
      const ssize_t n = write(child.in, bytes + done, count * 2 - done);
      if (n <= 0) throw Error("vocalip stream stopped reading its input");
      done += static_cast<size_t>(n);
    }
    // The frames final once the audio to `received` is in: k / fps + lookahead <= received.
    const double received = static_cast<double>(offset + count) / kAlignSampleRate;
    const double last_final = std::floor((received - kLookahead) * kFps + 1e-6);
    if (last_final < 1) continue;  // no frame final yet
    if (!reader.wait_for(static_cast<size_t>(last_final), kHangSeconds, result)) {
      result.hang = true;
      break;
    }
    const double latency = std::chrono::duration<double>(Clock::now() - written).count();
    if (result.first_piece == 0) result.first_piece = latency;
    else result.latencies.push_back(latency);
    if (result.rss_after_minute == 0 && received >= 60) result.rss_after_minute = memory_of(child.pid).first;
  }
  std::tie(result.rss_end, result.peak) = memory_of(child.pid);
  close(child.in);
  reader.drain(result);
  result.wall_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  int status = 0;
  waitpid(child.pid, &status, 0);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  close(child.out);
  result.expected_frames = static_cast<size_t>(std::floor(result.audio_seconds * kFps + 1e-9)) + 1;
  return result;
}

void report(const char* name, Result r) {
  std::sort(r.latencies.begin(), r.latencies.end());
  const double worst = r.latencies.empty() ? 0 : r.latencies.back() * 1000;
  const double p999 = r.latencies.empty() ? 0 : r.latencies[r.latencies.size() * 999 / 1000] * 1000;
  std::printf("| %s | %.1f | %.1f | %.1f | %+.1f | %.1f | %.0f | %.1f / %.1f | %zu of %zu%s | %zu | %s |\n", name,
              r.audio_seconds / 60, r.rss_after_minute, r.rss_end, r.rss_end - r.rss_after_minute, r.peak, r.first_piece * 1000, p999,
              worst, r.frames, r.expected_frames,
              r.frames == r.expected_frames ? "" : " (MISSING)", r.out_of_order,
              r.hang ? "hung" : r.exit_code == 0 ? "0" : std::to_string(r.exit_code).c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: stream_soak VOCALIP [--grid DIR] [--minutes M] [--only text|no-text]\n";
    return 2;
  }
  std::string vocalip = argv[1], only;
  std::filesystem::path grid = std::filesystem::path(VOCALIP_SHARED_DATA_DEFAULT) / "grid";
  double minutes = 60;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--grid" && i + 1 < argc) grid = argv[++i];
    else if (arg == "--minutes" && i + 1 < argc) minutes = std::stod(argv[++i]);
    else if (arg == "--only" && i + 1 < argc) only = argv[++i];
    else {
      std::cerr << "stream_soak: unknown argument '" << arg << "'\n";
      return 2;
    }
  }
  try {
    // An hour of real speech: the s1 recordings in order, repeated; the transcript their words in the same order.
    std::vector<std::int16_t> pcm;
    std::string words;
    const auto ids = grid_speaker_utterances(grid, kGridMainSpeaker);
    for (size_t i = 0; static_cast<double>(pcm.size()) < minutes * 60 * kAlignSampleRate; i = (i + 1) % ids.size()) {
      const Audio audio = load_audio(grid / ids[i].speaker / "audio" / (ids[i].id + ".flac"));
      for (float s : audio.samples) pcm.push_back(static_cast<std::int16_t>(std::lround(std::clamp(s, -1.0f, 1.0f) * 32767)));
      words += ids[i].transcript + "\n";
    }
    const std::filesystem::path text = std::filesystem::temp_directory_path() / ("stream_soak_" + std::to_string(getpid()) + ".txt");
    std::ofstream(text) << words;
    std::printf("vocalip stream, %.0f minutes of GRID s1 speech in 100 ms pieces, look-ahead %.2f s, %.0f fps\n\n", minutes,
                kLookahead, kFps);
    std::printf("| run | minutes | RSS after 1 min, MB | RSS at the end, MB | growth, MB | peak, MB | first piece (start-up), ms "
                "| later pieces' latency 99.9 %% / worst, ms | frames out | out of order | exit |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|\n");
    if (only.empty() || only == "text") report("with the transcript", soak(vocalip, pcm, text));
    if (only.empty() || only == "no-text") report("without (phone recognition)", soak(vocalip, pcm, {}));
    std::filesystem::remove(text);
  } catch (const Error& e) {
    std::cerr << "stream_soak: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
