// Learns the Japanese phone classes (align/japanese_phone_classes.h) and writes data/recognition/ja_phone_classes.tsv
// (scripts/train_ja_phone_classes.sh runs this): Open JTalk speaks JSUT's sentences, written back as katakana
// (scripts/jsut_katakana.py), each at its own speed, pitch and all-pass constant (a spread of voices from its one
// speaker, NIT ATR503 M001); the speech is scored into English phone posteriors as `vocalip animate` does, and each
// 10 ms frame, labelled with Open JTalk's own phone timing, trains the classes (training/japanese_class_training.h).
// The speech is made in a temporary folder and deleted. Every tenth spoken sentence is held out of training.
// With --grid, real voices join the covariance within the classes (not the class means, not the phonotactics): GRID's
// English speakers, forced-aligned, each English phone read as the Japanese phone it is heard as (english_as_japanese).
// Deterministic: the same sentences give the same bytes.
//
//   train_ja_phone_classes KATAKANA_TSV OUTPUT [--every N] [--cache DIR] [--evaluate] [--reach N --step N --floor X --ridge X]
//                          [--grid DIR [--grid-weight W] [--grid-cache DIR]] [--real DIR [--real-weight W] [--leave-out NAME]]
//
// --every N: speak every Nth sentence only. --cache DIR: keep each sentence's posteriors and labels there and read
// them back next time (for trying parameters). --evaluate: decode the held-out sentences with a grid of decoder
// parameters and print how often the class and the vowel agree with the labels. --reach, --step, --floor, --ridge: another
// window, floor or covariance ridge (training/japanese_class_training.h), to try. --grid DIR: every utterance of the
// GRID folder (../shared/data/grid; never grid-eval), each frame weighing W (default kJapaneseClassGridWeight) against
// a synthetic one; --grid-cache DIR keeps their posteriors and aligned labels as --cache does. --real DIR: every .flac
// with its .txt under DIR (../shared/data/ja-speech; never ja-eval), forced-aligned, each frame weighing W (default
// kJapaneseClassRealWeight) in the class means and the covariance; --leave-out NAME skips the folder NAME, so that a
// table can be measured on utterances it did not learn from (bench/japanese_voice_only --classes-by-folder).
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "align/japanese_phone_decoder.h"
#include "align/phone_posteriors.h"
#include "audio/audio.h"
#include "core/error.h"
#include "core/tsv.h"
#include "text/japanese.h"
#include "timing/open_jtalk.h"
#include "training/grid_corpus.h"
#include "training/japanese_class_training.h"
#include "training/japanese_speech.h"

namespace {

using namespace vocalip;

struct Sentence {
  std::string id, text;
};

std::vector<Sentence> read_sentences(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read " + path.string());
  std::vector<Sentence> out;
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    const size_t tab = line.find('\t');
    if (tab == std::string::npos) throw Error(path.string() + " line " + std::to_string(line_number) + ": no tab");
    out.push_back({line.substr(0, tab), line.substr(tab + 1)});
  }
  return out;
}

// A voice for sentence i: speed 0.85-1.2, pitch -2..+8 semitones, all-pass 0.50-0.62 (the voice's own is 0.55), each
// cycling at its own period so that they combine.
std::vector<std::string> voice_of(size_t i) {
  char speed[16], pitch[16], alpha[16];
  std::snprintf(speed, sizeof speed, "%.2f", 0.85 + 0.05 * double(i % 8));
  std::snprintf(pitch, sizeof pitch, "%d", -2 + int(i % 11));
  std::snprintf(alpha, sizeof alpha, "%.2f", 0.50 + 0.02 * double(i % 7));
  return {"-r", speed, "-fm", pitch, "-a", alpha};
}

struct Spoken {
  FramePosteriors posteriors;
  Timeline labels;
};

// The posteriors and labels as plain text (the cache).
void save(const Spoken& s, const std::filesystem::path& path) {
  std::ofstream out(path.string() + ".tmp", std::ios::binary);
  out.precision(9);
  out << s.posteriors.first_frame_time << " " << s.posteriors.frame_seconds << " " << s.posteriors.classes.size();
  for (const std::string& c : s.posteriors.classes) out << " " << c;
  out << "\n" << s.posteriors.values.size();
  for (float v : s.posteriors.values) out << " " << v;
  out << "\n" << s.labels.segments.size();
  for (const PhoneSegment& seg : s.labels.segments) out << " " << seg.start << " " << seg.end << " " << seg.phone;
  out << "\n";
  out.close();
  std::filesystem::rename(path.string() + ".tmp", path);
}

Spoken load(const std::filesystem::path& path) {
  std::ifstream in(path);
  Spoken s;
  size_t n = 0;
  in >> s.posteriors.first_frame_time >> s.posteriors.frame_seconds >> n;
  s.posteriors.classes.resize(n);
  for (std::string& c : s.posteriors.classes) in >> c;
  in >> n;
  s.posteriors.values.resize(n);
  for (float& v : s.posteriors.values) in >> v;
  in >> n;
  s.labels.segments.resize(n);
  for (PhoneSegment& seg : s.labels.segments) in >> seg.start >> seg.end >> seg.phone;
  if (!in) throw Error("cannot read the cached " + path.string() + "; delete it");
  return s;
}

Spoken speak(const Sentence& sentence, size_t index, PhonePosteriorScorer& scorer, const std::filesystem::path& folder) {
  OpenJTalkOptions options;
  options.arguments = voice_of(index);
  const std::filesystem::path wav = folder / "speech.wav";
  SynthesisedSpeech speech = open_jtalk_speak(sentence.text, wav, options);
  Spoken s{scorer.score(load_audio(wav)), std::move(speech.labels)};
  std::filesystem::remove(wav);
  return s;
}

// One GRID utterance's posteriors and forced-aligned English phones, as Japanese phones (english_as_japanese).
Spoken grid_spoken(const std::filesystem::path& grid, const GridUtteranceId& u, PhonePosteriorScorer& scorer, Aligner& aligner) {
  try {
    const Audio audio = load_audio(grid / u.speaker / "audio" / (u.id + ".flac"));
    return {scorer.score(audio), english_as_japanese(aligner.align(audio, grid_transcript(u.transcript)))};
  } catch (const Error& e) {
    throw Error("GRID " + u.speaker + "/" + u.id + ": " + e.what());
  }
}

// Every GRID utterance (its training and validation sentences; grid-eval is never read), each frame weighing weight.
JapaneseClassSums grid_sums(const std::filesystem::path& grid, double weight, const std::filesystem::path& cache,
                            PhonePosteriorScorer& scorer, const JapanesePhoneClasses& layout, size_t& utterances) {
  JapaneseClassSums sums(layout);
  std::optional<Aligner> aligner;
  std::vector<GridUtteranceId> ids = grid_utterances(grid, GridSplit::Training);
  for (GridUtteranceId& u : grid_utterances(grid, GridSplit::ValidationSentences)) ids.push_back(std::move(u));
  utterances = ids.size();
  for (const GridUtteranceId& u : ids) {
    const std::filesystem::path cached = cache.empty() ? "" : cache / ("grid_" + u.speaker + "_" + u.id + ".txt");
    Spoken s;
    if (!cached.empty() && std::filesystem::exists(cached)) {
      s = load(cached);
    } else {
      if (!aligner) aligner.emplace();
      s = grid_spoken(grid, u, scorer, *aligner);
      if (!cached.empty()) save(s, cached);
    }
    sums.add(s.posteriors, s.labels, weight, false);
  }
  return sums;
}

// The real Japanese utterances under dir (each .flac with its transcript .txt beside it; a folder named leave_out
// skipped), sorted, forced-aligned, each frame weighing weight in the class means and the covariance.
size_t add_real(const std::filesystem::path& dir, const std::string& leave_out, double weight, PhonePosteriorScorer& scorer,
                JapaneseClassSums& sums) {
  if (!std::filesystem::is_directory(dir)) throw Error("--real " + dir.string() + ": not a folder");
  std::vector<std::filesystem::path> files;
  size_t left_out = 0;
  for (const std::filesystem::path& p : japanese_speech_files(dir)) {
    if (p.parent_path().filename() == leave_out)
      ++left_out;
    else
      files.push_back(p);
  }
  // A misspelt folder would silently measure on utterances the table learnt from.
  if (!leave_out.empty() && left_out == 0)
    throw Error("--leave-out " + leave_out + ": no utterance of that folder in " + dir.string());
  if (files.empty()) throw Error("--real " + dir.string() + ": no .flac with its .txt to learn from");
  JapaneseFrontEnd front_end;
  Aligner aligner;
  for (const std::filesystem::path& file : files) {
    const JapaneseSpeech speech = load_japanese_speech(file, front_end, aligner);
    sums.add(scorer.score(speech.audio), speech.aligned, weight, false);
  }
  return files.size();
}

bool is_vowel(const std::string& name) { return name.size() == 1 && std::strchr("aiueoIU", name[0]); }
char vowel_of(const std::string& name) { return char(std::tolower(name[0])); }

void evaluate(const std::vector<Spoken>& held_out, const JapanesePhoneClasses& model) {
  std::printf(
      "held out: %zu sentences\n| scale | language weight | entry cost | minimum frames | class agrees | vowel frames: vowel "
      "agrees |\n|---|---|---|---|---|---|\n",
      held_out.size());
  for (double scale : {0.05, 0.1, 0.2, 0.4, 1.0})
    for (double weight : {0.0, 1.0, 2.0})
      for (double entry : {0.0, 2.0})
        for (int minimum : {2, 3, 4}) {
          JapaneseDecoderOptions options{scale, weight, entry, minimum};
          size_t frames = 0, agree = 0, vowels = 0, vowel_agree = 0;
          for (const Spoken& s : held_out) {
            const Timeline decoded = decode_japanese_phones(s.posteriors, s.labels.segments.back().end, model, options);
            const std::vector<int> truth = japanese_frame_classes(s.posteriors, s.labels, model);
            JapanesePhoneClasses as_phones = model;
            as_phones.names = model.phones;  // the decoded timeline holds phones
            const std::vector<int> got = japanese_frame_classes(s.posteriors, decoded, as_phones);
            for (size_t f = 0; f < truth.size(); ++f) {
              if (truth[size_t(f)] < 0) continue;
              ++frames;
              agree += got[f] == truth[f];
              const std::string& t = model.names[size_t(truth[f])];
              if (!is_vowel(t)) continue;
              ++vowels;
              vowel_agree +=
                  got[f] >= 0 && is_vowel(model.names[size_t(got[f])]) && vowel_of(model.names[size_t(got[f])]) == vowel_of(t);
            }
          }
          std::printf("| %.2f | %.1f | %.1f | %d | %.1f %% | %.1f %% |\n", scale, weight, entry, minimum,
                      100.0 * double(agree) / double(frames), 100.0 * double(vowel_agree) / double(vowels));
        }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: train_ja_phone_classes KATAKANA_TSV OUTPUT [--every N] [--cache DIR] [--evaluate] [--reach N] [--step "
                 "N] [--floor X] [--ridge X] [--grid DIR [--grid-weight W] [--grid-cache DIR]] [--real DIR [--real-weight W] "
                 "[--leave-out NAME]]\n";
    return 2;
  }
  try {
    size_t every = 1;
    std::filesystem::path cache, grid, grid_cache;
    double grid_weight = kJapaneseClassGridWeight, real_weight = kJapaneseClassRealWeight;
    std::filesystem::path real;
    std::string leave_out;
    bool evaluating = false;
    int reach = kJapaneseClassReachFrames, step = kJapaneseClassStepFrames;
    double floor = kJapaneseClassFloor, ridge = kJapaneseClassRidge;
    for (int i = 3; i < argc; ++i) {
      if (std::strcmp(argv[i], "--every") == 0 && i + 1 < argc)
        every = size_t(std::max(1, std::atoi(argv[++i])));
      else if (std::strcmp(argv[i], "--cache") == 0 && i + 1 < argc)
        cache = argv[++i];
      else if (std::strcmp(argv[i], "--grid") == 0 && i + 1 < argc)
        grid = argv[++i];
      else if (std::strcmp(argv[i], "--grid-weight") == 0 && i + 1 < argc)
        grid_weight = std::atof(argv[++i]);  // 0 or less: refused below
      else if (std::strcmp(argv[i], "--real") == 0 && i + 1 < argc)
        real = argv[++i];
      else if (std::strcmp(argv[i], "--real-weight") == 0 && i + 1 < argc)
        real_weight = std::atof(argv[++i]);
      else if (std::strcmp(argv[i], "--leave-out") == 0 && i + 1 < argc)
        leave_out = argv[++i];
      else if (std::strcmp(argv[i], "--grid-cache") == 0 && i + 1 < argc)
        grid_cache = argv[++i];
      else if (std::strcmp(argv[i], "--evaluate") == 0)
        evaluating = true;
      else if (std::strcmp(argv[i], "--reach") == 0 && i + 1 < argc)
        reach = std::atoi(argv[++i]);
      else if (std::strcmp(argv[i], "--step") == 0 && i + 1 < argc)
        step = std::max(1, std::atoi(argv[++i]));
      else if (std::strcmp(argv[i], "--floor") == 0 && i + 1 < argc)
        floor = std::atof(argv[++i]);
      else if (std::strcmp(argv[i], "--ridge") == 0 && i + 1 < argc)
        ridge = std::atof(argv[++i]);
      else
        throw Error(std::string("unknown option ") + argv[i]);
    }
    if (!(grid_weight > 0) || !(real_weight > 0)) throw Error("--grid-weight and --real-weight must be numbers above 0");
    const std::vector<Sentence> sentences = read_sentences(argv[1]);
    char pattern[] = "/tmp/vocalip-ja-classes-XXXXXX";
    if (!mkdtemp(pattern)) throw Error("cannot make a temporary folder in /tmp");
    const std::filesystem::path folder = pattern;
    if (!cache.empty()) std::filesystem::create_directories(cache);
    PhonePosteriorScorer scorer;
    std::vector<Spoken> held_out;
    std::optional<JapaneseClassSums> sums;
    size_t spoken = 0, trained = 0;
    for (size_t i = 0; i < sentences.size(); i += every, ++spoken) {
      const std::filesystem::path cached = cache.empty() ? "" : cache / (sentences[i].id + ".txt");
      Spoken s;
      if (!cached.empty() && std::filesystem::exists(cached)) {
        s = load(cached);
      } else {
        s = speak(sentences[i], i, scorer, folder);
        if (!cached.empty()) save(s, cached);
      }
      if (spoken % 10 == 9) {
        if (evaluating) held_out.push_back(std::move(s));
        continue;
      }
      if (!sums) sums.emplace(japanese_class_layout(s.posteriors.classes, reach, step, floor));
      sums->add(s.posteriors, s.labels);
      if (++trained % 200 == 0) std::cerr << "trained on " << trained << " sentences\n";
    }
    std::filesystem::remove_all(folder);
    if (!sums) throw Error("no sentence to learn from in " + std::string(argv[1]));
    const double synthetic_frames = sums->frames();
    const size_t real_utterances = real.empty() ? 0 : add_real(real, leave_out, real_weight, scorer, *sums);
    std::optional<JapaneseClassSums> spread;
    size_t spread_utterances = 0;
    if (!grid.empty()) {
      if (!grid_cache.empty()) std::filesystem::create_directories(grid_cache);
      spread = grid_sums(grid, grid_weight, grid_cache, scorer, sums->layout(), spread_utterances);
    }
    const JapanesePhoneClasses model = sums->solve(ridge, spread ? &*spread : nullptr);
    if (evaluating) evaluate(held_out, model);
    const std::string comment =
        "Japanese phone classes through the English phone posteriors (align/japanese_phone_classes.h): made by\n"
        "scripts/train_ja_phone_classes.sh from " +
        std::to_string(trained) +
        " of JSUT's sentences spoken by Open JTalk (nitech_jp_atr503_m001 at varied speed, pitch and all-pass; " +
        std::to_string(long(synthetic_frames)) +
        " frames):\n"
        "linear discriminant analysis of each labelled frame's features, and the class bigram of Open JTalk's labels\n"
        "(training/japanese_class_training.h)." +
        (real_utterances ? "\nAlso " + std::to_string(real_utterances) +
                               " real Japanese utterances (ja-speech: Common Voice, LibriVox, FLEURS), forced-aligned to their "
                               "transcripts (" +
                               std::to_string(long((sums->frames() - synthetic_frames) / real_weight)) +
                               " frames, each weighing " + tsv_number_text(real_weight) + ")."
                         : std::string()) +
        (spread ? "\nThe covariance within the classes also from " + std::to_string(spread_utterances) +
                      " GRID utterances of real English speakers, forced-aligned, read as Japanese phones (" +
                      std::to_string(long(spread->frames() / grid_weight)) + " frames, each weighing " +
                      tsv_number_text(grid_weight) + ")."
                : std::string());
    std::ofstream out(argv[2], std::ios::binary);
    out << japanese_phone_classes_tsv(model, comment);
    if (!out.flush()) throw Error(std::string("cannot write ") + argv[2]);
    std::printf("%zu sentences, %zu real utterances; written to %s\n", trained, real_utterances, argv[2]);
  } catch (const vocalip::Error& e) {
    std::cerr << "train_ja_phone_classes: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
