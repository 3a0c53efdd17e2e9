#include "training/phone_confusion_counts.h"

#include <algorithm>
#include <sstream>

namespace vocalip {

void count_phone_confusion(const Timeline& recognised, const Timeline& aligned, PhoneConfusionCounts& counts) {
  if (aligned.segments.empty()) return;
  for (const PhoneSegment& s : recognised.segments) {
    const double middle = (s.start + s.end) / 2;
    auto spoken =
        std::find_if(aligned.segments.begin(), aligned.segments.end(), [&](const PhoneSegment& a) { return middle < a.end; });
    ++counts[s.phone][spoken == aligned.segments.end() ? aligned.segments.back().phone : spoken->phone];
  }
}

std::string phone_confusion_tsv(const PhoneConfusionCounts& counts, std::string_view comment) {
  std::ostringstream out;
  std::istringstream lines{std::string(comment)};
  for (std::string line; std::getline(lines, line);) out << "#" << (line.empty() ? "" : " ") << line << "\n";
  out << "# recognised\tspoken\tcount\n";
  for (const auto& [recognised, row] : counts)
    for (const auto& [spoken, n] : row) out << recognised << "\t" << spoken << "\t" << n << "\n";
  return out.str();
}

}  // namespace vocalip
