#include "align/stream_phones.h"

#include <algorithm>

namespace vocalip {

std::vector<StartedPhone> started_since(const std::vector<StartedPhone>& committed, double since) {
  auto first =
      std::upper_bound(committed.begin(), committed.end(), since, [](double t, const StartedPhone& p) { return t < p.start; });
  if (first != committed.begin()) --first;
  return {first, committed.end()};
}

StreamPhones stream_phones(const std::vector<StartedPhone>& phones, double committed_until, double scored_until) {
  StreamPhones out;
  out.committed_until = committed_until;
  out.scored_until = scored_until;
  for (size_t i = 0; i < phones.size(); ++i) {
    const double end = i + 1 < phones.size() ? phones[i + 1].start : scored_until;
    if (end > phones[i].start) out.segments.push_back({phones[i].start, end, phones[i].phone, ""});
  }
  return out;
}

}  // namespace vocalip
