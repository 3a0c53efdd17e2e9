#include "synthesis_methods.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "phones/phone_set.h"

namespace vocalip::bench {

Estimate hold_and_ramp(const Timeline& timeline, const UnitModel& model) {
  std::map<std::string, LipSample> shape;
  for (const TargetShape& t : model.targets) shape[t.name] = {t.shape.width, t.shape.height};
  std::vector<std::pair<double, LipSample>> keys;
  for (const BlendSegment& s : blend_segments(timeline, model)) {
    if (auto it = shape.find(s.group); it != shape.end()) {
      keys.push_back({s.start, it->second}), keys.push_back({s.end, it->second});
    } else if (s.group == kPause) {
      const double ramp = std::min(0.1, (s.end - s.start) / 2);
      keys.push_back({s.start + ramp, {}}), keys.push_back({s.end - ramp, {}});
    }
  }
  auto at = [keys](double t) -> LipSample {
    if (t <= keys.front().first) return keys.front().second;
    if (t >= keys.back().first) return keys.back().second;
    auto next = std::upper_bound(keys.begin(), keys.end(), t, [](double v, const auto& k) { return v < k.first; });
    auto prev = next - 1;
    const double span = next->first - prev->first, u = span > 0 ? (t - prev->first) / span : 1;
    return {prev->second.width + u * (next->second.width - prev->second.width),
            prev->second.height + u * (next->second.height - prev->second.height)};
  };
  return {at, at};
}

Estimate gaussian_interpolation(const Timeline& timeline, const UnitModel& model) {
  std::map<std::string, size_t> index;
  std::vector<LipSample> shapes;
  for (const TargetShape& t : model.targets) index[t.name] = shapes.size(), shapes.push_back({t.shape.width, t.shape.height});
  struct Bump {
    size_t target;
    double centre, sigma;
  };
  std::vector<Bump> bumps;
  for (const BlendSegment& s : blend_segments(timeline, model))
    if (auto it = index.find(s.group); it != index.end())
      bumps.push_back({it->second, (s.start + s.end) / 2, std::max(0.03, (s.end - s.start) / 2)});
  auto at = [bumps, shapes](double t) -> LipSample {
    std::vector<double> w(shapes.size(), 0);
    for (const Bump& b : bumps) w[b.target] += std::exp(-0.5 * std::pow((t - b.centre) / b.sigma, 2));
    LipSample x;
    for (size_t n = 0; n < shapes.size(); ++n) {
      const double v = std::min(w[n], 1.0);
      x.width += v * shapes[n].width, x.height += v * shapes[n].height;
    }
    return x;
  };
  return {at, at};
}

Estimate from_synthesis(const Timeline& timeline, const UnitModel& model, const SynthesisOptions& options) {
  SynthesisResult r = synthesize(timeline, model, options);
  auto trajectory = std::make_shared<LipTrajectory>(std::move(r.motion.trajectory));
  auto shown = std::make_shared<LipTrajectory>(std::move(r.reproduction));
  return {[trajectory](double t) { return trajectory->at(t); }, [shown](double t) { return shown->at(t); }};
}

}  // namespace vocalip::bench
