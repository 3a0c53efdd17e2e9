#include "synth/expected_lip_motion.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "core/error.h"
#include "phones/phone_set.h"
#include "synth/timeline_check.h"

namespace vocalip {

Timeline draw_spoken_phones(const Timeline& recognised, const PhoneConfusion& confusion, const std::vector<double>& random) {
  if (random.size() < recognised.segments.size()) throw Error("internal: fewer random numbers than segments");
  Timeline out = recognised;
  out.segments.clear();
  for (size_t i = 0; i < recognised.segments.size(); ++i) {
    PhoneSegment s = recognised.segments[i];
    if (auto row = confusion.given.find(s.phone); row != confusion.given.end()) {
      double u = random[i];
      for (const PhoneConfusion::Outcome& o : row->second) {
        s.phone = o.phone;
        if (u < o.probability) break;
        u -= o.probability;
      }
    }
    if (!out.segments.empty() && out.segments.back().phone == s.phone)
      out.segments.back().end = s.end;
    else
      out.segments.push_back(std::move(s));
  }
  return out;
}

LipMotion expected_lip_motion(const Timeline& recognised, const UnitModel& model, const LipMotionOptions& options,
                              const PhoneConfusion& confusion, int samples) {
  if (samples < 1) throw Error("internal: expected lip motion needs at least one sample");
  check_timeline(recognised);
  const PhoneSet& phones = phone_set(recognised.language);
  const double duration = recognised.segments.back().end;
  LipMotion mean;
  mean.trajectory = {0, kLipMotionRate, std::vector<LipSample>(static_cast<size_t>(duration * kLipMotionRate) + 1)};
  // mt19937_64's sequence is fixed by the standard (unlike its distributions): the same draws on every platform.
  std::mt19937_64 generator(20130721);
  std::vector<double> random(recognised.segments.size());
  for (int k = 0; k < samples; ++k) {
    for (double& u : random) u = static_cast<double>(generator() >> 11) * 0x1.0p-53;
    const Timeline drawn = draw_spoken_phones(recognised, confusion, random);
    const bool spoken = std::any_of(drawn.segments.begin(), drawn.segments.end(), [&](const PhoneSegment& s) {
      const PhoneInfo* p = phones.find(s.phone);
      return p && p->kind == PhoneKind::Vowel;
    });
    if (!spoken) continue;  // the mouth at rest adds zeros
    const LipMotion motion = estimate_lip_motion(drawn, model, options);
    mean.cost += motion.cost / samples;
    for (size_t i = 0; i < mean.trajectory.samples.size(); ++i) {
      const LipSample x = motion.trajectory.at(mean.trajectory.time(i));
      mean.trajectory.samples[i].width += x.width / samples;
      mean.trajectory.samples[i].height += x.height / samples;
    }
  }
  return mean;
}

}  // namespace vocalip
