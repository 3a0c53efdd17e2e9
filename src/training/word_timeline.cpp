#include "training/word_timeline.h"

#include <map>
#include <string_view>

#include "core/error.h"
#include "phones/phone_set.h"

namespace vocalip {
namespace {

// Typical durations of the English acoustic phones in read speech, seconds (rounded means of the TIMIT
// training set). Only the ratios matter: they decide how a word's span is shared among its phones.
// Phones of other languages use the sum over their acoustic phones (data/phones/<lang>.tsv).
const std::map<std::string, double, std::less<>>& typical_duration() {
  static const std::map<std::string, double, std::less<>> table = {
      {"AA", 0.115}, {"AE", 0.125}, {"AH", 0.070}, {"AO", 0.120}, {"AW", 0.150}, {"AY", 0.140}, {"EH", 0.090},
      {"ER", 0.105}, {"EY", 0.125}, {"IH", 0.075}, {"IY", 0.095}, {"OW", 0.125}, {"OY", 0.160}, {"UH", 0.070},
      {"UW", 0.100}, {"B", 0.065},  {"P", 0.080},  {"M", 0.065},  {"F", 0.095},  {"V", 0.060},  {"W", 0.060},
      {"SH", 0.115}, {"ZH", 0.080}, {"CH", 0.090}, {"JH", 0.080}, {"T", 0.075},  {"D", 0.055},  {"N", 0.055},
      {"S", 0.110},  {"Z", 0.080},  {"L", 0.060},  {"R", 0.060},  {"TH", 0.080}, {"DH", 0.040}, {"Y", 0.055},
      {"K", 0.080},  {"G", 0.060},  {"NG", 0.065}, {"HH", 0.065}, {"SIL", 0.100}};
  return table;
}

double duration_weight(const PhoneInfo& phone) {
  double sum = 0;
  for (const std::string& acoustic : phone.acoustic) {
    auto it = typical_duration().find(acoustic);
    sum += it == typical_duration().end() ? 0.08 : it->second;
  }
  return sum;
}

void append_pause(Timeline& timeline, double start, double end) {
  if (!timeline.segments.empty() && timeline.segments.back().phone == kPause) {
    timeline.segments.back().end = end;
    return;
  }
  timeline.segments.push_back({start, end, kPause, ""});
}

}  // namespace

Timeline timeline_from_word_alignment(const std::vector<TimedWord>& words, Language language) {
  const PhoneSet& set = phone_set(language);
  Timeline timeline;
  timeline.language = language;
  double previous_end = 0;
  for (const TimedWord& word : words) {
    if (!(word.end > word.start)) throw Error("word '" + word.text + "' has an empty or negative time span");
    if (word.start < previous_end - 1e-9)
      throw Error("word '" + word.text + "' at " + std::to_string(word.start) + " s overlaps the previous word; words must be sorted");
    if (word.start > previous_end + 1e-9) append_pause(timeline, previous_end, word.start);
    previous_end = word.end;
    if (word.phones.empty()) {
      append_pause(timeline, word.start, word.end);
      continue;
    }
    std::vector<double> weights;
    double total = 0;
    for (const std::string& phone : word.phones) total += weights.emplace_back(duration_weight(set.at(phone)));
    double t = word.start;
    for (size_t i = 0; i < word.phones.size(); ++i) {
      double end = i + 1 == word.phones.size() ? word.end : t + (word.end - word.start) * weights[i] / total;
      timeline.segments.push_back({t, end, word.phones[i], word.text});
      t = end;
    }
  }
  return timeline;
}

}  // namespace vocalip
