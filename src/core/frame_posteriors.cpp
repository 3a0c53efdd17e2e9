#include "core/frame_posteriors.h"

#include <algorithm>
#include <cstdlib>

#include "core/error.h"

namespace vocalip {

TapMeans::TapMeans(const FramePosteriors& posteriors, const std::vector<std::string>& classes, const std::vector<int>& taps,
                   int tap_frames, std::string_view needed_by)
    : taps_(taps), tap_frames_(tap_frames), classes_(classes.size()) {
  std::vector<size_t> column;
  for (const std::string& name : classes) {
    auto it = std::find(posteriors.classes.begin(), posteriors.classes.end(), name);
    if (it == posteriors.classes.end())
      throw Error("the phone posteriors have no class '" + name + "' that " + std::string(needed_by));
    column.push_back(size_t(it - posteriors.classes.begin()));
  }
  int reach = 0;
  for (int tap : taps) reach = std::max(reach, std::abs(tap));
  pad_ = reach + tap_frames;
  const long frames = long(posteriors.frames()), padded = frames + 2 * pad_;
  prefix_.assign(size_t(padded + 1) * classes_, 0.0);
  for (long q = 0; frames > 0 && q < padded; ++q) {
    const float* row = posteriors.frame(size_t(std::clamp(q - pad_, 0L, frames - 1)));
    for (size_t c = 0; c < classes_; ++c)
      prefix_[size_t(q + 1) * classes_ + c] = prefix_[size_t(q) * classes_ + c] + row[column[c]];
  }
}

void TapMeans::at(long frame, double* out) const {
  const long half = tap_frames_ / 2;
  for (int tap : taps_) {
    const long begin = frame + tap - half + pad_, end = begin + tap_frames_;
    const double* low = &prefix_[size_t(begin) * classes_];
    const double* high = &prefix_[size_t(end) * classes_];
    for (size_t c = 0; c < classes_; ++c) *out++ = (high[c] - low[c]) / tap_frames_;
  }
}

}  // namespace vocalip
