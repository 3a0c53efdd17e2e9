// Counts the phone recogniser's confusions on the GRID training split and writes data/recognition/en_confusion.tsv
// (scripts/train_phone_confusion.sh runs this): each training utterance's audio is recognised without its text
// (align/voice_only_phones.h, as `vocalip align AUDIO` does) and force-aligned with it (as the default model's
// training does); every recognised segment counts the aligned phone at its middle. Deterministic.
//
//   train_phone_confusion GRID_DIR OUTPUT
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "align/voice_only_phones.h"
#include "audio/audio.h"
#include "core/error.h"
#include "training/grid_training.h"
#include "training/phone_confusion_counts.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: train_phone_confusion GRID_DIR OUTPUT\n";
    return 2;
  }
  try {
    const std::filesystem::path grid = argv[1];
    vocalip::AlignedGridCorpus corpus = vocalip::align_grid_corpus(grid, vocalip::GridSplit::Training);
    vocalip::PhoneConfusionCounts counts;
    size_t used = 0;
    vocalip::PhonePosteriorScorer scorer;
    for (const vocalip::TrainingUtterance& u : corpus.utterances) {
      if (u.timeline.low_confidence) continue;
      const vocalip::Audio audio = vocalip::load_audio(grid / u.speaker / "audio" / (u.id + ".flac"));
      const vocalip::Timeline recognised = vocalip::voice_only_phones(audio, vocalip::Language::English, false, {}, &scorer).timeline;
      vocalip::count_phone_confusion(recognised, u.timeline, counts);
      if (++used % 100 == 0) std::cerr << "recognised " << used << " utterances\n";
    }
    const std::string comment =
        "What the phone recogniser's phones stand for (synth/phone_confusion.h): made by scripts/train_phone_confusion.sh\n"
        "from the GRID training split (" +
        std::to_string(used) +
        " utterances whose forced alignment is confident):\n"
        "each segment recognised from the audio alone counts the force-aligned phone at its middle.";
    const std::string text = vocalip::phone_confusion_tsv(counts, comment);
    std::ofstream out(argv[2], std::ios::binary);
    out << text;
    if (!out.flush()) throw vocalip::Error(std::string("cannot write ") + argv[2]);
    std::printf("%zu utterances, %zu recognised phones; written to %s\n", used, counts.size(), argv[2]);
  } catch (const vocalip::Error& e) {
    std::cerr << "train_phone_confusion: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
