#pragma once
// Per 10 ms frame, how likely each acoustic class (a context-independent phone of the acoustic model) is: the plain
// data that align/ hands to synth/ for lips from the voice alone (align/phone_posteriors.h makes it,
// synth/lip_regression.h reads it).
#include <cstddef>
#include <string>
#include <vector>

namespace vocalip {

struct FramePosteriors {
  double first_frame_time = 0;  // seconds: the time frame 0 stands for (the centre of its analysis window)
  double frame_seconds = 0.01;
  std::vector<std::string> classes;  // the model's phone names ("AA", ..., "SIL", "+NSN+")
  std::vector<float> values;         // frames x classes, row by row; each row sums to 1

  size_t frames() const { return classes.empty() ? 0 : values.size() / classes.size(); }
  const float* frame(size_t i) const { return values.data() + i * classes.size(); }
};

}  // namespace vocalip
