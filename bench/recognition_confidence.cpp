// The voice-only recognition confidence (align/recognition_confidence.h) on development inputs: one table, one run.
//
//   recognition_confidence INPUTS.TSV JSUT_LABELS.TSV   (bench/run_recognition_confidence.sh makes them and runs it)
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
// Then the language check that was looked for (issue 12: speech in another language than --lang), over the speech
// only: measures that might tell English from Japanese speech, as the English loop hears it; the least / median /
// largest per class, and how much of the English speech lies within real Japanese speech's range. Rhythm: the share of
// the loop's speech time in vowels (Japanese is mora-timed, its syllables open); phonotactics: the share of the loop's
// consonant runs that are clusters of two or more (Japanese has almost none), and the mean log probability per phone of
// the loop's phone string under a Japanese phone bigram, JSUT's 5,000 sentences (JSUT_LABELS: ../shared/data/
// jsut-label-monophone) written in the loop's phones; the two languages' models' fit, minus the log posterior per
// speech frame of the English loop's phone less that of the Japanese classes' best path. None separates the languages
// (docs/voice-only.md), so nothing warns of them.
#include "align/recognition_confidence.h"

#include <algorithm>
#include <cmath>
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
#include "phones/phone_set.h"

namespace {

using namespace vocalip;

constexpr double kCheckSeconds = 3;  // as src/cli/stream_command.cpp

// Frames whose pause classes (silence and the noise models) have less than half the posterior: speech.
std::vector<bool> speech_frames(const FramePosteriors& posteriors) {
  std::vector<bool> speech(posteriors.frames());
  for (size_t f = 0; f < speech.size(); ++f) {
    double pause = 0;
    for (size_t c = 0; c < posteriors.classes.size(); ++c)
      if (is_pause_class(posteriors.classes[c])) pause += posteriors.frame(f)[c];
    speech[f] = pause < 0.5;
  }
  return speech;
}

// The Japanese classes' best path: minus the log bigram probability per class entered on it (no classes entered: 0),
// and minus the log posterior of its class per speech frame (the softmax of the decoder's scaled class scores).
struct JapanesePath {
  double bigram_cost = 0, misfit = 0;
};
JapanesePath japanese_path(const FramePosteriors& posteriors, const std::vector<bool>& speech) {
  const JapanesePhoneClasses& model = default_japanese_phone_classes();
  const size_t classes = model.names.size();
  const double scale = JapaneseDecoderOptions{}.score_scale;
  const std::vector<double> scores = japanese_class_scores(posteriors, model);
  JapanesePhoneSearch search(model);
  for (size_t f = 0; f < posteriors.frames(); ++f) search.advance(&scores[f * classes]);
  const std::vector<size_t> path = search.best_path(0, true);
  double cost = 0, entered = 0, misfit = 0, frames = 0;
  for (size_t f = 0; f < path.size(); ++f) {
    if (f > 0 && path[f] != path[f - 1]) cost -= model.transitions[path[f - 1] * classes + path[f]], entered += 1;
    if (!speech[f]) continue;
    const double* row = &scores[f * classes];
    const double top = *std::max_element(row, row + classes);
    double sum = 0;
    for (size_t k = 0; k < classes; ++k) sum += std::exp(scale * (row[k] - top));
    misfit += std::log(sum) - scale * (row[path[f]] - top), frames += 1;
  }
  return {entered ? cost / entered : 0, frames ? misfit / frames : 0};
}

// Minus the log posterior of the English loop's phone per speech frame (where it is in a pause, the likeliest pause
// class).
double english_misfit(const FramePosteriors& posteriors, const Timeline& loop, const std::vector<bool>& speech) {
  double misfit = 0, frames = 0;
  size_t segment = 0;
  for (size_t f = 0; f < speech.size(); ++f) {
    const double time = posteriors.first_frame_time + double(f) * posteriors.frame_seconds;
    while (segment + 1 < loop.segments.size() && loop.segments[segment].end <= time) ++segment;
    if (!speech[f]) continue;
    const std::string& phone = loop.segments[segment].phone;
    double p = 0;
    for (size_t c = 0; c < posteriors.classes.size(); ++c)
      if (phone == kPause ? is_pause_class(posteriors.classes[c]) : posteriors.classes[c] == phone)
        p = std::max(p, double(posteriors.frame(f)[c]));
    misfit -= std::log(std::max(p, 1e-30)), frames += 1;
  }
  return frames ? misfit / frames : 0;
}

struct Shares {
  std::vector<double> offline, live, japanese, pocketsphinx, bigram, vowels, clusters, japanese_phonotactics, misfit;
  int narrow = 0;
};

bool is_vowel(const std::string& phone) {
  const PhoneInfo* info = phone_set(Language::English).find(phone);
  return info && info->kind == PhoneKind::Vowel;
}

// Of the loop's speech (its segments other than pauses): the share of the time in vowels, and the share of the
// consonant runs (consonants between vowels or pauses) that hold two or more consonants.
std::pair<double, double> vowel_and_cluster_shares(const Timeline& phones) {
  double vowel_time = 0, speech_time = 0;
  int runs = 0, clusters = 0, run = 0;
  for (const PhoneSegment& s : phones.segments) {
    const bool consonant = s.phone != kPause && !is_vowel(s.phone);
    if (s.phone != kPause) speech_time += s.end - s.start;
    if (is_vowel(s.phone)) vowel_time += s.end - s.start;
    if (consonant) ++run;
    if (!consonant && run) runs += 1, clusters += run >= 2, run = 0;
  }
  if (run) runs += 1, clusters += run >= 2;
  return {speech_time > 0 ? vowel_time / speech_time : 0, runs ? double(clusters) / runs : 0};
}

// A Japanese phone bigram in the English loop's phones: JSUT's phones (Julius' labels) written as the nearest ARPAbet
// phones, a pause as the loop's, neighbouring equal phones one, "<s>" and "</s>" at the sentence ends; add-0.1.
class JapanesePhonotactics {
 public:
  explicit JapanesePhonotactics(const std::string& labels_path) {
    const std::map<std::string, std::vector<std::string>> arpabet = {
        {"a", {"AA"}},       {"i", {"IY"}},      {"u", {"UW"}},      {"e", {"EH"}},      {"o", {"AO"}},      {"N", {"N"}},
        {"cl", {}},          {"k", {"K"}},       {"g", {"G"}},       {"s", {"S"}},       {"sh", {"SH"}},     {"z", {"Z"}},
        {"j", {"JH"}},       {"t", {"T"}},       {"ch", {"CH"}},     {"ts", {"T", "S"}}, {"d", {"D"}},       {"n", {"N"}},
        {"h", {"HH"}},       {"f", {"F"}},       {"b", {"B"}},       {"p", {"P"}},       {"m", {"M"}},       {"y", {"Y"}},
        {"r", {"R"}},        {"w", {"W"}},       {"v", {"V"}},       {"ky", {"K", "Y"}}, {"gy", {"G", "Y"}}, {"ry", {"R", "Y"}},
        {"hy", {"HH", "Y"}}, {"ny", {"N", "Y"}}, {"by", {"B", "Y"}}, {"my", {"M", "Y"}}, {"py", {"P", "Y"}}, {"dy", {"D", "Y"}},
        {"pau", {kPause}}};
    std::ifstream in(labels_path);
    if (!in) throw Error("cannot read " + labels_path);
    std::string line, utterance, last_utterance;
    std::vector<std::string> sentence;
    auto finish = [&] {
      if (!sentence.empty()) count(sentence);
      sentence = {"<s>"};
    };
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream fields(line);
      std::string start, end, phone;
      fields >> utterance >> start >> end >> phone;
      if (utterance != last_utterance) finish(), last_utterance = utterance;
      if (phone == "sil") continue;  // the sentence's ends
      const auto found = arpabet.find(phone);
      if (found == arpabet.end()) throw Error(labels_path + ": no ARPAbet phone for " + phone);
      for (const std::string& p : found->second)
        if (sentence.back() != p) sentence.push_back(p);
    }
    finish();
  }
  // Mean log probability per phone of the loop's phones (the pauses at the ends left out) after "<s>" up to "</s>".
  double per_phone(const Timeline& phones) const {
    std::vector<std::string> sentence = {"<s>"};
    for (const PhoneSegment& s : phones.segments) sentence.push_back(s.phone);
    while (sentence.size() > 1 && sentence.back() == kPause) sentence.pop_back();
    sentence.push_back("</s>");
    if (sentence.size() > 2 && sentence[1] == kPause) sentence.erase(sentence.begin() + 1);
    double sum = 0;
    for (size_t i = 1; i < sentence.size(); ++i) {
      const auto pair = bigrams_.find({sentence[i - 1], sentence[i]});
      const auto from = unigrams_.find(sentence[i - 1]);
      sum += std::log(((pair == bigrams_.end() ? 0 : pair->second) + 0.1) /
                      ((from == unigrams_.end() ? 0 : from->second) + 0.1 * kVocabulary));
    }
    return sum / double(sentence.size() - 1);
  }

 private:
  static constexpr double kVocabulary = 41;  // the loop's 39 phones, its pause and "</s>"
  void count(std::vector<std::string>& sentence) {
    sentence.push_back("</s>");
    for (size_t i = 1; i < sentence.size(); ++i) bigrams_[{sentence[i - 1], sentence[i]}] += 1, unigrams_[sentence[i - 1]] += 1;
  }
  std::map<std::pair<std::string, std::string>, double> bigrams_;
  std::map<std::string, double> unigrams_;
};

std::string range(std::vector<double> v) {
  if (v.empty()) return "-";
  std::sort(v.begin(), v.end());
  char text[64];
  std::snprintf(text, sizeof text, "%.2f / %.2f / %.2f", v.front(), v[v.size() / 2], v.back());
  return text;
}

// How many of `english` lie within [least, largest] of `japanese`, below it and above it.
std::string within(const std::vector<double>& english, const std::vector<double>& japanese) {
  if (japanese.empty()) return "-";
  const auto [least, largest] = std::minmax_element(japanese.begin(), japanese.end());
  const long below = std::count_if(english.begin(), english.end(), [&](double s) { return s < *least; });
  const long over = std::count_if(english.begin(), english.end(), [&](double s) { return s > *largest; });
  char text[64];
  std::snprintf(text, sizeof text, "%ld of %zu (%ld below, %ld above)", long(english.size()) - below - over, english.size(),
                below, over);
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
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s INPUTS.TSV JSUT_LABELS.TSV\n", argv[0]);
    return 2;
  }
  std::ifstream list(argv[1]);
  if (!list) {
    std::fprintf(stderr, "%s: cannot read %s\n", argv[0], argv[1]);
    return 1;
  }
  PhonePosteriorScorer scorer;
  const JapanesePhonotactics japanese_phonotactics(argv[2]);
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
      const Timeline loop = phone_loop_timeline(posteriors, audio.duration());
      shares.offline.push_back(sound_in_pauses(audio, loop));
      const auto [vowels, clusters] = vowel_and_cluster_shares(loop);
      shares.vowels.push_back(vowels);
      shares.clusters.push_back(clusters);
      shares.japanese_phonotactics.push_back(japanese_phonotactics.per_phone(loop));
      shares.japanese.push_back(sound_in_pauses(audio, decode_japanese_phones(posteriors, audio.duration())));
      shares.pocketsphinx.push_back(sound_in_pauses(audio, recognise_phones(audio)));
      const std::vector<bool> speech = speech_frames(posteriors);
      const JapanesePath japanese_best = japanese_path(posteriors, speech);
      shares.bigram.push_back(japanese_best.bigram_cost);
      shares.misfit.push_back(english_misfit(posteriors, loop, speech) - japanese_best.misfit);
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
      "Japanese bigram cost | above real Japanese's largest | narrow band | vowel share | consonant clusters | Japanese "
      "phonotactics | English less Japanese misfit |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  const std::vector<double>& japanese = classes["japanese-speech (ja)"].bigram;
  const double japanese_largest = japanese.empty() ? 0 : *std::max_element(japanese.begin(), japanese.end());
  for (const std::string& key : order) {
    const Shares& s = classes[key];
    std::printf("| %s | %zu | %s | %s | %s | %s | %s | %s | %s | %s | %d | %s | %s | %s | %s |\n", key.c_str(), s.offline.size(),
                range(s.offline).c_str(), above(s.offline, kUnsurePauseShare).c_str(), range(s.live).c_str(),
                above(s.live, kUnsurePauseShare).c_str(), range(s.japanese).c_str(), range(s.pocketsphinx).c_str(),
                range(s.bigram).c_str(), above(s.bigram, japanese_largest).c_str(), s.narrow, range(s.vowels).c_str(),
                range(s.clusters).c_str(), range(s.japanese_phonotactics).c_str(), range(s.misfit).c_str());
  }
  // The language check: the English speech within real Japanese speech's range of each measure (a threshold that
  // warns on any Japanese speech would warn on all of them, or on all beyond it on the other side).
  const Shares& english = classes["english-speech (en)"];
  const Shares& japanese_speech = classes["japanese-speech (ja)"];
  std::printf(
      "\nEnglish speech within real Japanese speech's range: Japanese bigram cost %s, vowel share %s, consonant "
      "clusters %s, Japanese phonotactics %s, English less Japanese misfit %s\n",
      within(english.bigram, japanese_speech.bigram).c_str(), within(english.vowels, japanese_speech.vowels).c_str(),
      within(english.clusters, japanese_speech.clusters).c_str(),
      within(english.japanese_phonotactics, japanese_speech.japanese_phonotactics).c_str(),
      within(english.misfit, japanese_speech.misfit).c_str());
  return 0;
}
