// vocalip view: what it serves (the viewer, the result, the audio with ranges for seeking, the VRM), that it
// stops cleanly on SIGTERM, and its one-line errors. The page itself is tested in tests/browser/viewer_e2e.mjs.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>

#include "test_support.h"

namespace fs = std::filesystem;
using namespace vocalip::testing;

namespace {

const fs::path kExampleAudio = fs::path(VOCALIP_BUILD_DIR) / "examples/hello.wav";
const fs::path kExampleHead = fs::path(VOCALIP_BUILD_DIR) / "examples/vocalip-head.vrm";

std::string quoted(const fs::path& path) { return "'" + path.string() + "'"; }

void expect_one_line_error(const CommandResult& result, const std::string& mentions) {
  EXPECT_NE(result.exit_code, 0);
  EXPECT_EQ(result.err.rfind("vocalip: ", 0), 0u) << result.err;
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  EXPECT_NE(result.err.find(mentions), std::string::npos) << result.err;
}

// A vocalip animation from labels (no alignment: quick), as `vocalip animate` writes it.
fs::path animation_file(const TempDir& dir) {
  write_file(dir / "line.lab", "0 0.2 sil\n0.2 0.5 AA\n0.5 0.7 sil\n");
  CommandResult made = run_cli("animate --labels " + quoted(dir / "line.lab") + " -o " + quoted(dir / "line.json"));
  EXPECT_EQ(made.exit_code, 0) << made.err;
  return dir / "line.json";
}

// `vocalip view ARGS` running in the background: its URL (the first line it prints) and how it ends.
class RunningView {
 public:
  explicit RunningView(const std::string& args, const fs::path& vocalip = VOCALIP_CLI_PATH) {
    const std::string command = "echo $$; exec " + quoted(vocalip) + " view " + args + " --no-open -q";
    pipe_ = popen(command.c_str(), "r");
    pid_ = std::stoi(line());
    url_ = line();
  }
  ~RunningView() {
    if (pipe_) stop();
  }
  const std::string& url() const { return url_; }
  // Sends SIGTERM and returns the exit status.
  int stop() {
    kill(pid_, SIGTERM);
    int status = pclose(pipe_);
    pipe_ = nullptr;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  std::string line() {
    char buffer[4096] = {};
    if (!fgets(buffer, sizeof buffer, pipe_)) return "";
    std::string text(buffer);
    if (!text.empty() && text.back() == '\n') text.pop_back();
    return text;
  }
  FILE* pipe_ = nullptr;
  int pid_ = -1;
  std::string url_;
};

}  // namespace

TEST(View, ServesTheViewerTheResultTheAudioAndTheModelUntilSigterm) {
  ASSERT_TRUE(fs::exists(kExampleAudio)) << "build the examples target";
  TempDir dir;
  // Japanese file names: the page sees the files under fixed names.
  const fs::path animation = dir / "結果.json";
  fs::rename(animation_file(dir), animation);
  const fs::path audio_file = dir / "こんにちは.wav";
  fs::copy_file(kExampleAudio, audio_file);
  const bool with_head = fs::exists(kExampleHead);
  RunningView view(quoted(audio_file) + " --animation " + quoted(animation) +
                   (with_head ? " --model-vrm " + quoted(kExampleHead) : ""));
  std::smatch match;
  ASSERT_TRUE(std::regex_match(view.url(), match, std::regex(R"(http://127\.0\.0\.1:(\d+)/\?(.*))"))) << view.url();
  const std::string expected_query = std::string(with_head ? "model=model.vrm&" : "") + "animation=animation.json&audio=audio.wav";
  EXPECT_EQ(match[2], expected_query);

  httplib::Client client("127.0.0.1", std::stoi(match[1]));
  auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<title>vocalip viewer</title>"), std::string::npos);
  std::smatch script;
  ASSERT_TRUE(std::regex_search(page->body, script, std::regex(R"rx(src="\./(assets/[^"]+\.js)")rx")));
  auto code = client.Get("/" + script[1].str());
  ASSERT_TRUE(code);
  EXPECT_EQ(code->status, 200);
  EXPECT_EQ(code->get_header_value("Content-Type"), "text/javascript");  // browsers run modules only as JavaScript

  auto result = client.Get("/animation.json");
  ASSERT_TRUE(result);
  EXPECT_EQ(result->get_header_value("Content-Type"), "application/json");
  EXPECT_EQ(result->body, read_file(animation));
  // The audio element seeks with range requests.
  const std::string audio = read_file(kExampleAudio);
  auto part = client.Get("/audio.wav", {httplib::make_range_header({{1000, 1999}})});
  ASSERT_TRUE(part);
  EXPECT_EQ(part->status, 206);
  EXPECT_EQ(part->get_header_value("Content-Type"), "audio/wav");
  EXPECT_EQ(part->body, audio.substr(1000, 1000));
  if (with_head) {
    auto model = client.Get("/model.vrm");
    ASSERT_TRUE(model);
    EXPECT_EQ(model->body, read_file(kExampleHead));
  }
  auto missing = client.Get("/secret.txt");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  // Only the page it was started for: another Host (a DNS-rebinding page) is refused, localhost is served.
  const std::string port = match[1];
  for (const std::string& other : std::vector<std::string>{"evil.example:" + port, "evil.example", "127.0.0.1", "localhost:1" + port, "[::1]:" + port}) {
    auto refused = client.Get("/animation.json", {{"Host", other}});
    ASSERT_TRUE(refused) << other;
    EXPECT_EQ(refused->status, 403) << other;
    EXPECT_EQ(refused->body.find("\"weights\""), std::string::npos) << other;
  }
  auto local = client.Get("/animation.json", {{"Host", "localhost:" + port}});
  ASSERT_TRUE(local);
  EXPECT_EQ(local->status, 200);
  EXPECT_EQ(local->body, read_file(animation));
  EXPECT_EQ(view.stop(), 0);
}

TEST(View, AnimatesAnUtteranceWhenGivenItsText) {
  TempDir dir;
  write_file(dir / "line.lab", "0 0.2 sil\n0.2 0.5 AA\n0.5 0.7 sil\n");
  RunningView view("--labels " + quoted(dir / "line.lab"));
  std::smatch match;
  ASSERT_TRUE(std::regex_match(view.url(), match, std::regex(R"(http://127\.0\.0\.1:(\d+)/\?animation=animation\.json)"))) << view.url();
  CommandResult animated = run_cli("animate --labels " + quoted(dir / "line.lab") + " -o -");
  auto result = httplib::Client("127.0.0.1", std::stoi(match[1])).Get("/animation.json");
  ASSERT_TRUE(result);
  EXPECT_EQ(result->body, animated.out);  // the same result as vocalip animate
  EXPECT_EQ(view.stop(), 0);
}

TEST(View, RefusesAPortInUse) {
  TempDir dir;
  const fs::path animation = animation_file(dir);
  int taken = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(taken, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(listen(taken, 1), 0);
  socklen_t length = sizeof address;
  getsockname(taken, reinterpret_cast<sockaddr*>(&address), &length);
  const std::string port = std::to_string(ntohs(address.sin_port));
  expect_one_line_error(run_cli("view --animation " + quoted(animation) + " --no-open --port " + port), "127.0.0.1:" + port + ": the port is in use");
  close(taken);
  expect_one_line_error(run_cli("view --animation " + quoted(animation) + " --no-open --port 70000"), "--port 70000");
}

TEST(View, RefusesBadInputsBeforeServing) {
  TempDir dir;
  const fs::path animation = animation_file(dir);
  write_file(dir / "other.json", R"({"version": 1, "phonemes": []})");
  expect_one_line_error(run_cli("view --animation " + quoted(dir / "other.json") + " --no-open"), "is not a vocalip animation");
  write_file(dir / "fake.vrma", "not a glTF");
  expect_one_line_error(run_cli("view --animation " + quoted(dir / "fake.vrma") + " --no-open"), "is not a VRM Animation");
  expect_one_line_error(run_cli("view --animation " + quoted(dir / "nope.json") + " --no-open"), "cannot read animation");
  fs::create_directory(dir / "folder.wav");
  expect_one_line_error(run_cli("view " + quoted(dir / "folder.wav") + " --animation " + quoted(animation) + " --no-open"), "cannot read audio");
  write_file(dir / "fake.vrm", "glTF but not really");
  expect_one_line_error(run_cli("view --animation " + quoted(animation) + " --model-vrm " + quoted(dir / "fake.vrm") + " --no-open"),
                        "is not a VRM model");
  write_file(dir / "line.aiff", "FORM");
  expect_one_line_error(run_cli("view " + quoted(dir / "line.aiff") + " --animation " + quoted(animation) + " --no-open"),
                        "a browser cannot play");
  expect_one_line_error(run_cli("view --no-open"), "no transcript and no audio");
  CommandResult both = run_cli("view --animation " + quoted(animation) + " --text hello --no-open");
  EXPECT_NE(both.exit_code, 0);
  EXPECT_NE(both.err.find("excludes"), std::string::npos) << both.err;
}

TEST(View, FindsTheViewerOfAnInstalledLayout) {
  // bin/vocalip with lib/vocalip/vocalip_cli.so, lib/vocalip/vocalip_view.so and share/vocalip/web beside it, as
  // cmake --install lays them out; the marker shows which copy of the viewer is served.
  TempDir dir;
  const fs::path animation = animation_file(dir);
  fs::create_directories(dir / "prefix/bin");
  fs::copy_file(VOCALIP_CLI_PATH, dir / "prefix/bin/vocalip");
  fs::create_directories(dir / "prefix/lib/vocalip");
  fs::copy_file(fs::path(VOCALIP_BUILD_DIR) / "vocalip_cli.so", dir / "prefix/lib/vocalip/vocalip_cli.so");
  fs::copy_file(fs::path(VOCALIP_BUILD_DIR) / "vocalip_view.so", dir / "prefix/lib/vocalip/vocalip_view.so");
  const fs::path installed = dir / "prefix/share/vocalip/web";
  fs::create_directories(installed);
  fs::copy(fs::path(VOCALIP_BUILD_DIR) / "web", installed, fs::copy_options::recursive);
  write_file(installed / "index.html", read_file(installed / "index.html") + "<!-- installed copy -->\n");
  RunningView view("--animation " + quoted(animation), dir / "prefix/bin/vocalip");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(view.url(), match, std::regex(R"(127\.0\.0\.1:(\d+)/)"))) << view.url();
  auto page = httplib::Client("127.0.0.1", std::stoi(match[1])).Get("/");
  ASSERT_TRUE(page);
  EXPECT_NE(page->body.find("<!-- installed copy -->"), std::string::npos);
}

TEST(View, SaysWhenTheViewerFilesAreMissing) {
  TempDir dir;
  const fs::path animation = animation_file(dir);
  setenv("VOCALIP_VIEWER_DIR", (dir / "no-viewer").c_str(), 1);
  CommandResult result = run_cli("view --animation " + quoted(animation) + " --no-open");
  unsetenv("VOCALIP_VIEWER_DIR");
  expect_one_line_error(result, "has no index.html");
}
