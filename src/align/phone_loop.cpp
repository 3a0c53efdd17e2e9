#include "align/phone_loop.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace vocalip {

Timeline phone_loop_timeline(const FramePosteriors& posteriors, double duration, double entry_cost) {
  Timeline out;
  out.recognised = true;
  const size_t frames = posteriors.frames(), classes = posteriors.classes.size();
  constexpr int kStates = kPhoneLoopMinimumFrames;
  if (frames == 0) {
    out.segments.push_back({0, duration, kPause, ""});
    return out;
  }
  // Viterbi over classes x kStates left-to-right states (the last one loops); cost = -log posterior.
  std::vector<double> cost(classes * kStates, INFINITY), next(classes * kStates);
  std::vector<size_t> entered_from(frames);  // per frame: the class left by a phone entered there
  std::vector<std::vector<unsigned char>> from_state(frames, std::vector<unsigned char>(classes * kStates));
  auto emission = [&](size_t f, size_t c) { return -std::log(std::max(double(posteriors.frame(f)[c]), 1e-30)); };
  for (size_t c = 0; c < classes; ++c) cost[c * kStates] = entry_cost + emission(0, c);
  for (size_t f = 1; f < frames; ++f) {
    size_t best_exit = 0;
    for (size_t c = 1; c < classes; ++c)
      if (cost[c * kStates + kStates - 1] < cost[best_exit * kStates + kStates - 1]) best_exit = c;
    const double exit_cost = cost[best_exit * kStates + kStates - 1];
    for (size_t c = 0; c < classes; ++c) {
      const double e = emission(f, c);
      for (int s = 0; s < kStates; ++s) {
        const size_t i = c * kStates + size_t(s);
        double best = s == kStates - 1 ? cost[i] : INFINITY;  // stay in the last state
        unsigned char how = 0;                                // 0 stay, 1 advance, 2 enter
        if (s > 0 && cost[i - 1] < best) best = cost[i - 1], how = 1;
        if (s == 0 && exit_cost + entry_cost < best) best = exit_cost + entry_cost, how = 2;
        next[i] = best + e;
        from_state[f][i] = how;
      }
    }
    entered_from[f] = best_exit;
    std::swap(cost, next);
  }
  size_t c = 0;
  for (size_t k = 1; k < classes; ++k)
    if (cost[k * kStates + kStates - 1] < cost[c * kStates + kStates - 1]) c = k;
  // Trace back: the class of every frame.
  std::vector<size_t> label(frames);
  int s = kStates - 1;
  for (size_t f = frames; f-- > 0;) {
    label[f] = c;
    if (f == 0) break;
    const unsigned char how = from_state[f][c * kStates + size_t(s)];
    if (how == 1)
      --s;
    else if (how == 2)
      c = entered_from[f], s = kStates - 1;
  }
  auto phone_of = [&](size_t k) {
    const std::string& name = posteriors.classes[k];
    return is_pause_class(name) ? std::string(kPause) : name;
  };
  // Boundaries halfway between the two frames' times, as the aligner places them.
  for (size_t f = 0; f < frames; ++f) {
    const std::string phone = phone_of(label[f]);
    const double start = f == 0 ? 0 : posteriors.first_frame_time + (double(f) - 0.5) * posteriors.frame_seconds;
    if (start >= duration) break;
    if (!out.segments.empty() && out.segments.back().phone == phone) continue;
    if (!out.segments.empty()) out.segments.back().end = start;
    out.segments.push_back({start, duration, phone, ""});
  }
  return out;
}

}  // namespace vocalip
