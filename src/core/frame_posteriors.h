#pragma once
// Per 10 ms frame, how likely each acoustic class (a context-independent phone of the acoustic model) is: the plain
// data that align/ hands to synth/ for lips from the voice alone (align/phone_posteriors.h makes it,
// synth/lip_regression.h reads it).
#include <cstddef>
#include <string>
#include <string_view>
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

// Whether a class is a pause: silence or one of the model's noise models ("+NSN+", "+SPN+", ...).
inline bool is_pause_class(std::string_view name) { return name == "SIL" || (!name.empty() && name.front() == '+'); }

// The windowed features that models read from posteriors (synth/lip_regression.h, align/japanese_phone_classes.h):
// for each tap offset, the mean of each of `classes` over the tap_frames frames centred on frame + tap, the frames
// beyond the recording repeating its first or last one. Prefix sums over the padded frames make each mean one
// difference.
class TapMeans {
 public:
  // classes: names among posteriors' classes, in feature order; throws Error naming the first one missing and who
  // needs it ("the lip regression needs").
  TapMeans(const FramePosteriors& posteriors, const std::vector<std::string>& classes, const std::vector<int>& taps,
           int tap_frames, std::string_view needed_by);
  // taps x classes means (tap-major) at frame (any frame of the recording, or beyond it by at most the reach).
  void at(long frame, double* out) const;

 private:
  std::vector<int> taps_;
  int tap_frames_;
  long pad_ = 0;
  size_t classes_ = 0;
  std::vector<double> prefix_;  // (padded frames + 1) x classes
};

}  // namespace vocalip
