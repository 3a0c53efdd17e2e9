// What a run of the CLI loads: ffmpeg's libraries and dlib (capture), cairo (render) and cpp-httplib (view) only
// in the plugin of their command (src/cli/plugin_commands.h), so that every other command starts fast and small;
// liblo, MeCab and espeak-ng only when a run needs them; nothing but libc for `--version` (the launcher,
// src/cli/launcher/main.cpp); and a missing plugin is one clear line. The dynamic loader's own log
// (LD_DEBUG=libs) says what was loaded.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "test_support.h"

namespace vocalip::testing {
namespace {

const std::filesystem::path kExampleAudio = std::filesystem::path(VOCALIP_BUILD_DIR) / "examples/hello.wav";
const std::filesystem::path kExampleText = std::filesystem::path(VOCALIP_SOURCE_DIR) / "examples/hello.txt";
const std::filesystem::path kCliModule = std::filesystem::path(VOCALIP_CLI_PATH).parent_path() / "vocalip_cli.so";
const std::vector<std::string> kPluginLibraries = {"libavcodec", "libavformat", "libdlib", "libcairo", "libcpp-httplib"};

std::string quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

// The loader's log of one run of `vocalip ARGS` (every library it maps, linked or opened later).
std::string loader_log(const std::string& args) {
  TempDir dir;
  // The exit status does not matter here (some commands below are refused), only what was loaded.
  const std::string command = "LD_DEBUG=libs LD_DEBUG_OUTPUT='" + (dir / "ld").string() + "' '" + VOCALIP_CLI_PATH + "' " + args +
                              " >/dev/null 2>&1 </dev/null";
  [[maybe_unused]] int status = std::system(command.c_str());
  std::string log;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) log += read_file(entry.path());
  return log;
}

TEST(LoadedLibraries, CommandsOtherThanCaptureRenderAndViewLoadNoneOfTheirLibraries) {
  TempDir dir;
  write_file(dir / "lines.csv",
             "audio,text,output\n" + kExampleAudio.string() + ",Hello my name is," + (dir / "line.json").string() + "\n");
  const std::vector<std::string> commands = {
      "animate " + quoted(kExampleAudio) + " --text-file " + quoted(kExampleText) + " -q -o " + quoted(dir / "a.json"),
      "align " + quoted(kExampleAudio) + " --text-file " + quoted(kExampleText) + " -q -o " + quoted(dir / "a.lab"),
      "batch " + quoted(dir / "lines.csv"),
      "model info",
      "stream --text hello",
      "train " + quoted(dir / "no-such-track.json") + " -o " + quoted(dir / "m.vocalip")};
  for (const std::string& command : commands) {
    const std::string log = loader_log(command);
    ASSERT_NE(log.find("libpocketsphinx"), std::string::npos) << "no loader log for vocalip " << command;
    for (const std::string& library : kPluginLibraries)
      EXPECT_EQ(log.find(library), std::string::npos) << "vocalip " << command << " loaded " << library;
  }
}

TEST(LoadedLibraries, VersionLoadsOnlyLibc) {
  const std::string log = loader_log("--version");
  ASSERT_NE(log.find("libc.so"), std::string::npos) << "no loader log for vocalip --version";
  std::vector<std::string> unwanted = {"vocalip_cli.so", "libpocketsphinx", "libsndfile", "libmecab"};
#ifndef __SANITIZE_ADDRESS__  // the sanitizers' runtime, which every program of that build links, brings libstdc++
  unwanted.push_back("libstdc++");
#endif
  for (const std::string& library : unwanted)
    EXPECT_EQ(log.find(library), std::string::npos) << "vocalip --version loaded " << library;
}

TEST(LoadedLibraries, EnglishWithoutVmcLoadsNeitherMecabNorLiblo) {
  TempDir dir;
  for (const std::string command :
       {"animate " + quoted(kExampleAudio) + " --text-file " + quoted(kExampleText) + " -q -o " + quoted(dir / "a.json"),
        std::string("stream --text hello")}) {
    const std::string log = loader_log(command);
    ASSERT_NE(log.find("libpocketsphinx"), std::string::npos) << "no loader log for vocalip " << command;
    EXPECT_EQ(log.find("libmecab"), std::string::npos) << "vocalip " << command << " loaded libmecab";
    EXPECT_EQ(log.find("liblo."), std::string::npos) << "vocalip " << command << " loaded liblo";
  }
  EXPECT_NE(loader_log("align " + quoted(kExampleAudio) + " --text 'こんにちは' --lang ja -q -o " + quoted(dir / "j.lab"))
                .find("libmecab"),
            std::string::npos);
}

TEST(LoadedLibraries, EspeakIsLoadedOnlyForAWordTheDictionaryLacks) {
  TempDir dir;
  const std::string animate = "animate " + quoted(kExampleAudio) + " -q -o " + quoted(dir / "a.json") + " --text ";
  EXPECT_EQ(loader_log(animate + "'Hello my name is'").find("libespeak-ng"), std::string::npos);
  EXPECT_NE(loader_log(animate + "'Hello my name is Vocalip'").find("libespeak-ng"), std::string::npos);
}

TEST(LoadedLibraries, CaptureLoadsItsLibrariesFromItsPlugin) {
  TempDir dir;
  const std::string log = loader_log("capture " + quoted(dir / "missing.mp4") + " --text hi -o " + quoted(dir / "t.json"));
  EXPECT_NE(log.find("vocalip_capture.so"), std::string::npos);
  EXPECT_NE(log.find("libavcodec"), std::string::npos);
  EXPECT_NE(log.find("libdlib"), std::string::npos);
}

TEST(LoadedLibraries, AMissingPluginIsOneClearLine) {
  // A copy of the binary and its commands (vocalip_cli.so) without the plugins beside them (nor in ../lib/vocalip).
  TempDir dir;
  std::filesystem::create_directories(dir / "bin");
  std::filesystem::copy_file(VOCALIP_CLI_PATH, dir / "bin/vocalip");
  std::filesystem::copy_file(kCliModule, dir / "bin/vocalip_cli.so");
  for (const std::string command : {"capture", "render", "view"}) {
    const std::string line = command == "capture"  ? " x.mp4 --text hi -o t.json"
                             : command == "render" ? " --text hi -o x.mp4"
                                                   : " --text hi --no-open";
    const std::string shell = quoted(dir / "bin/vocalip") + " " + command + line + " >/dev/null 2>" + quoted(dir / "err");
    const int status = std::system(shell.c_str());
    const std::string err = read_file(dir / "err");
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 0) << command;
    EXPECT_EQ(err.rfind("vocalip: ", 0), 0u) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find("vocalip_" + command + ".so"), std::string::npos) << err;
  }
}

TEST(LoadedLibraries, AMissingCliModuleIsOneClearLine) {
  TempDir dir;
  std::filesystem::create_directories(dir / "bin");
  std::filesystem::copy_file(VOCALIP_CLI_PATH, dir / "bin/vocalip");
  const std::string shell =
      quoted(dir / "bin/vocalip") + " animate x.wav --text hi -o a.json >/dev/null 2>" + quoted(dir / "err");
  const int status = std::system(shell.c_str());
  const std::string err = read_file(dir / "err");
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1);
  EXPECT_EQ(err.rfind("vocalip: ", 0), 0u) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find("vocalip_cli.so"), std::string::npos) << err;
  // --version needs nothing beside the binary.
  EXPECT_EQ(std::system((quoted(dir / "bin/vocalip") + " --version >/dev/null 2>&1").c_str()), 0);
}

}  // namespace
}  // namespace vocalip::testing
