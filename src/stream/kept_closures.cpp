#include "stream/kept_closures.h"

#include <algorithm>
#include <cmath>

#include "synth/lip_regression.h"

namespace vocalip {

void keep_closures(std::vector<double>& kept, const std::vector<double>& found, double first, double last) {
  constexpr double kHalf = kRegressedClosureSeconds / 2, kEpsilon = 1e-9;
  for (double centre : found) {
    if (centre - kHalf > last + kEpsilon || centre + kHalf <= first + kEpsilon) continue;
    const double t = std::max(centre, first + kLateClosureSeconds - kHalf);
    if (std::any_of(kept.begin(), kept.end(), [&](double k) { return std::abs(k - t) < kRegressedClosureSpacingSeconds; }))
      continue;
    kept.insert(std::upper_bound(kept.begin(), kept.end(), t), t);
  }
}

}  // namespace vocalip
