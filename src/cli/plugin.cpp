#include <dlfcn.h>

#include <filesystem>

#include "cli/plugin_commands.h"
#include "core/error.h"

namespace vocalip::cli {

namespace fs = std::filesystem;

int run_plugin(const std::string& name, const void* options) {
  const std::string file = "vocalip_" + name + ".so";
  std::error_code error;
  const fs::path binary_dir = fs::read_symlink("/proc/self/exe", error).parent_path();
  if (error) throw Error("cannot find where vocalip runs from (/proc/self/exe) to load its " + name + " plugin");
  // Beside the binary in the build tree; installed, in lib/vocalip beside bin/ (see CMakeLists.txt).
  fs::path path = binary_dir / file;
  if (!fs::exists(path)) path = binary_dir.parent_path() / VOCALIP_PLUGIN_INSTALL_DIR / file;
  if (!fs::exists(path))
    throw Error("vocalip " + name + " needs its plugin " + file + ", found neither in " + binary_dir.string() + " nor in " +
                path.parent_path().string() + "; reinstall vocalip");
  // Never closed: the plugin's code runs until the process exits (static destructors, threads of its libraries).
  void* plugin = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (plugin == nullptr) throw Error("cannot load the " + name + " plugin: " + dlerror() + "; reinstall vocalip");
  auto entry = reinterpret_cast<PluginEntry>(dlsym(plugin, kPluginEntry));
  if (entry == nullptr)
    throw Error("the " + name + " plugin " + path.string() + " has no " + kPluginEntry + "; reinstall vocalip");
  return entry(options);
}

}  // namespace vocalip::cli
