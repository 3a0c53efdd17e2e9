#include "export/keyframes.h"

#include <algorithm>
#include <limits>

namespace vocalip {

std::vector<size_t> keyframes_within(const std::vector<double>& values, double tolerance) {
  return shared_keyframes_within({values}, tolerance);
}

std::vector<size_t> shared_keyframes_within(const std::vector<std::vector<double>>& curves, double tolerance) {
  const size_t samples = curves.empty() ? 0 : curves.front().size();
  if (samples == 0) return {};
  std::vector<size_t> kept{0};
  size_t anchor = 0;
  // For each curve, the slopes from the anchor whose line passes within tolerance of every sample since the
  // anchor.
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  std::vector<double> lowest_slope(curves.size(), -kInfinity), highest_slope(curves.size(), kInfinity);
  for (size_t j = 1; j < samples; ++j) {
    bool reached = true;
    for (size_t c = 0; c < curves.size() && reached; ++c) {
      double slope = (curves[c][j] - curves[c][anchor]) / double(j - anchor);
      reached = slope >= lowest_slope[c] && slope <= highest_slope[c];
    }
    if (!reached) {
      // One line (per curve) cannot reach j: the last sample that could be reached becomes a key.
      anchor = j - 1;
      kept.push_back(anchor);
      std::fill(lowest_slope.begin(), lowest_slope.end(), -kInfinity);
      std::fill(highest_slope.begin(), highest_slope.end(), kInfinity);
    }
    double distance = double(j - anchor);
    for (size_t c = 0; c < curves.size(); ++c) {
      lowest_slope[c] = std::max(lowest_slope[c], (curves[c][j] - tolerance - curves[c][anchor]) / distance);
      highest_slope[c] = std::min(highest_slope[c], (curves[c][j] + tolerance - curves[c][anchor]) / distance);
    }
  }
  if (kept.back() != samples - 1) kept.push_back(samples - 1);
  return kept;
}

}  // namespace vocalip
