#include "align/recognition_confidence.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "align/phone_loop.h"

namespace vocalip {

double sound_in_pauses(const Audio& audio, const Timeline& phones) {
  const size_t hop = size_t(std::max(1, audio.sample_rate / 100));
  std::vector<double> level;  // dBFS per 10 ms frame
  for (size_t start = 0; start + hop <= audio.samples.size(); start += hop) {
    double energy = 0;
    for (size_t i = start; i < start + hop; ++i) energy += double(audio.samples[i]) * audio.samples[i];
    level.push_back(10 * std::log10(energy / double(hop) + 1e-20));
  }
  if (level.empty() || phones.segments.empty()) return 0;
  const double loudest = *std::max_element(level.begin(), level.end());
  size_t sounding = 0, in_pauses = 0, segment = 0;
  for (size_t f = 0; f < level.size(); ++f) {
    if (level[f] < kSoundFloorDb || level[f] < loudest - kSoundRangeDb) continue;
    const double time = (double(f) + 0.5) * double(hop) / audio.sample_rate;
    while (segment + 1 < phones.segments.size() && phones.segments[segment].end <= time) ++segment;
    ++sounding;
    in_pauses += phones.segments[segment].phone == kPause;
  }
  return sounding ? double(in_pauses) / double(sounding) : 0;
}

bool recognition_unsure(const Audio& audio, const FramePosteriors& posteriors) {
  return sound_in_pauses(audio, phone_loop_timeline(posteriors, audio.duration())) > kUnsurePauseShare;
}

}  // namespace vocalip
