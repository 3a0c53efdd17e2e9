// The view plugin: what `vocalip view` runs (src/cli/view_command.cpp registers its options).
#include <httplib.h>
#include <signal.h>
#include <spawn.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "cli/plugin_commands.h"
#include "core/error.h"
#include "export/exporter.h"
#include "synth/synthesize.h"

extern char** environ;

namespace vocalip::cli {
namespace {

namespace fs = std::filesystem;

// One file the server hands out at a fixed path.
struct Served {
  std::string path;  // "/audio.wav"
  std::string content_type;
  std::string bytes;
};

// Audio the browser's <audio> element plays, by extension (libsndfile reads more, e.g. AIFF, that it does not).
const std::map<std::string, std::string> kAudioTypes = {{".wav", "audio/wav"}, {".flac", "audio/flac"}, {".ogg", "audio/ogg"},
                                                        {".oga", "audio/ogg"}, {".opus", "audio/ogg"},  {".mp3", "audio/mpeg"},
                                                        {".m4a", "audio/mp4"}, {".webm", "audio/webm"}};

std::string read_whole(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in || !fs::is_regular_file(path)) throw Error("cannot read " + what + " '" + path + "'; check the path");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

bool is_glb(const std::string& bytes) { return bytes.size() >= 12 && bytes.compare(0, 4, "glTF") == 0; }

// The folder of the built viewer: $VOCALIP_VIEWER_DIR, else share/vocalip/web beside the installed binary,
// else the build tree's web/ (where CMake has Vite write it).
fs::path viewer_dir() {
  if (const char* dir = std::getenv("VOCALIP_VIEWER_DIR"); dir && *dir) {
    if (!fs::exists(fs::path(dir) / "index.html"))
      throw Error(std::string("VOCALIP_VIEWER_DIR '") + dir + "' has no index.html; point it at a built viewer (web/dist)");
    return dir;
  }
  std::error_code error;
  const fs::path installed = fs::read_symlink("/proc/self/exe", error).parent_path().parent_path() / "share/vocalip/web";
  if (!error && fs::exists(installed / "index.html")) return installed;
  const fs::path built = VOCALIP_VIEWER_BUILD_DIR;
  if (fs::exists(built / "index.html")) return built;
  throw Error("the web viewer is not built (no index.html in " + installed.string() + " or " + built.string() +
              "); run npm ci in web/ and rebuild (cmake --build build --target viewer)");
}

// A result given with --animation: vocalip's JSON or a VRM Animation, checked before the browser sees it.
Served given_animation(const std::string& path) {
  std::string bytes = read_whole(path, "animation");
  if (lower_extension(path) == ".vrma") {
    if (!is_glb(bytes) || bytes.find("VRMC_vrm_animation") == std::string::npos)
      throw Error("'" + path + "' is not a VRM Animation (a glTF binary with VRMC_vrm_animation)");
    return {"/animation.vrma", "model/gltf-binary", std::move(bytes)};
  }
  const nlohmann::json json = nlohmann::json::parse(bytes, nullptr, false);
  auto positive = [&](const char* key) { return json.contains(key) && json[key].is_number() && json[key].get<double>() > 0; };
  bool valid =
      json.is_object() && positive("fps") && positive("duration") && json.contains("weights") && json["weights"].is_object();
  for (const char* target : {"a", "i", "u", "e", "o"})
    valid = valid && json["weights"].contains(target) && json["weights"][target].is_array() && !json["weights"][target].empty() &&
            json["weights"][target].size() == json["weights"]["a"].size();
  if (!valid)
    throw Error("'" + path +
                "' is not a vocalip animation (fps, duration and weights a i u e o); give the .json that vocalip animate writes");
  return {"/animation.json", "application/json", std::move(bytes)};
}

Served synthesised_animation(const ViewOptions& options) {
  if (!(options.fps >= kMinFps && options.fps <= kMaxFps))
    throw Error("--fps " + std::to_string(options.fps) + " is out of range; give " + std::to_string(int(kMinFps)) + " to " +
                std::to_string(int(kMaxFps)));
  const ChosenModel chosen_model(options.model);
  Utterance utterance = read_utterance(options.input);
  SynthesisResult result = synthesize(utterance.timeline, chosen_model.get(), utterance.synthesis(options.fps));
  Animation animation{utterance.timeline, std::move(result.weights), std::move(result.lip), utterance.duration};
  return {"/animation.json", "application/json", export_bytes(animation, ExportFormat::Json)};
}

Served given_audio(const std::string& path) {
  const std::string ext = lower_extension(path);
  auto type = kAudioTypes.find(ext);
  if (type == kAudioTypes.end())
    throw Error("a browser cannot play '" + path + "'; convert it to WAV, FLAC, OGG or MP3 for vocalip view");
  return {"/audio" + ext, type->second, read_whole(path, "audio")};
}

Served given_vrm(const std::string& path) {
  std::string bytes = read_whole(path, "model");
  if (!is_glb(bytes) || (bytes.find("VRMC_vrm") == std::string::npos && bytes.find("\"VRM\"") == std::string::npos))
    throw Error("'" + path + "' is not a VRM model (a glTF binary with VRMC_vrm or VRM); give a .vrm file");
  return {"/model.vrm", "model/gltf-binary", std::move(bytes)};
}

// Opens the page in the desktop's browser; a machine without one only gets a note.
void open_in_browser(const std::string& url) {
  pid_t pid = 0;
  const char* argv[] = {"xdg-open", url.c_str(), nullptr};
  if (posix_spawnp(&pid, "xdg-open", nullptr, nullptr, const_cast<char**>(argv), environ) != 0)
    std::cerr << "vocalip: no xdg-open to start a browser; open the URL yourself\n";
}

// SIGINT and SIGTERM, in whichever thread they arrive, write a byte to this pipe; run_view waits on it.
int stop_pipe[2] = {-1, -1};

void request_stop(int) {
  const char byte = 1;
  [[maybe_unused]] auto written = write(stop_pipe[1], &byte, 1);
}

void wait_for_stop() {
  char byte = 0;
  while (read(stop_pipe[0], &byte, 1) < 0 && errno == EINTR) {
  }
}

int run_view(const ViewOptions& options) {
  // Everything that can be refused without work is refused first.
  if (options.port < 0 || options.port > 65535)
    throw Error("--port " + std::to_string(options.port) + " is not a port; give 1 to 65535, or 0 for a free one");
  const fs::path viewer = viewer_dir();
  std::vector<Served> served;
  if (!options.model_vrm.empty()) served.push_back(given_vrm(options.model_vrm));
  std::optional<Served> audio;
  if (!options.input.audio.empty()) audio = given_audio(options.input.audio);
  served.push_back(options.animation.empty() ? synthesised_animation(options) : given_animation(options.animation));
  if (audio) served.push_back(std::move(*audio));

  httplib::Server server;
  for (const auto& [ext, type] : std::map<std::string, std::string>{
           {"html", "text/html"}, {"js", "text/javascript"}, {"css", "text/css"}, {"json", "application/json"}})
    server.set_file_extension_and_mimetype_mapping(ext, type);
  if (!server.set_mount_point("/", viewer.string())) throw Error("cannot serve the viewer folder '" + viewer.string() + "'");
  std::string query;
  for (const Served& file : served) {
    server.Get(file.path, [&file](const httplib::Request&, httplib::Response& response) {
      response.set_header("Cache-Control", "no-store");
      response.set_content(file.bytes, file.content_type);
    });
    const std::string name = file.path.substr(1);
    query += (query.empty() ? "?" : "&") + name.substr(0, name.find('.')) + "=" + name;
  }

  const char* host = "127.0.0.1";
  const int port =
      options.port == 0 ? server.bind_to_any_port(host) : (server.bind_to_port(host, options.port) ? options.port : -1);
  if (port < 0)
    throw Error("cannot listen on " + std::string(host) + ":" + std::to_string(options.port) +
                ": the port is in use or not allowed; choose another with --port, or --port 0 for a free one");
  const std::string url = "http://" + std::string(host) + ":" + std::to_string(port) + "/" + query;
  // Only the browser it was started for: a page elsewhere that rebinds its own name to 127.0.0.1 (DNS rebinding)
  // sends its own name as the Host, and must not read the session's audio and animation.
  const std::set<std::string> own_hosts = {std::string(host) + ":" + std::to_string(port), "localhost:" + std::to_string(port)};
  server.set_pre_routing_handler([own_hosts](const httplib::Request& request, httplib::Response& response) {
    if (own_hosts.count(request.get_header_value("Host"))) return httplib::Server::HandlerResponse::Unhandled;
    response.status = 403;
    response.set_content("vocalip view answers only requests for 127.0.0.1 or localhost on its own port\n", "text/plain");
    return httplib::Server::HandlerResponse::Handled;
  });
  // Until now a signal ends the process as usual; from here on it stops the server and returns.
  if (pipe(stop_pipe) != 0) throw Error("cannot create a pipe to wait for Ctrl-C");
  struct sigaction action {};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  std::thread listener([&server] {
    server.listen_after_bind();
    request_stop(0);  // ends the wait below if the server stops by itself
  });
  std::cout << url << std::endl;
  if (!options.input.quiet) std::cerr << "vocalip: serving the viewer at " << url << "; Ctrl-C stops\n";
  if (options.open) open_in_browser(url);
  wait_for_stop();
  server.stop();
  listener.join();
  return 0;
}

}  // namespace
}  // namespace vocalip::cli

extern "C" int vocalip_plugin_run(const void* options) {
  return vocalip::cli::run_view(*static_cast<const vocalip::cli::ViewOptions*>(options));
}
