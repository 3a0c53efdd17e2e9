// vocalip command line: a thin front end over the library, one file per command, run by the vocalip binary
// (cli/launcher/main.cpp, see cli/cli_entry.h). Every error becomes one line on stderr and a non-zero exit code;
// outputs are written atomically or not at all.
#include <CLI/CLI.hpp>

#include <iostream>

#include "cli/cli_entry.h"
#include "cli/commands.h"
#include "core/error.h"

extern "C" __attribute__((visibility("default"))) int vocalip_cli_main(int argc, char** argv) {
  CLI::App app{"vocalip: lip-sync animation from voice and text"};
  app.set_version_flag("--version", VOCALIP_VERSION_LINE);
  app.require_subcommand(1);
  using namespace vocalip::cli;
  std::vector<Run> commands = {add_align_command(app), add_animate_command(app), add_capture_command(app),
                               add_train_command(app), add_model_command(app),
                               add_render_command(app), add_batch_command(app), add_view_command(app),
                               add_stream_command(app)};
  try {
    app.parse(argc, argv);
    for (const auto& run : commands)
      if (int status = run(); status >= 0) return status;
    return 0;
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const vocalip::Error& e) {
    std::cerr << "vocalip: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "vocalip: internal error: " << e.what() << "\n";
    return 2;
  }
}
