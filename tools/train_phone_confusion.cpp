// Counts a phone recogniser's confusions and writes them as data/recognition/*_confusion.tsv
// (scripts/train_phone_confusion.sh runs this): each utterance's audio is recognised without its text
// (align/voice_only_phones.h, as `vocalip align AUDIO` does) and force-aligned with it; every recognised segment
// counts the aligned phone at its middle. Deterministic.
//
//   train_phone_confusion GRID_DIR OUTPUT                 English: the GRID training split, as the default model's
//                                                         training aligns it
//   train_phone_confusion --japanese JA_SPEECH_DIR OUTPUT Japanese: every utterance of the folder
//                                                         (training/japanese_speech.h), its transcript aligned
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <string>

#include "align/voice_only_phones.h"
#include "audio/audio.h"
#include "core/error.h"
#include "text/japanese.h"
#include "training/grid_training.h"
#include "training/japanese_speech.h"
#include "training/phone_confusion_counts.h"

namespace {
using namespace vocalip;

// English: the GRID training split's utterances whose forced alignment is confident.
size_t count_english(const std::filesystem::path& grid, PhoneConfusionCounts& counts) {
  AlignedGridCorpus corpus = align_grid_corpus(grid, GridSplit::Training);
  size_t used = 0;
  PhonePosteriorScorer scorer;
  for (const TrainingUtterance& u : corpus.utterances) {
    if (u.timeline.low_confidence) continue;
    const Audio audio = load_audio(grid / u.speaker / "audio" / (u.id + ".flac"));
    count_phone_confusion(voice_only_phones(audio, Language::English, false, {}, &scorer).timeline, u.timeline, counts);
    if (++used % 100 == 0) std::cerr << "recognised " << used << " utterances\n";
  }
  return used;
}

// Japanese: real speech is scarce, so every utterance counts (the recogniser's classes have learnt from these
// too, so the counts understate its confusions on voices it has not heard: the lips hedge less than they might).
size_t count_japanese(const std::filesystem::path& dir, PhoneConfusionCounts& counts) {
  const std::vector<std::filesystem::path> files = japanese_speech_files(dir);
  if (files.empty()) throw Error(dir.string() + ": no .flac with its .txt");
  JapaneseFrontEnd front_end;
  Aligner aligner;
  PhonePosteriorScorer scorer;
  for (const std::filesystem::path& file : files) {
    const JapaneseSpeech speech = load_japanese_speech(file, front_end, aligner);
    count_phone_confusion(voice_only_phones(speech.audio, Language::Japanese, false, {}, &scorer).timeline, speech.aligned,
                          counts);
  }
  return files.size();
}

}  // namespace

int main(int argc, char** argv) {
  const bool japanese = argc == 4 && std::strcmp(argv[1], "--japanese") == 0;
  if (argc != 3 && !japanese) {
    std::cerr << "usage: train_phone_confusion GRID_DIR OUTPUT | train_phone_confusion --japanese JA_SPEECH_DIR OUTPUT\n";
    return 2;
  }
  try {
    const std::filesystem::path corpus = argv[argc - 2];
    PhoneConfusionCounts counts;
    const size_t used = japanese ? count_japanese(corpus, counts) : count_english(corpus, counts);
    const std::string comment =
        japanese
            ? "What the Japanese phone recogniser's phones stand for (synth/phone_confusion.h): made by\n"
              "scripts/train_phone_confusion.sh from the real Japanese speech of ja-speech (" +
                  std::to_string(used) +
                  " utterances, each force-aligned with its transcript):\n"
                  "each segment recognised from the audio alone counts the force-aligned phone at its middle."
            : "What the phone recogniser's phones stand for (synth/phone_confusion.h): made by scripts/train_phone_confusion.sh\n"
              "from the GRID training split (" +
                  std::to_string(used) +
                  " utterances whose forced alignment is confident):\n"
                  "each segment recognised from the audio alone counts the force-aligned phone at its middle.";
    const std::string text = phone_confusion_tsv(counts, comment);
    std::ofstream out(argv[argc - 1], std::ios::binary);
    out << text;
    if (!out.flush()) throw Error(std::string("cannot write ") + argv[argc - 1]);
    std::printf("%zu utterances, %zu recognised phones; written to %s\n", used, counts.size(), argv[argc - 1]);
  } catch (const Error& e) {
    std::cerr << "train_phone_confusion: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
