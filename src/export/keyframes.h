#pragma once
// Keyframe reduction for the keyframe formats (VMD, Live2D): a curve sampled every frame becomes the few keys
// from which linear interpolation gives the same curve back, within a tolerance.
#include <cstddef>
#include <vector>

namespace vocalip {

// Indices of the samples to keep, ascending, always the first and the last: linear interpolation between
// consecutive kept samples is within tolerance of every sample between them. Greedy, one pass: each key
// reaches as far as one line can, found by narrowing the window of slopes that still pass every sample
// (linear time, so a 10-minute track costs no more per frame than a short one).
std::vector<size_t> keyframes_within(const std::vector<double>& values, double tolerance);

// The same for curves that share their keys (one glTF sampler animates all morphs of a mesh): every curve,
// interpolated between the kept samples, is within tolerance. All curves have the same number of samples.
std::vector<size_t> shared_keyframes_within(const std::vector<std::vector<double>>& curves, double tolerance);

}  // namespace vocalip
