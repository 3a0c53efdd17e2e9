#pragma once
// Correlation of estimated and measured lips, per speaker and pooled over speakers (each z-scored on its own).
#include <vector>

#include "synth/lip_trajectory.h"

namespace vocalip::bench {

// Paired samples of one set and method: estimate and measurement, [trajectory, shown], per frame selection.
struct Samples {
  std::vector<double> height[2], width[2], true_height, true_width;
  void add(const LipSample est[2], LipSample truth) {
    for (int m = 0; m < 2; ++m) height[m].push_back(est[m].height), width[m].push_back(est[m].width);
    true_height.push_back(truth.height), true_width.push_back(truth.width);
  }
};

double pearson(const std::vector<double>& x, const std::vector<double>& y);

// Each set's samples z-scored on their own (estimates and measurements apart), then concatenated.
Samples pooled(const std::vector<const Samples*>& parts);

}  // namespace vocalip::bench
