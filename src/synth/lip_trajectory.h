#pragma once
// A lip trajectory: (width, height) sampled at a fixed rate, in the model's units (displacements from the
// speaker's neutral closed mouth; height 0 = closed, 1 ~ wide open; see model/unit_model.h).
#include <algorithm>
#include <cmath>
#include <vector>

namespace vocalip {

struct LipSample {
  double width = 0;
  double height = 0;
  bool operator==(const LipSample&) const = default;
};

struct LipTrajectory {
  double start_time = 0;    // seconds: time of samples[0]
  double sample_rate = 100;  // samples per second
  std::vector<LipSample> samples;

  double time(size_t i) const { return start_time + static_cast<double>(i) / sample_rate; }
  // Linear interpolation; the first and last samples hold beyond the ends. Empty: neutral.
  LipSample at(double t) const {
    if (samples.empty()) return {};
    const double pos = std::clamp((t - start_time) * sample_rate, 0.0, static_cast<double>(samples.size() - 1));
    const size_t i = std::min(static_cast<size_t>(pos), samples.size() - 1);
    const size_t j = std::min(i + 1, samples.size() - 1);
    const double u = pos - static_cast<double>(i);
    return {samples[i].width + u * (samples[j].width - samples[i].width),
            samples[i].height + u * (samples[j].height - samples[i].height)};
  }
  bool operator==(const LipTrajectory&) const = default;
};

// The trajectory at `fps` frames per second, frame k at k / fps, for `frames` frames.
inline LipTrajectory resample(const LipTrajectory& trajectory, double fps, size_t frames) {
  LipTrajectory out{0, fps, {}};
  out.samples.reserve(frames);
  for (size_t k = 0; k < frames; ++k) out.samples.push_back(trajectory.at(static_cast<double>(k) / fps));
  return out;
}

}  // namespace vocalip
