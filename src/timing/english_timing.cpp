#include "timing/english_timing.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>

#include "core/error.h"
#include "core/espeak.h"
#include "phones/phone_set.h"
#include "text/espeak_to_arpabet.h"

namespace vocalip {

namespace {

constexpr std::string_view kEspeakVoice = "en-us";  // the accent of the CMU dictionary the transcript uses
// Leading and trailing silence: a short rest for the mouth, not espeak's long sentence-final pause.
constexpr double kEdgePause = 0.15;
// espeak marks every word boundary of a clause with pauses of a few milliseconds; only a real pause
// (a comma gives about 150 ms) becomes a silence segment.
constexpr double kShortestPause = 0.03;
// A phone shorter than one 10 ms frame cannot be animated.
constexpr double kShortestPhone = 0.01;

// ---- espeak's speech as ARPAbet phones ------------------------------------------------------------------

struct SpokenPhone {
  std::string phone;  // ARPAbet
  double duration = 0;
};

struct SpokenStream {
  std::vector<SpokenPhone> phones;
  std::vector<double> pause_before;  // [k]: seconds of pause before phones[k]; the last entry: after all
};

// espeak's phoneme events -> ARPAbet phones with durations. A mnemonic of two phones ("aI3" -> AY ER) shares
// its time between them; one the table maps to nothing lends its time to the phone before it.
SpokenStream spoken_stream(const espeak::Speech& speech) {
  SpokenStream stream;
  stream.pause_before.push_back(0);
  int previous_word = -1;
  for (size_t k = 0; k < speech.phonemes.size(); ++k) {
    const espeak::PhonemeEvent& event = speech.phonemes[k];
    double end = k + 1 < speech.phonemes.size() ? speech.phonemes[k + 1].start : speech.end;
    double duration = std::max(0.0, end - event.start);
    if (espeak::is_pause(event.mnemonic)) {
      stream.pause_before.back() += duration;
      continue;
    }
    const auto* mapped = arpabet_for_espeak(event.mnemonic);
    if (mapped == nullptr || mapped->empty()) {
      if (!stream.phones.empty()) stream.phones.back().duration += duration;
      continue;
    }
    for (const auto& phone : *mapped) {
      double share = duration / double(mapped->size());
      // "U@ r" says one R: the same phone twice within a word, with no pause between, is one phone.
      bool repeats = !stream.phones.empty() && stream.phones.back().phone == phone &&
                     event.text_position == previous_word && stream.pause_before.back() == 0;
      if (repeats) {
        stream.phones.back().duration += share;
      } else {
        stream.phones.push_back({phone, share});
        stream.pause_before.push_back(0);
      }
    }
    previous_word = event.text_position;
  }
  return stream;
}

// ---- Aligning espeak's phones with the transcript's -----------------------------------------------------

// A phone of the transcript, and the duration it is given.
struct WrittenPhone {
  const PhoneInfo* info = nullptr;
  size_t word = 0;
  double duration = 0;  // 0: espeak said nothing that matches it
};


enum class Step : uint8_t { Match, SkipSpoken, SkipWritten };

constexpr float kGapCost = 1.2f;
// Leaving out an espeak phone costs a little more inside a transcript word than between words, so that
// something espeak says and the transcript lacks ("hundred" in its "nineteen hundred eighty four") is
// left out as a whole, between words, rather than piecemeal inside one.
constexpr float kInsideWordExtraCost = 0.3f;

// 0 for the same phone; a near miss (vowel for vowel, consonant of the same lip group) is cheaper than
// skipping both, a vowel never stands for a consonant.
float substitution_cost(const PhoneInfo& a, const PhoneInfo& b) {
  if (a.name == b.name) return 0;
  if (a.kind != b.kind) return 3 * kGapCost;
  if (a.kind == PhoneKind::Vowel || a.group == b.group) return 1.0f;
  return 1.6f;
}

// Edit-distance alignment of the two phone sequences, within a band around the diagonal so that cost stays
// linear in the length of long texts (the two readings of one text drift apart by a few words at most).
std::vector<Step> align(const std::vector<const PhoneInfo*>& spoken, const std::vector<WrittenPhone>& written) {
  const size_t n = spoken.size();
  const size_t m = written.size();
  auto skip_spoken_cost = [&](size_t j) {  // with j transcript phones consumed
    bool inside_word = j > 0 && j < m && written[j - 1].word == written[j].word;
    return inside_word ? kGapCost + kInsideWordExtraCost : kGapCost;
  };
  const size_t band = 60 + std::max(n, m) / 10;
  const size_t rows = std::max<size_t>(n, 1);
  // Row i spans the diagonal from i to i + 1 (so that consecutive rows always overlap), widened by the band.
  auto lowest = [&](size_t i) { return i * m / rows > band ? i * m / rows - band : 0; };
  auto highest = [&](size_t i) { return std::min(m, ((i + 1) * m + rows - 1) / rows + band); };

  constexpr float kUnreachable = std::numeric_limits<float>::infinity();
  std::vector<size_t> row_start(n + 2, 0);
  for (size_t i = 0; i <= n; ++i) row_start[i + 1] = row_start[i] + (highest(i) - lowest(i) + 1);
  std::vector<Step> back(row_start[n + 1]);
  std::vector<float> previous, current;

  for (size_t i = 0; i <= n; ++i) {
    const size_t lo = lowest(i), hi = highest(i);
    current.assign(hi - lo + 1, kUnreachable);
    auto cost_above = [&](size_t j) {  // cost of cell (i - 1, j)
      if (i == 0 || j < lowest(i - 1) || j > highest(i - 1)) return kUnreachable;
      return previous[j - lowest(i - 1)];
    };
    for (size_t j = lo; j <= hi; ++j) {
      float best = i == 0 && j == 0 ? 0 : kUnreachable;
      Step step = Step::Match;
      auto consider = [&](float cost, Step candidate) {
        if (cost < best) best = cost, step = candidate;
      };
      if (i > 0 && j > 0) consider(cost_above(j - 1) + substitution_cost(*spoken[i - 1], *written[j - 1].info), Step::Match);
      consider(cost_above(j) + skip_spoken_cost(j), Step::SkipSpoken);
      if (j > lo) consider(current[j - 1 - lo] + kGapCost, Step::SkipWritten);
      current[j - lo] = best;
      back[row_start[i] + (j - lo)] = step;
    }
    std::swap(previous, current);
  }

  std::vector<Step> steps;
  for (size_t i = n, j = m; i > 0 || j > 0;) {
    Step step = i == 0 ? Step::SkipWritten : j == 0 ? Step::SkipSpoken : back[row_start[i] + (j - lowest(i))];
    steps.push_back(step);
    if (step != Step::SkipWritten) --i;
    if (step != Step::SkipSpoken) --j;
  }
  std::reverse(steps.begin(), steps.end());
  return steps;
}

// ---- Durations for the transcript's phones --------------------------------------------------------------

// Typical durations in this utterance, for phones espeak did not say: the mean of the same phone, else of
// phones of the same kind, else a textbook value.
class DurationEstimate {
 public:
  explicit DurationEstimate(const std::vector<SpokenPhone>& spoken) {
    for (const SpokenPhone& phone : spoken) {
      add(by_phone_[phone.phone], phone.duration);
      add(by_kind_[phone_set(Language::English).at(phone.phone).kind], phone.duration);
    }
  }
  double of(const PhoneInfo& phone) const {
    if (auto it = by_phone_.find(phone.name); it != by_phone_.end()) return it->second.mean();
    if (auto it = by_kind_.find(phone.kind); it != by_kind_.end()) return it->second.mean();
    return phone.kind == PhoneKind::Vowel ? 0.09 : 0.06;
  }

 private:
  struct Mean {
    double sum = 0;
    int count = 0;
    double mean() const { return sum / count; }
  };
  static void add(Mean& mean, double value) {
    mean.sum += value;
    ++mean.count;
  }
  std::map<std::string, Mean, std::less<>> by_phone_;
  std::map<PhoneKind, Mean> by_kind_;
};

// The word boundary (index of a word's first phone, or the phone count) nearest to phone boundary t.
size_t nearest_word_boundary(const std::vector<WrittenPhone>& written, size_t t) {
  if (t == 0 || t >= written.size() || written[t - 1].word != written[t].word) return t;
  size_t before = t, after = t;
  while (before > 0 && written[before - 1].word == written[t].word) --before;
  while (after < written.size() && written[after].word == written[t].word) ++after;
  return t - before <= after - t ? before : after;
}

std::vector<WrittenPhone> written_phones(const Transcript& transcript) {
  const PhoneSet& english = phone_set(Language::English);
  std::vector<WrittenPhone> written;
  for (size_t w = 0; w < transcript.words.size(); ++w)
    for (const auto& phone : transcript.words[w].phones) {
      const PhoneInfo& info = english.at(phone);  // throws Error naming a phone that is not English
      if (info.kind == PhoneKind::Pause) throw Error("the transcript has a pause inside the word '" +
                                                     transcript.words[w].text + "'; give words of phones only");
      written.push_back({&info, w, 0});
    }
  if (written.empty()) throw Error("the transcript has no phones to time; read the text into words first");
  return written;
}

// Walks the alignment: matched phones take espeak's duration; espeak phones with no partner inside a word
// go to the phone before them (the word keeps its length), between words they are dropped (espeak said a
// word the transcript lacks, "nineteen hundred eighty four" for 1984); pauses are moved to the nearest word
// boundary. Returns the pause before each phone (size: phones + 1).
std::vector<double> transfer_durations(const SpokenStream& spoken, const std::vector<Step>& steps,
                                       std::vector<WrittenPhone>& written) {
  std::vector<double> pause_before(written.size() + 1, 0);
  size_t i = 0, t = 0;
  auto place_pause = [&](double seconds) {
    if (seconds >= kShortestPause) pause_before[nearest_word_boundary(written, t)] += seconds;
  };
  for (Step step : steps) {
    if (step != Step::SkipWritten) place_pause(spoken.pause_before[i]);
    if (step == Step::Match) {
      written[t].duration += spoken.phones[i].duration;
    } else if (step == Step::SkipSpoken && t > 0 && t < written.size() && written[t - 1].word == written[t].word) {
      written[t - 1].duration += spoken.phones[i].duration;
    }
    if (step != Step::SkipWritten) ++i;
    if (step != Step::SkipSpoken) ++t;
  }
  place_pause(spoken.pause_before[i]);
  return pause_before;
}

Timeline build_timeline(const Transcript& transcript, const std::vector<WrittenPhone>& written,
                        const std::vector<double>& pause_before, const DurationEstimate& estimate) {
  Timeline timeline;
  timeline.language = Language::English;
  double time = 0;
  auto add = [&](double duration, const std::string& phone, const std::string& word) {
    timeline.segments.push_back({time, time + duration, phone, word});
    time += duration;
  };
  add(kEdgePause, kPause, "");
  for (size_t t = 0; t < written.size(); ++t) {
    // Pauses at the very start and end are replaced by the fixed edge pauses.
    if (t > 0 && pause_before[t] > 0) add(pause_before[t], kPause, "");
    double duration = written[t].duration > 0 ? written[t].duration : estimate.of(*written[t].info);
    add(std::max(duration, kShortestPhone), written[t].info->name, transcript.words[written[t].word].text);
  }
  add(kEdgePause, kPause, "");
  return timeline;
}

std::string joined_words(const Transcript& transcript) {
  std::string text;
  for (const Word& word : transcript.words) text += word.text + " ";
  return text;
}

}  // namespace

Timeline english_timeline_from_text(std::string_view text, const Transcript& transcript) {
  std::vector<WrittenPhone> written = written_phones(transcript);
  espeak::Speech speech = espeak::speak(text, kEspeakVoice);
  SpokenStream spoken = spoken_stream(speech);
  // A text espeak cannot say (or none given): the transcript's own words are the next best reading.
  if (spoken.phones.empty()) spoken = spoken_stream(espeak::speak(joined_words(transcript), kEspeakVoice));

  const PhoneSet& english = phone_set(Language::English);
  std::vector<const PhoneInfo*> spoken_info;
  for (const SpokenPhone& phone : spoken.phones) spoken_info.push_back(&english.at(phone.phone));

  std::vector<double> pause_before = transfer_durations(spoken, align(spoken_info, written), written);
  return build_timeline(transcript, written, pause_before, DurationEstimate(spoken.phones));
}

}  // namespace vocalip
