#include "timing/japanese_timing.h"

#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "core/embedded_data.h"
#include "core/error.h"
#include "core/tsv.h"
#include "phones/phone_set.h"
#include "text/japanese.h"
#include "text/kana.h"
#include "timing/open_jtalk.h"

namespace vocalip {
namespace {

// ---- Duration statistics (data/durations/ja.tsv) ------------------------------------------------------

struct DurationTable {
  std::map<std::pair<std::string, std::string>, double, std::less<>> mean;  // (phone, context) -> seconds

  double at(const std::string& phone, const std::string& context) const {
    auto found = mean.find({phone, context});
    if (found == mean.end()) found = mean.find({phone, "medial"});
    if (found == mean.end()) throw Error("no duration for Japanese phone '" + phone + "'; use a phone of data/phones/ja.tsv");
    return found->second;
  }
};

const DurationTable& duration_table() {
  static const DurationTable table = [] {
    constexpr std::string_view file = "durations/ja.tsv";
    auto text = embedded_file(file);
    if (!text) throw Error("internal: data file durations/ja.tsv was not embedded; rebuild vocalip");
    DurationTable t;
    for (const auto& row : parse_tsv(*text)) {
      if (row.fields.size() != 7) throw Error("internal: durations/ja.tsv line " + std::to_string(row.line) + ": expected 7 fields");
      double mean = std::stod(row.fields[3]);
      if (!(mean > 0)) throw Error("internal: durations/ja.tsv line " + std::to_string(row.line) + ": mean must be positive");
      t.mean[{row.fields[0], row.fields[1]}] = mean;
    }
    // Every phone of the set must have a duration, so that timing never fails on a valid transcript.
    for (const PhoneInfo& phone : phone_set(Language::Japanese).phones())
      if (!t.mean.count({phone.name, "medial"})) throw Error("internal: durations/ja.tsv has no medial row for '" + phone.name + "'");
    for (const char* context : {"initial", "final"})
      if (!t.mean.count({kPause, context})) throw Error(std::string("internal: durations/ja.tsv has no sil row for ") + context);
    return t;
  }();
  return table;
}

// ---- Building a timeline ------------------------------------------------------------------------------

struct TimedPhone {
  std::string phone;
  std::string word;
  double duration = 0;
};

// Lays durations end to end from 0.
Timeline timeline_of(const std::vector<TimedPhone>& phones) {
  Timeline timeline;
  timeline.language = Language::Japanese;
  double time = 0;
  for (const TimedPhone& phone : phones) {
    // A pause next to a pause is one pause.
    if (phone.phone == kPause && !timeline.segments.empty() && timeline.segments.back().phone == kPause) {
      timeline.segments.back().end = time += phone.duration;
      continue;
    }
    timeline.segments.push_back({time, time + phone.duration, phone.phone, phone.word});
    time += phone.duration;
  }
  return timeline;
}

struct TranscriptPhone {
  std::string phone;
  std::string word;
  bool before_pause = false;
};

std::vector<TranscriptPhone> flatten(const Transcript& transcript, const std::vector<bool>& pause_after_word) {
  std::vector<TranscriptPhone> phones;
  for (size_t w = 0; w < transcript.words.size(); ++w) {
    const Word& word = transcript.words[w];
    for (size_t p = 0; p < word.phones.size(); ++p) {
      bool last_of_word = p + 1 == word.phones.size();
      phones.push_back({word.phones[p], word.text, last_of_word && pause_after_word[w]});
    }
  }
  return phones;
}

void require_phones(const Transcript& transcript) {
  const PhoneSet& set = phone_set(Language::Japanese);
  bool any = false;
  for (const Word& word : transcript.words)
    for (const std::string& phone : word.phones) {
      set.at(phone);
      any = true;
    }
  if (!any) throw Error("the transcript has no phones to time; give a Japanese text with words");
}

// ---- Statistics path ----------------------------------------------------------------------------------

// Which words are followed by pause punctuation in the text (the last word always is: the utterance
// ends). Words are found in the text in order by their written form; a word not found gives no pause.
std::vector<bool> pauses_after_words(std::string_view text, const Transcript& transcript) {
  std::vector<bool> pause(transcript.words.size(), false);
  size_t cursor = 0;
  std::optional<size_t> previous;
  for (size_t w = 0; w < transcript.words.size(); ++w) {
    size_t found = text.find(transcript.words[w].text, cursor);
    if (found == std::string_view::npos) continue;
    if (previous && has_pause_mark(text.substr(cursor, found - cursor))) pause[*previous] = true;
    cursor = found + transcript.words[w].text.size();
    previous = w;
  }
  if (!pause.empty()) pause.back() = true;
  return pause;
}

Timeline timeline_from_statistics(std::string_view text, const Transcript& transcript) {
  const DurationTable& table = duration_table();
  std::vector<TimedPhone> timed = {{kPause, "", table.at(kPause, "initial")}};
  std::vector<TranscriptPhone> phones = flatten(transcript, pauses_after_words(text, transcript));
  for (size_t i = 0; i < phones.size(); ++i) {
    const TranscriptPhone& phone = phones[i];
    timed.push_back({phone.phone, phone.word, table.at(phone.phone, phone.before_pause ? "final" : "medial")});
    if (phone.before_pause && i + 1 < phones.size()) timed.push_back({kPause, "", table.at(kPause, "medial")});
  }
  timed.push_back({kPause, "", table.at(kPause, "final")});
  return timeline_of(timed);
}

// ---- Matching Open JTalk's phones onto the transcript -----------------------------------------------

bool is_vowel(std::string_view phone) {
  return !phone.empty() && std::string_view("aiueoAIUEO").find(phone[0]) != std::string_view::npos;
}
char vowel_quality(std::string_view phone) { return char(phone[0] | 0x20); }  // a for a, A and a:

// Cost of taking Open JTalk's phone for the transcript's: nothing for the same phone, little for the same
// vowel voiced or devoiced, more for another consonant, most for anything else.
double substitution_cost(std::string_view ours, std::string_view theirs) {
  if (ours == theirs) return 0;
  if (theirs == kPause) return std::numeric_limits<double>::infinity();
  if (is_vowel(ours) && is_vowel(theirs)) return vowel_quality(ours) == vowel_quality(theirs) ? 0.3 : 0.8;
  if (!is_vowel(ours) && !is_vowel(theirs)) return 0.7;
  return 1.0;
}

// Open JTalk's "o o" (or "o O") for the transcript's long vowel "o:".
bool is_long_vowel_pair(std::string_view ours, std::string_view first, std::string_view second) {
  return ours.size() == 2 && ours[1] == ':' && is_vowel(first) && is_vowel(second) &&
         vowel_quality(first) == ours[0] && vowel_quality(second) == ours[0];
}

constexpr double kGapCost = 1.0;

enum class Step { None, Match, LongVowel, OnlyTheirs, OnlyOurs };

// DP cells near the diagonal only: the two sequences read the same text with the same dictionary, so
// they stay close, and time and memory stay linear in the text's length.
class Alignment {
 public:
  Alignment(size_t rows, size_t columns) : rows_(rows), columns_(columns) {
    size_t difference = rows > columns ? rows - columns : columns - rows;
    band_ = 64 + difference;
    cost_.resize((rows + 1) * (2 * band_ + 1), std::numeric_limits<double>::infinity());
    step_.resize(cost_.size(), Step::None);
  }
  bool inside(size_t i, size_t j) const {
    long offset = long(j) - center(i);
    return i <= rows_ && j <= columns_ && offset >= -long(band_) && offset <= long(band_);
  }
  double cost(size_t i, size_t j) const { return inside(i, j) ? cost_[index(i, j)] : std::numeric_limits<double>::infinity(); }
  Step step(size_t i, size_t j) const { return step_[index(i, j)]; }
  void relax(size_t i, size_t j, double cost, Step step) {
    if (!inside(i, j) || !(cost < cost_[index(i, j)])) return;
    cost_[index(i, j)] = cost;
    step_[index(i, j)] = step;
  }
  // Columns of row i inside the band.
  std::pair<size_t, size_t> columns_of(size_t i) const {
    long low = std::max(0L, center(i) - long(band_));
    long high = std::min(long(columns_), center(i) + long(band_));
    return {size_t(low), size_t(std::max(low, high))};
  }

 private:
  long center(size_t i) const { return rows_ == 0 ? 0 : long(i * columns_ / rows_); }
  size_t index(size_t i, size_t j) const { return i * (2 * band_ + 1) + size_t(long(j) - center(i) + long(band_)); }
  size_t rows_, columns_, band_;
  std::vector<double> cost_;
  std::vector<Step> step_;
};

// Edit-distance alignment of our phones (rows) against Open JTalk's (columns). A pause only Open JTalk
// has costs nothing: it is kept as a pause.
Alignment align_phone_sequences(const std::vector<TranscriptPhone>& ours, const std::vector<PhoneSegment>& theirs) {
  size_t n = ours.size(), m = theirs.size();
  Alignment a(n, m);
  a.relax(0, 0, 0, Step::None);
  for (size_t i = 0; i <= n; ++i) {
    auto [first, last] = a.columns_of(i);
    for (size_t j = first; j <= last; ++j) {
      double here = a.cost(i, j);
      if (here == std::numeric_limits<double>::infinity()) continue;
      if (i < n && j < m) a.relax(i + 1, j + 1, here + substitution_cost(ours[i].phone, theirs[j].phone), Step::Match);
      if (i < n && j + 1 < m && is_long_vowel_pair(ours[i].phone, theirs[j].phone, theirs[j + 1].phone))
        a.relax(i + 1, j + 2, here, Step::LongVowel);
      if (j < m) a.relax(i, j + 1, here + (theirs[j].phone == kPause ? 0 : kGapCost), Step::OnlyTheirs);
      if (i < n) a.relax(i + 1, j, here + kGapCost, Step::OnlyOurs);
    }
  }
  return a;
}

// The alignment's steps from the start, each with the (i, j) it starts from.
std::vector<std::pair<Step, std::pair<size_t, size_t>>> steps_in_order(const Alignment& a, size_t n, size_t m) {
  std::vector<std::pair<Step, std::pair<size_t, size_t>>> steps;
  while (n > 0 || m > 0) {
    Step step = a.step(n, m);
    size_t i = n - (step == Step::OnlyTheirs ? 0 : 1);
    size_t j = m - (step == Step::OnlyOurs ? 0 : step == Step::LongVowel ? 2 : 1);
    steps.push_back({step, {i, j}});
    n = i;
    m = j;
  }
  std::reverse(steps.begin(), steps.end());
  return steps;
}

// The labels without their leading and trailing pause, and those pauses' lengths.
struct InnerLabels {
  std::vector<PhoneSegment> phones;
  double leading_pause = 0;
  double trailing_pause = 0;
};

InnerLabels inner_labels(const Timeline& labels) {
  InnerLabels inner;
  inner.phones = labels.segments;
  auto length = [](const PhoneSegment& s) { return s.end - s.start; };
  while (!inner.phones.empty() && inner.phones.front().phone == kPause) {
    inner.leading_pause += length(inner.phones.front());
    inner.phones.erase(inner.phones.begin());
  }
  while (!inner.phones.empty() && inner.phones.back().phone == kPause) {
    inner.trailing_pause += length(inner.phones.back());
    inner.phones.pop_back();
  }
  return inner;
}

}  // namespace

Timeline timeline_from_open_jtalk_labels(const Timeline& labels, const Transcript& transcript) {
  require_phones(transcript);
  const DurationTable& table = duration_table();
  InnerLabels inner = inner_labels(labels);
  std::vector<bool> no_pause_marks(transcript.words.size(), false);
  no_pause_marks.back() = true;
  std::vector<TranscriptPhone> ours = flatten(transcript, no_pause_marks);
  const std::vector<PhoneSegment>& theirs = inner.phones;
  Alignment alignment = align_phone_sequences(ours, theirs);

  auto length = [&](size_t j) { return theirs[j].end - theirs[j].start; };
  std::vector<TimedPhone> timed = {{kPause, "", inner.leading_pause > 0 ? inner.leading_pause : table.at(kPause, "initial")}};
  double unclaimed = 0;  // time of Open JTalk phones we lack, before any of ours
  for (const auto& [step, at] : steps_in_order(alignment, ours.size(), theirs.size())) {
    auto [i, j] = at;
    switch (step) {
      case Step::Match:
      case Step::LongVowel:
        timed.push_back({ours[i].phone, ours[i].word, length(j) + (step == Step::LongVowel ? length(j + 1) : 0) + unclaimed});
        unclaimed = 0;
        break;
      case Step::OnlyOurs:
        timed.push_back({ours[i].phone, ours[i].word, table.at(ours[i].phone, ours[i].before_pause ? "final" : "medial")});
        break;
      case Step::OnlyTheirs:
        if (theirs[j].phone == kPause) timed.push_back({kPause, "", length(j)});
        else if (timed.back().phone != kPause) timed.back().duration += length(j);
        else unclaimed += length(j);
        break;
      case Step::None:
        break;
    }
  }
  if (unclaimed > 0) timed.push_back({kPause, "", unclaimed});
  timed.push_back({kPause, "", inner.trailing_pause > 0 ? inner.trailing_pause : table.at(kPause, "final")});
  return timeline_of(timed);
}

double japanese_phone_duration(std::string_view phone, bool before_pause) {
  return duration_table().at(std::string(phone), before_pause ? "final" : "medial");
}

Timeline japanese_timeline_from_text(std::string_view text, const Transcript& transcript, JapaneseDurations durations) {
  require_phones(transcript);
  if (durations == JapaneseDurations::OpenJTalkIfAvailable && open_jtalk_available())
    return timeline_from_open_jtalk_labels(open_jtalk_phones(text), transcript);
  return timeline_from_statistics(text, transcript);
}

}  // namespace vocalip
