#pragma once
// Blend weights of a rig's target shapes, one value a frame: the animation that synthesis produces.
#include <string>
#include <vector>

namespace vocalip {

struct WeightTrack {
  double fps = 30;                         // frame k is at time k / fps
  std::vector<std::string> targets;        // target shape names ("a" "i" "u" "e" "o", then any extra ones)
  std::vector<std::vector<double>> weights;  // [target][frame], each in [0, 1]

  size_t frames() const { return weights.empty() ? 0 : weights.front().size(); }
  bool operator==(const WeightTrack&) const = default;
};

}  // namespace vocalip
