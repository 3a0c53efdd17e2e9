// vocalip train CORPUS... -o MODEL
// vocalip train --adapt BASE_MODEL TRACK... -o MODEL
// CORPUS: labelled lip tracks (vocalip capture) or a GRID corpus folder (with manifest.tsv; its training split).
// --adapt: the base model (a file, or "default" for the built-in one) adapted to the one person of the tracks.
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "core/error.h"
#include "training/adapt.h"
#include "training/grid_training.h"
#include "model/model_file.h"
#include "model/model_info.h"
#include "tracks/labelled_track.h"
#include "training/train.h"

namespace vocalip::cli {
namespace {

struct TrainOptions {
  std::vector<std::string> corpora;
  std::string output;
  std::string adapt;  // base model: a path, or "default"
  bool quiet = false;
};

bool is_grid_corpus(const std::filesystem::path& path) {
  return std::filesystem::is_directory(path) && std::filesystem::exists(path / "manifest.tsv");
}

int run_train(const TrainOptions& options) {
  std::vector<TrainingUtterance> utterances;
  for (const std::string& corpus : options.corpora) {
    if (is_grid_corpus(corpus) && !options.adapt.empty())
      throw Error("--adapt takes one person's lip tracks (vocalip capture), not a corpus folder ('" + corpus + "')");
    if (is_grid_corpus(corpus)) {
      ProgressLine line("aligning " + corpus, !options.quiet);
      AlignedGridCorpus grid = align_grid_corpus(corpus, GridSplit::Training, std::ref(line));
      for (TrainingUtterance& utterance : grid.utterances) utterances.push_back(std::move(utterance));
      continue;
    }
    if (std::filesystem::is_directory(corpus))
      throw Error("'" + corpus + "' is a folder without manifest.tsv; give labelled lip tracks (vocalip capture) or a GRID corpus folder");
    LabelledLipTrack track = read_labelled_track(corpus);
    utterances.push_back({track.speaker, track.utterance.empty() ? corpus : track.utterance,
                          bridge_short_gaps(std::move(track.lips)), std::move(track.timeline)});
  }
  UnitModel model;
  if (options.adapt.empty()) {
    model = train_model(utterances);
  } else {
    const ChosenModel base(options.adapt == "default" ? "" : options.adapt);
    model = adapt_model(base.get(), utterances);
  }
  save_model(model, options.output);
  if (!options.quiet) std::cerr << model_info(model);
  return 0;
}

}  // namespace

Run add_train_command(CLI::App& app) {
  auto options = std::make_shared<TrainOptions>();
  CLI::App* command = app.add_subcommand("train", "Train a vocalic-unit model from labelled lip tracks or a GRID corpus, or adapt one to a person (--adapt)");
  command->add_option("corpus", options->corpora, "Labelled lip tracks (.json from vocalip capture) or GRID corpus folders")->required();
  command->add_option("-o,--output", options->output, "Model file to write")->required();
  command->add_option("--adapt", options->adapt,
                      "Adapt this model (a file, or 'default' for the built-in one) to the one person of the tracks");
  command->add_flag("-q,--quiet", options->quiet, "No progress or model summary on stderr");
  return [command, options] { return command->parsed() ? run_train(*options) : -1; };
}

}  // namespace vocalip::cli
