#pragma once
// The commands whose libraries most runs never need: capture (ffmpeg's libraries, dlib), render (cairo) and view
// (cpp-httplib with OpenSSL). vocalip_cli.so registers their options; each runs in a plugin, vocalip_<name>.so,
// opened only when its command is given, so that the other commands start without loading those libraries. A
// plugin resolves the library and CLI functions it calls against vocalip_cli.so, which opened it (built with the
// same compiler and headers; the launcher opens it with RTLD_GLOBAL), and exports one function, kPluginEntry.
#include <string>

#include "cli/commands.h"

namespace vocalip::cli {

struct CaptureOptions {
  UtteranceInput input;
  std::string speaker;
  std::string output;
};

struct RenderOptions {
  UtteranceInput input;
  double fps = 30;
  std::string size = "640x480";
  bool no_strip = false;
  std::string model;
  std::string output;
};

struct ViewOptions {
  UtteranceInput input;
  std::string animation;
  double fps = 30;
  std::string model;
  std::string model_vrm;
  int port = 0;
  bool open = true;
};

// What each plugin exports: extern "C" int vocalip_plugin_run(const void* options), where options points to
// the options struct of its command; it returns the exit status or throws as a command does.
inline constexpr const char* kPluginEntry = "vocalip_plugin_run";
using PluginEntry = int (*)(const void* options);

// Opens vocalip_<name>.so (beside the binary in the build tree, in ../lib/vocalip when installed) and runs its
// command. Throws Error naming the missing file or symbol if the plugin cannot be loaded.
int run_plugin(const std::string& name, const void* options);

}  // namespace vocalip::cli
