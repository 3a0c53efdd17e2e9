#include "export/keyframes.h"

#include <algorithm>
#include <limits>

namespace vocalip {

std::vector<size_t> keyframes_within(const std::vector<double>& values, double tolerance) {
  if (values.empty()) return {};
  std::vector<size_t> kept{0};
  size_t anchor = 0;
  // Slopes from the anchor whose line passes within tolerance of every sample since the anchor.
  double lowest_slope = -std::numeric_limits<double>::infinity();
  double highest_slope = std::numeric_limits<double>::infinity();
  for (size_t j = 1; j < values.size(); ++j) {
    double slope = (values[j] - values[anchor]) / double(j - anchor);
    if (slope < lowest_slope || slope > highest_slope) {
      // One line cannot reach j: the last sample that could be reached becomes a key.
      anchor = j - 1;
      kept.push_back(anchor);
      lowest_slope = -std::numeric_limits<double>::infinity();
      highest_slope = std::numeric_limits<double>::infinity();
    }
    double distance = double(j - anchor);
    lowest_slope = std::max(lowest_slope, (values[j] - tolerance - values[anchor]) / distance);
    highest_slope = std::min(highest_slope, (values[j] + tolerance - values[anchor]) / distance);
  }
  if (kept.back() != values.size() - 1) kept.push_back(values.size() - 1);
  return kept;
}

}  // namespace vocalip
