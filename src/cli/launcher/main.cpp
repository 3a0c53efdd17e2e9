// The vocalip binary: a launcher. Every command runs in vocalip_cli.so (src/cli/: all of vocalip's library and the
// libraries it links: PocketSphinx with BLAS and LAPACK, libsndfile with its codecs, MeCab, ...), which it opens
// with dlopen and calls. Only `vocalip --version` is answered here, without loading any of them: the dynamic
// loader's work for those libraries was most of its 15 ms. The launcher uses no C++ library (nor exceptions),
// so that it links libc alone.
#include <dlfcn.h>
#include <limits.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli_entry.h"

namespace {

using vocalip::cli::kCliModule;

int fail(const char* what, const char* detail) {
  fprintf(stderr, "vocalip: %s%s; reinstall vocalip\n", what, detail);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && strcmp(argv[1], "--version") == 0) {
    puts(VOCALIP_VERSION_LINE);
    return 0;
  }
  // Beside the binary in the build tree; installed, in lib/vocalip beside bin/ (as the plugins: cli/plugin.cpp).
  char dir[PATH_MAX];
  const ssize_t length = readlink("/proc/self/exe", dir, sizeof dir - 1);
  char* slash = length > 0 ? static_cast<char*>(memrchr(dir, '/', size_t(length))) : nullptr;
  if (slash == nullptr) return fail("cannot find where vocalip runs from (/proc/self/exe) to load ", kCliModule);
  *slash = '\0';  // dir: the binary's folder
  const char* parent_end = strrchr(dir, '/');
  const int parent = parent_end ? int(parent_end - dir) : 0;  // dir's first `parent` characters: its parent
  char beside[PATH_MAX + 64], installed[PATH_MAX + 64];
  snprintf(beside, sizeof beside, "%s/%s", dir, kCliModule);
  snprintf(installed, sizeof installed, "%.*s/%s/%s", parent, dir, VOCALIP_PLUGIN_INSTALL_DIR, kCliModule);
  const char* path = access(beside, F_OK) == 0 ? beside : installed;
  if (access(path, F_OK) != 0) {
    fprintf(stderr, "vocalip: needs its %s, found neither in %s nor in %.*s/%s; reinstall vocalip\n", kCliModule, dir, parent,
            dir, VOCALIP_PLUGIN_INSTALL_DIR);
    return 1;
  }
  // Global: the plugins that the commands open in turn (cli/plugin.cpp) resolve vocalip's functions against it.
  // Lazy: a function is bound on its first call, so a short run binds only the few it calls.
  void* cli = dlopen(path, RTLD_LAZY | RTLD_GLOBAL);
  if (cli == nullptr) return fail("cannot load vocalip's commands: ", dlerror());
  auto entry = reinterpret_cast<vocalip::cli::CliEntry>(dlsym(cli, vocalip::cli::kCliEntry));
  if (entry == nullptr) return fail(path, " has no vocalip_cli_main");
  return entry(argc, argv);
}
