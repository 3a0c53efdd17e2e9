// Learns the lip regression on phone posteriors (synth/lip_regression.h) from the GRID training split and writes
// data/recognition/en_lip_regression.tsv (scripts/train_lip_regression.sh runs this): each training utterance's
// audio scored into frame-level phone posteriors (align/phone_posteriors.h, as `vocalip animate AUDIO` does), its
// measured lips normalised with its speaker's neutral and range as the default model's training finds them (a
// model is trained from the same forced alignments for that), then one ridge solve (training/lip_regression_training.h).
// --live: the live regression (data/recognition/en_lip_regression_live.tsv) instead, on the posteriors as a live stream
// scores them (align/live_phone_posteriors.h), its taps reaching ahead only kLiveRegressionAheadFrames. Deterministic.
//
//   train_lip_regression [--live] GRID_DIR OUTPUT
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>

#include "align/live_phone_posteriors.h"
#include "align/phone_posteriors.h"
#include "audio/audio.h"
#include "core/error.h"
#include "training/grid_training.h"
#include "training/lip_regression_training.h"

int main(int argc, char** argv) {
  const bool live = argc == 4 && std::string(argv[1]) == "--live";
  if (argc != 3 && !live) {
    std::cerr << "usage: train_lip_regression [--live] GRID_DIR OUTPUT\n";
    return 2;
  }
  try {
    using namespace vocalip;
    const std::filesystem::path grid = argv[live ? 2 : 1];
    const char* output = argv[live ? 3 : 2];
    const AlignedGridCorpus corpus = align_grid_corpus(grid, GridSplit::Training);
    const UnitModel model = train_model(corpus.utterances);
    std::map<std::string, const SpeakerModel*> speakers;
    for (const SpeakerModel& s : model.speakers) speakers[s.name] = &s;
    PhonePosteriorScorer scorer;
    LivePhonePosteriors live_scorer;
    std::optional<LipRegressionSums> sums;
    size_t used = 0;
    for (const TrainingUtterance& u : corpus.utterances) {
      if (u.timeline.low_confidence || !speakers.count(u.speaker)) continue;
      const Audio audio = load_audio(grid / u.speaker / "audio" / (u.id + ".flac"));
      const FramePosteriors posteriors = live ? live_scorer.score(audio) : scorer.score(audio);
      if (!sums)
        sums.emplace(live ? lip_regression_layout(posteriors.classes, kRegressionReachFrames, kRegressionStepFrames,
                                                  kLiveRegressionAheadFrames)
                          : lip_regression_layout(posteriors.classes));
      sums->add(u, *speakers.at(u.speaker), posteriors);
      if (++used % 100 == 0) std::cerr << "scored " << used << " utterances\n";
    }
    if (!sums) throw Error("no confident utterance to learn from in " + grid.string());
    const std::string comment =
        std::string(
            live ? "Live lips from live phone posteriors (synth/lip_regression.h, align/live_phone_posteriors.h): made by\n"
                 : "Lips from phone posteriors (synth/lip_regression.h): made by ") +
        "scripts/train_lip_regression.sh from the GRID\ntraining split (" + std::to_string(used) +
        " utterances whose forced alignment is confident, " + std::to_string(long(sums->frames())) +
        " lip frames): ridge regression of the measured lips in model units,\n"
        "and of whether the forced alignment has a p/b/m there, on the frame-level phone posteriors around them\n" +
        (live ? "(training/lip_regression_training.h), the taps reaching ahead only as far as a live stream's posteriors do."
              : "(training/lip_regression_training.h).");
    std::ofstream out(output, std::ios::binary);
    out << lip_regression_tsv(sums->solve(kRegressionRidge), comment);
    if (!out.flush()) throw Error(std::string("cannot write ") + output);
    std::printf("%zu utterances, %.0f lip frames; written to %s\n", used, sums->frames(), output);
  } catch (const vocalip::Error& e) {
    std::cerr << "train_lip_regression: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
