#include "synth/timeline_check.h"

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "phones/phone_set.h"

namespace vocalip {
namespace {

std::string describe(const PhoneSegment& s, size_t index) {
  std::ostringstream out;
  out << "segment " << index + 1 << " ('" << s.phone << "', " << s.start << "-" << s.end << " s)";
  return out.str();
}

}  // namespace

void check_timeline(const Timeline& timeline) {
  if (timeline.segments.empty())
    throw Error("the timeline is empty: give at least one phone with its start and end times");
  const PhoneSet& set = phone_set(timeline.language);
  bool has_vowel = false;
  for (size_t i = 0; i < timeline.segments.size(); ++i) {
    const PhoneSegment& s = timeline.segments[i];
    if (!std::isfinite(s.start) || !std::isfinite(s.end) || s.start < 0)
      throw Error(describe(s, i) + " has an invalid time; times must be finite seconds from 0");
    if (!(s.end > s.start)) throw Error(describe(s, i) + " does not end after it starts; fix its label");
    if (i > 0 && s.start < timeline.segments[i - 1].end)
      throw Error(describe(s, i) + " starts before " + describe(timeline.segments[i - 1], i - 1) +
                  " ends; labels must be sorted and must not overlap");
    has_vowel = has_vowel || set.at(s.phone).kind == PhoneKind::Vowel;  // at() throws for unknown phones
  }
  if (!has_vowel)
    throw Error("the timeline has no vowel, so there is no lip motion to synthesise; check the text or labels");
}

}  // namespace vocalip
