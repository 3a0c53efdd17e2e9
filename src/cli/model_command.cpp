// vocalip model info [MODEL]: what a unit model holds (the embedded default model without MODEL).
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "model/model_info.h"

namespace vocalip::cli {

Run add_model_command(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  CLI::App* model = app.add_subcommand("model", "Inspect unit models");
  model->require_subcommand(1);
  CLI::App* info = model->add_subcommand("info", "Print a model's speakers, unit counts per key, key coverage and target shapes");
  info->add_option("model", *path, "Model file (default: the built-in model)");
  return [info, path] {
    if (!info->parsed()) return -1;
    std::cout << model_info(ChosenModel(*path).get());
    return 0;
  };
}

}  // namespace vocalip::cli
