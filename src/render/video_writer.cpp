#include "render/video_writer.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"

extern char** environ;

namespace vocalip {
namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", value);
  return text;
}

// A file made with mkstemp, removed when it goes away unless released.
class TemporaryFile {
 public:
  explicit TemporaryFile(std::string pattern) : path_(std::move(pattern)) {
    std::vector<char> name(path_.begin(), path_.end());
    name.push_back('\0');
    fd_ = mkostemp(name.data(), O_CLOEXEC);  // ffmpeg gets only the descriptors it is given
    path_ = name.data();
  }
  ~TemporaryFile() {
    if (fd_ >= 0) close(fd_);
    if (!released_ && fd_ != -1) unlink(path_.c_str());
  }
  bool ok() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  void release() { released_ = true; }

 private:
  std::string path_;
  int fd_ = -1;
  bool released_ = false;
};

// A broken pipe (ffmpeg gave up) must become an error message, not a silent death by SIGPIPE.
class IgnoreBrokenPipe {
 public:
  IgnoreBrokenPipe() {
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &ignore, &previous_);
  }
  ~IgnoreBrokenPipe() { sigaction(SIGPIPE, &previous_, nullptr); }

 private:
  struct sigaction previous_ {};
};

bool write_all(int fd, const std::uint8_t* data, size_t size) {
  while (size > 0) {
    ssize_t written = write(fd, data, size);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) return false;
    data += written;
    size -= static_cast<size_t>(written);
  }
  return true;
}

// ffmpeg's last non-empty line of stderr: with -loglevel error, the reason it failed.
std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last.empty() ? "no message" : last;
}

std::vector<std::string> ffmpeg_arguments(const VideoSettings& settings, const std::string& output) {
  std::vector<std::string> args = {settings.ffmpeg, "-hide_banner", "-nostats", "-loglevel", "error", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "bgra",
                                   "-s", std::to_string(settings.width) + "x" + std::to_string(settings.height),
                                   "-framerate", number(settings.fps), "-i", "-"};
  const bool with_audio = !settings.audio.empty();
  if (with_audio) args.insert(args.end(), {"-i", settings.audio.string()});
  args.insert(args.end(), {"-map", "0:v"});
  if (with_audio) args.insert(args.end(), {"-map", "1:a", "-c:a", "aac", "-b:a", "160k"});
  // No -shortest: it would cut the video where the (padded) audio ends, and the frame count is the caller's.
  args.insert(args.end(), {"-c:v", "libx264", "-preset", "veryfast", "-crf", "18", "-pix_fmt", "yuv420p",
                           "-movflags", "+faststart", "-f", "mp4", output});
  return args;
}

}  // namespace

void write_video(const std::filesystem::path& output, const VideoSettings& settings, size_t frames, const FrameSource& source) {
  if (settings.width <= 0 || settings.height <= 0 || settings.width % 2 || settings.height % 2)
    throw Error("video size " + std::to_string(settings.width) + "x" + std::to_string(settings.height) +
                " must be positive and even in both directions");
  if (frames == 0) throw Error("nothing to render: the utterance has no duration");
  if (!settings.audio.empty() && !std::filesystem::is_regular_file(settings.audio))
    throw Error("cannot read audio file '" + settings.audio.string() + "'; check the path");

  // The video is encoded beside the output and renamed over it when complete.
  const std::filesystem::path folder = output.has_parent_path() ? output.parent_path() : std::filesystem::path(".");
  TemporaryFile encoding((folder / ("." + output.filename().string() + ".partial-XXXXXX")).string());
  if (!encoding.ok())
    throw Error("cannot write '" + output.string() + "': " + std::strerror(errno) + "; check that the folder exists and is writable");
  TemporaryFile log((std::filesystem::temp_directory_path() / "vocalip-ffmpeg-XXXXXX").string());
  if (!log.ok()) throw Error(std::string("cannot create a temporary file: ") + std::strerror(errno));

  int pipe_fds[2];
  if (pipe2(pipe_fds, O_CLOEXEC) != 0) throw Error(std::string("cannot create a pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, log.fd(), STDERR_FILENO);

  std::vector<std::string> args = ffmpeg_arguments(settings, encoding.path());
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  pid_t child = -1;
  const int spawn_error = posix_spawnp(&child, settings.ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fds[0]);
  if (spawn_error != 0) {
    close(pipe_fds[1]);
    throw Error("cannot run '" + settings.ffmpeg + "': " + std::strerror(spawn_error) +
                "; the preview video needs the ffmpeg program on PATH (Debian: apt-get install ffmpeg)");
  }

  bool delivered = true;
  {
    IgnoreBrokenPipe ignore;
    std::vector<std::uint8_t> frame(static_cast<size_t>(settings.width) * settings.height * 4);
    try {
      for (size_t k = 0; k < frames && delivered; ++k) {
        source(k, frame);
        delivered = write_all(pipe_fds[1], frame.data(), frame.size());
      }
    } catch (...) {
      close(pipe_fds[1]);
      kill(child, SIGTERM);
      waitpid(child, nullptr, 0);
      throw;
    }
    close(pipe_fds[1]);
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (!delivered || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw Error("ffmpeg could not encode '" + output.string() + "': " + last_line(log.path()));
  std::error_code error;
  std::filesystem::rename(encoding.path(), output, error);
  if (error) throw Error("cannot write '" + output.string() + "': " + error.message());
  encoding.release();
}

}  // namespace vocalip
