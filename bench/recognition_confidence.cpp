// The voice-only recognition confidence (align/recognition_confidence.h) on development inputs: one table, one run.
//
//   recognition_confidence INPUTS.TSV      (bench/run_recognition_confidence.sh makes the inputs and runs it)
//
// INPUTS.TSV: class, language spoken (en, ja, other, none), audio path, a line each. Per class: the measure (the share of
// the sounding frames that the English phone loop over the phone posteriors puts in pauses) offline, over the whole
// recording, as `animate`, `render`, `view`, `batch` and `align` without text judge it, and live, over the first
// kCheckSeconds, as `vocalip stream` judges it; its least, median and largest value and how many inputs it warns on
// (above kUnsurePauseShare). The measure does not depend on --lang (the loop runs over the same posteriors for either),
// so each row holds for --lang en and --lang ja alike. Beside it, the same share over the phones that are recognised:
// the Japanese phone classes' (japanese_phone_decoder.h, `--lang ja`) and PocketSphinx's (phone_recognition.h, English
// `align`), which tell music from speech less well; the Japanese classes' phonotactic cost, minus the log class bigram
// probability per class entered on their best path, the clue to English speech under --lang ja that was found (too
// weak to warn on), and how many inputs it puts above real Japanese speech's ("japanese-speech") largest; and how many inputs are
// narrow band (phone_recognition.h).
#include "align/recognition_confidence.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "align/japanese_phone_decoder.h"
#include "align/phone_loop.h"
#include "align/phone_posteriors.h"
#include "align/phone_recognition.h"
#include "audio/audio.h"
#include "core/error.h"

namespace {

using namespace vocalip;

constexpr double kCheckSeconds = 3;  // as src/cli/stream_command.cpp

// Minus the log bigram probability per class entered on the Japanese classes' best path (no classes entered: 0).
double japanese_bigram_cost(const FramePosteriors& posteriors) {
  const JapanesePhoneClasses& model = default_japanese_phone_classes();
  const size_t classes = model.names.size();
  const std::vector<double> scores = japanese_class_scores(posteriors, model);
  JapanesePhoneSearch search(model);
  for (size_t f = 0; f < posteriors.frames(); ++f) search.advance(&scores[f * classes]);
  const std::vector<size_t> path = search.best_path(0, true);
  double cost = 0, entered = 0;
  for (size_t f = 1; f < path.size(); ++f)
    if (path[f] != path[f - 1]) cost -= model.transitions[path[f - 1] * classes + path[f]], entered += 1;
  return entered ? cost / entered : 0;
}

struct Shares {
  std::vector<double> offline, live, japanese, pocketsphinx, bigram;
  int narrow = 0;
};

std::string range(std::vector<double> v) {
  if (v.empty()) return "-";
  std::sort(v.begin(), v.end());
  char text[64];
  std::snprintf(text, sizeof text, "%.2f / %.2f / %.2f", v.front(), v[v.size() / 2], v.back());
  return text;
}

std::string above(const std::vector<double>& v, double threshold) {
  const long n = std::count_if(v.begin(), v.end(), [&](double s) { return s > threshold; });
  char text[32];
  std::snprintf(text, sizeof text, "%ld / %zu", n, v.size());
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s INPUTS.TSV\n", argv[0]);
    return 2;
  }
  std::ifstream list(argv[1]);
  if (!list) {
    std::fprintf(stderr, "%s: cannot read %s\n", argv[0], argv[1]);
    return 1;
  }
  PhonePosteriorScorer scorer;
  std::vector<std::string> order;
  std::map<std::string, Shares> classes;
  std::string line;
  while (std::getline(list, line)) {
    std::istringstream fields(line);
    std::string name, spoken, path;
    std::getline(fields, name, '\t');
    std::getline(fields, spoken, '\t');
    std::getline(fields, path);
    const std::string key = name + " (" + spoken + ")";
    if (!classes.count(key)) order.push_back(key);
    Shares& shares = classes[key];
    try {
      const Audio audio = load_audio(path);
      const FramePosteriors posteriors = scorer.score(audio);
      shares.offline.push_back(sound_in_pauses(audio, phone_loop_timeline(posteriors, audio.duration())));
      shares.japanese.push_back(sound_in_pauses(audio, decode_japanese_phones(posteriors, audio.duration())));
      shares.pocketsphinx.push_back(sound_in_pauses(audio, recognise_phones(audio)));
      shares.bigram.push_back(japanese_bigram_cost(posteriors));
      Audio first = audio;
      first.samples.resize(std::min(first.samples.size(), size_t(kCheckSeconds * kAlignSampleRate)));
      shares.live.push_back(sound_in_pauses(first, phone_loop_timeline(scorer.score(first), first.duration())));
      shares.narrow += narrow_band(audio);
    } catch (const Error& e) {
      std::fprintf(stderr, "%s: %s\n", path.c_str(), e.what());
      return 1;
    }
  }
  std::printf(
      "Share of the sound in the English phone loop's pauses (least / median / largest; warned above %.2f), offline (the "
      "whole recording) and live (its first %.0f s); the same --lang en and --lang ja\n\n",
      kUnsurePauseShare, kCheckSeconds);
  std::printf(
      "| input (language spoken) | n | offline | warned | live | warned | Japanese classes' pauses | PocketSphinx's pauses | "
      "Japanese bigram cost | above real Japanese's largest | narrow band |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  const std::vector<double>& japanese = classes["japanese-speech (ja)"].bigram;
  const double japanese_largest = japanese.empty() ? 0 : *std::max_element(japanese.begin(), japanese.end());
  for (const std::string& key : order) {
    const Shares& s = classes[key];
    std::printf("| %s | %zu | %s | %s | %s | %s | %s | %s | %s | %s | %d |\n", key.c_str(), s.offline.size(),
                range(s.offline).c_str(), above(s.offline, kUnsurePauseShare).c_str(), range(s.live).c_str(),
                above(s.live, kUnsurePauseShare).c_str(), range(s.japanese).c_str(), range(s.pocketsphinx).c_str(),
                range(s.bigram).c_str(), above(s.bigram, japanese_largest).c_str(), s.narrow);
  }
  return 0;
}
