#include "timing/open_jtalk.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "text/japanese.h"
#include "text/kana.h"

extern char** environ;

namespace vocalip {
namespace {

constexpr const char* kDefaultVoice = "/usr/share/hts-voice/nitech-jp-atr503-m001/nitech_jp_atr503_m001.htsvoice";
// Open JTalk reads one line into a 1024-byte buffer; pieces stay well below it.
constexpr size_t kMaxPieceBytes = 900;

std::filesystem::path find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    std::filesystem::path candidate = std::filesystem::path(dir.empty() ? "." : dir) / name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

struct ResolvedPaths {
  std::filesystem::path program, voice, dictionary;
  std::vector<std::string> arguments;
};

ResolvedPaths resolve(const OpenJTalkOptions& options) {
  ResolvedPaths paths;
  paths.program = options.program.empty() ? find_on_path("open_jtalk") : options.program;
  const char* voice = std::getenv("VOCALIP_OPEN_JTALK_VOICE");
  paths.voice = !options.voice.empty() ? options.voice : voice && *voice ? voice : kDefaultVoice;
  paths.dictionary = options.dictionary.empty() ? JapaneseFrontEnd::default_dictionary_dir() : options.dictionary;
  paths.arguments = options.arguments;
  return paths;
}

void require_available(const ResolvedPaths& paths) {
  if (paths.program.empty() || access(paths.program.c_str(), X_OK) != 0)
    throw Error("open_jtalk not found; install Debian's open-jtalk (or time Japanese from duration statistics)");
  if (!std::filesystem::exists(paths.voice))
    throw Error("Open JTalk voice " + paths.voice.string() + " not found; install hts-voice-nitech-jp-atr503-m001 (contrib) or set VOCALIP_OPEN_JTALK_VOICE");
  if (!std::filesystem::exists(paths.dictionary / "sys.dic"))
    throw Error("Open JTalk dictionary not found in " + paths.dictionary.string() + "; install open-jtalk-mecab-naist-jdic");
}

// A private temporary folder, removed with everything in it.
class TempFolder {
 public:
  TempFolder() {
    std::error_code no_temp;
    std::filesystem::path temp = std::filesystem::temp_directory_path(no_temp);
    std::string pattern = (temp / "vocalip-ojt-XXXXXX").string();
    if (no_temp || !mkdtemp(pattern.data())) throw Error("cannot create a temporary folder (TMPDIR: '" + temp.string() + "'); set TMPDIR to a writable folder");
    path_ = pattern;
  }
  ~TempFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  std::filesystem::path operator/(const char* name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

std::string read_whole_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// Runs a program with exactly these arguments (no shell); its stdout is discarded and its stderr goes
// to stderr_path. Returns the exit status (-1 if it did not exit normally).
int run_program(const std::vector<std::string>& args, const std::filesystem::path& stderr_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  std::vector<char*> argv;
  for (const auto& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string first_line(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  return line.empty() ? "no message" : line;
}

struct TraceResult {
  Timeline labels;
  int sample_rate = 0;
};

// The phone between '-' and '+' of an HTS full-context label (xx^xx-sil+ky=o/A:...).
std::string phone_of_label(const std::string& label) {
  size_t minus = label.find('-');
  size_t plus = label.find('+', minus);
  if (minus == std::string::npos || plus == std::string::npos) throw Error("internal: Open JTalk wrote an unexpected label: " + label);
  std::string phone = label.substr(minus + 1, plus - minus - 1);
  return phone == "pau" ? kPause : phone;
}

// Reads the "[Output label]" section (start end label, times in 100 ns) and the sampling frequency.
TraceResult parse_trace(const std::string& trace) {
  TraceResult result;
  result.labels.language = Language::Japanese;
  std::istringstream lines(trace);
  bool in_labels = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.starts_with("[")) {
      in_labels = line == "[Output label]";
      continue;
    }
    if (line.find("Sampring frequency") != std::string::npos || line.find("Sampling frequency") != std::string::npos)
      result.sample_rate = std::atoi(line.c_str() + line.find("->") + 2);
    if (!in_labels || line.empty()) continue;
    std::istringstream fields(line);
    long long start = 0, end = 0;
    std::string label;
    if (!(fields >> start >> end >> label)) throw Error("internal: cannot read Open JTalk's label line: " + line);
    result.labels.segments.push_back({start * 1e-7, end * 1e-7, phone_of_label(label), ""});
  }
  if (result.labels.segments.empty()) throw Error("Open JTalk produced no phone labels for the text; check that it is Japanese");
  return result;
}

TraceResult run_open_jtalk(std::string_view line, const ResolvedPaths& paths, const std::filesystem::path* wav) {
  require_available(paths);
  TempFolder folder;
  std::ofstream(folder / "text.txt", std::ios::binary) << line << "\n";
  std::vector<std::string> args = {paths.program.string(), "-x", paths.dictionary.string(), "-m", paths.voice.string(),
                                   "-ot", (folder / "trace.txt").string()};
  // Phone durations are decided in frames by the duration model, whatever the sampling rate; speech
  // generated at 8 kHz with the same 5 ms frame (40 samples) has identical labels in a third of the time.
  if (wav) args.insert(args.end(), {"-ow", wav->string()});
  else args.insert(args.end(), {"-s", "8000", "-p", "40"});
  args.insert(args.end(), paths.arguments.begin(), paths.arguments.end());
  args.push_back((folder / "text.txt").string());
  int status = run_program(args, folder / "stderr.txt");
  if (status != 0)
    throw Error("open_jtalk failed (exit " + std::to_string(status) + ": " + first_line(read_whole_file(folder / "stderr.txt")) +
                "); check its voice and dictionary");
  return parse_trace(read_whole_file(folder / "trace.txt"));
}

// Size of the UTF-8 character starting with this byte.
size_t utf8_length(unsigned char lead) { return lead < 0x80 ? 1 : (lead >> 5) == 6 ? 2 : (lead >> 4) == 14 ? 3 : 4; }

// Pieces of the text that Open JTalk can read in one run: one per line, longer lines cut after the last
// pause mark that fits (or, with none, at a character boundary).
std::vector<std::string> pieces_for_open_jtalk(std::string_view text) {
  std::vector<std::string> pieces;
  std::istringstream lines{std::string(text)};
  for (std::string line; std::getline(lines, line);) {
    while (!line.empty()) {
      size_t cut = line.size();
      if (cut > kMaxPieceBytes) {
        size_t last_pause = 0;
        for (size_t i = 0; i < line.size() && i < kMaxPieceBytes;) {
          size_t length = utf8_length(line[i]);
          if (i + length > kMaxPieceBytes) break;
          if (has_pause_mark(line.substr(i, length))) last_pause = i + length;
          i += length;
          cut = i;
        }
        if (last_pause > 0) cut = last_pause;
      }
      if (line.find_first_not_of(" \t\r") < cut) pieces.push_back(line.substr(0, cut));
      line.erase(0, cut);
    }
  }
  return pieces;
}

// Appends a piece's labels after the timeline, merging the pause where they meet into one.
void append_piece(Timeline& timeline, const Timeline& piece) {
  double offset = timeline.segments.empty() ? 0 : timeline.segments.back().end;
  for (const PhoneSegment& segment : piece.segments) {
    PhoneSegment shifted = segment;
    shifted.start += offset;
    shifted.end += offset;
    if (!timeline.segments.empty() && timeline.segments.back().phone == kPause && shifted.phone == kPause) {
      timeline.segments.back().end = shifted.end;
    } else {
      timeline.segments.push_back(shifted);
    }
  }
}

}  // namespace

bool open_jtalk_available(const OpenJTalkOptions& options) {
  try {
    require_available(resolve(options));
    return true;
  } catch (const Error&) {
    return false;
  }
}

Timeline open_jtalk_phones(std::string_view text, const OpenJTalkOptions& options) {
  ResolvedPaths paths = resolve(options);
  Timeline timeline;
  timeline.language = Language::Japanese;
  for (const std::string& piece : pieces_for_open_jtalk(text)) append_piece(timeline, run_open_jtalk(piece, paths, nullptr).labels);
  if (timeline.segments.empty()) throw Error("no text for Open JTalk to read; give a Japanese transcript");
  return timeline;
}

SynthesisedSpeech open_jtalk_speak(std::string_view text, const std::filesystem::path& wav_path, const OpenJTalkOptions& options) {
  std::vector<std::string> pieces = pieces_for_open_jtalk(text);
  if (pieces.size() != 1)
    throw Error("Open JTalk speaks one line of at most " + std::to_string(kMaxPieceBytes) + " bytes at a time; split the text");
  TraceResult result = run_open_jtalk(pieces.front(), resolve(options), &wav_path);
  return {wav_path, result.sample_rate, std::move(result.labels)};
}

}  // namespace vocalip
