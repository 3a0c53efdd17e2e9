#pragma once
// What the vocalip binary (src/cli/launcher/main.cpp) opens and calls: every command is in vocalip_cli.so, which
// exports one function, kCliEntry, taking main's arguments and returning its exit status. Plain C declarations:
// the launcher uses no C++ library.
#define VOCALIP_VERSION_LINE "vocalip " VOCALIP_VERSION

namespace vocalip::cli {

inline constexpr const char* kCliModule = "vocalip_cli.so";
inline constexpr const char* kCliEntry = "vocalip_cli_main";
using CliEntry = int (*)(int argc, char** argv);

}  // namespace vocalip::cli
