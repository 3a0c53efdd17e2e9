// From the labels of a file to a validated Timeline: pause symbols, phone spellings, language, times.
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <utility>

#include "core/error.h"
#include "labels/label_formats.h"
#include "phones/phone_set.h"

namespace vocalip::label_detail {
namespace {

// Rounding in label files (7 decimals, 10 ms frames re-expressed in other units) moves boundaries by far
// less than this; anything larger is a real gap or overlap.
constexpr double kRoundingTolerance = 0.001;

std::string lower_case(std::string_view text) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return lower;
}

std::string upper_case(std::string_view text) {
  std::string upper(text);
  std::transform(upper.begin(), upper.end(), upper.begin(), [](unsigned char c) { return char(std::toupper(c)); });
  return upper;
}

// How aligners and corpora spell a pause: HTK/Julius (sil silB silE sp), HTS and JSUT (pau), TIMIT (h#),
// ESPS (#), PocketSphinx (<sil>), MFA (empty; spn for spoken noise, which has no phones to animate).
bool is_pause_label(std::string_view label) {
  static constexpr std::array<std::string_view, 10> kPauses = {"", "sil", "silb", "sile", "sp", "pau", "spn", "#", "h#", "<sil>"};
  std::string lower = lower_case(label);
  return std::find(kPauses.begin(), kPauses.end(), lower) != kPauses.end();
}

// TIMIT and Festival (CMU ARCTIC, HTS) phones outside CMU ARPAbet, as the CMU dictionary writes them.
std::string_view arpabet_equivalent(std::string_view phone) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 11> kExtras = {{
      {"AX", "AH"}, {"AXR", "ER"}, {"IX", "IH"}, {"UX", "UW"}, {"DX", "D"}, {"NX", "N"},
      {"HV", "HH"}, {"EL", "L"},   {"EM", "M"},  {"EN", "N"},  {"ENG", "NG"},
  }};
  for (const auto& [extra, arpabet] : kExtras)
    if (phone == extra) return arpabet;
  return phone;
}

// An English phone in our ARPAbet (upper case, no stress digit), or nullopt if the label is not one.
std::optional<std::string> english_phone(std::string_view label) {
  std::string name = upper_case(label);
  if (name.size() > 1 && name.back() >= '0' && name.back() <= '2') name.pop_back();  // CMUdict/MFA stress
  name = std::string(arpabet_equivalent(name));
  if (name == kPause || !phone_set(Language::English).find(name)) return std::nullopt;
  return name;
}

// A Japanese phone of the Open JTalk set, or nullopt. Case matters: upper case vowels are devoiced.
std::optional<std::string> japanese_phone(std::string_view label) {
  if (label == "q") return "cl";  // Julius spells the geminate closure q
  if (label == kPause || !phone_set(Language::Japanese).find(label)) return std::nullopt;
  return std::string(label);
}

std::optional<std::string> phone_in(Language language, std::string_view label) {
  return language == Language::English ? english_phone(label) : japanese_phone(label);
}

const char* language_name(Language language) { return language == Language::English ? "English" : "Japanese"; }

// The language whose phone set reads the most labels. The two sets share only a few consonants (k s t n
// ...); a label set of nothing but shared consonants reads as English unless it has N written next to
// lower-case phones, which only Japanese does.
Language guess_language(const std::vector<SourcedInterval>& intervals) {
  size_t english = 0, japanese = 0, phones = 0;
  bool has_moraic_nasal = false, all_lower_case = true;
  for (const auto& source : intervals) {
    const std::string& label = source.interval.label;
    if (is_pause_label(label)) continue;
    ++phones;
    english += english_phone(label).has_value();
    japanese += japanese_phone(label).has_value();
    has_moraic_nasal |= label == "N";
    all_lower_case &= label == "N" || label == lower_case(label);
  }
  if (japanese != english) return japanese > english ? Language::Japanese : Language::English;
  return phones > 0 && japanese == phones && has_moraic_nasal && all_lower_case ? Language::Japanese
                                                                                 : Language::English;
}

std::string read_phone(const SourcedInterval& source, Language language) {
  const std::string& label = source.interval.label;
  if (is_pause_label(label)) return kPause;
  if (auto phone = phone_in(language, label)) return *phone;
  throw Error(source.where + ": unknown phone '" + label + "' for " + language_name(language) + " (see data/" +
              phone_set(language).name() + "); use " +
              (language == Language::English ? "ARPAbet phones" : "Open JTalk phonemes"));
}

std::string seconds_text(double seconds) { return number_text(seconds) + " s"; }

void check_times(const SourcedInterval& source) {
  const LabelInterval& interval = source.interval;
  if (!std::isfinite(interval.start) || !std::isfinite(interval.end) || interval.start < 0)
    throw Error(source.where + ": times must be finite and not negative (start " + seconds_text(interval.start) +
                ", end " + seconds_text(interval.end) + ")");
  if (interval.end <= interval.start)
    throw Error(source.where + ": the end " + seconds_text(interval.end) + " is not after the start " +
                seconds_text(interval.start));
}

// Adds a segment, merging it into the previous one when both are pauses.
void append_segment(std::vector<PhoneSegment>& segments, PhoneSegment segment) {
  if (!segments.empty() && segments.back().phone == kPause && segment.phone == kPause) {
    segments.back().end = segment.end;
    return;
  }
  segments.push_back(std::move(segment));
}

// Joins a segment to the previous one: closes rounding gaps, fills real gaps with a pause, clamps rounding
// overlaps, and rejects segments out of order or overlapping.
void join_to_previous(std::vector<PhoneSegment>& segments, PhoneSegment& segment, const SourcedInterval& source,
                      double previous_start) {
  if (segments.empty()) return;
  double previous_end = segments.back().end;
  if (segment.start < previous_start)
    throw Error(source.where + ": segments are not in time order (starts at " + seconds_text(segment.start) +
                ", before the previous segment's start " + seconds_text(previous_start) + ")");
  if (segment.start < previous_end - kRoundingTolerance)
    throw Error(source.where + ": overlaps the previous segment (starts at " + seconds_text(segment.start) +
                ", the previous one ends at " + seconds_text(previous_end) + ")");
  if (segment.start > previous_end + kRoundingTolerance)
    append_segment(segments, {previous_end, segment.start, kPause, ""});
  else
    segment.start = previous_end;
  if (segment.end <= segment.start)
    throw Error(source.where + ": nothing is left of the segment after the previous one (ends at " +
                seconds_text(previous_end) + ")");
}

}  // namespace

std::string number_text(double value) {
  char text[32];
  auto [end, error] = std::to_chars(text, text + sizeof text, value);
  return error == std::errc() ? std::string(text, end) : std::string("nan");
}

Timeline timeline_from_intervals(const std::vector<SourcedInterval>& intervals, std::optional<Language> language) {
  if (intervals.empty()) throw Error("the labels hold no segments; each line needs: start end phone");
  Timeline timeline;
  timeline.language = language.value_or(guess_language(intervals));
  double previous_start = 0;
  for (const SourcedInterval& source : intervals) {
    check_times(source);
    PhoneSegment segment{source.interval.start, source.interval.end, read_phone(source, timeline.language),
                         source.word};
    if (segment.phone == kPause) segment.word.clear();
    join_to_previous(timeline.segments, segment, source, previous_start);
    previous_start = source.interval.start;
    append_segment(timeline.segments, std::move(segment));
  }
  return timeline;
}

}  // namespace vocalip::label_detail
