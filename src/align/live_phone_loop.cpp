#include "align/live_phone_loop.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <string>
#include <vector>

#include "align/acoustic_model.h"
#include "core/error.h"

namespace vocalip {
namespace {

using align::kFrameSeconds;
constexpr int kStates = kPhoneLoopMinimumFrames;

}  // namespace

struct LivePhoneLoop::Impl {
  LivePhonePosteriors posteriors;
  double keep_seconds, entry_cost;
  std::vector<std::string> phone_of_class;  // pauses for silence and the noise models
  size_t classes = 0;
  // The Viterbi search (as phone_loop.cpp's): per class kStates left-to-right states, the last one looping.
  std::vector<double> cost, next;
  size_t stepped = 0;  // frames searched
  // Per frame from `oldest` on: how each state was reached (0 stay, 1 advance, 2 enter) and the class left by a
  // phone entered there.
  std::deque<std::vector<unsigned char>> from_state;
  std::deque<size_t> entered_from;
  size_t oldest = 0;
  std::vector<StartedPhone> committed;  // in order, neighbours different; each runs to the next one's start
  size_t committed_frames = 0;
  bool finished = false;

  Impl(const AlignerOptions& options, double keep, double entry) : posteriors(options), keep_seconds(keep), entry_cost(entry) {
    for (const std::string& name : posteriors.classes())
      phone_of_class.push_back(is_pause_class(name) ? std::string(kPause) : name);
    classes = phone_of_class.size();
    cost.assign(classes * kStates, INFINITY);
    next.resize(cost.size());
  }

  // The time the phone change before frame i happens: halfway between the centres of frames i-1 and i.
  double frame_time(size_t i) const {
    return i == 0 ? 0.0 : double(i) * kFrameSeconds + posteriors.first_frame_time() - kFrameSeconds / 2;
  }

  void step_new_frames() {
    for (; stepped < posteriors.frames(); ++stepped) {
      const float* p = posteriors.frame(stepped);
      auto emission = [&](size_t c) { return -std::log(std::max(double(p[c]), 1e-30)); };
      std::vector<unsigned char> how(classes * kStates, 0);
      size_t best_exit = 0;
      if (stepped == 0) {
        std::fill(next.begin(), next.end(), INFINITY);
        for (size_t c = 0; c < classes; ++c) next[c * kStates] = entry_cost + emission(c);
      } else {
        for (size_t c = 1; c < classes; ++c)
          if (cost[c * kStates + kStates - 1] < cost[best_exit * kStates + kStates - 1]) best_exit = c;
        const double exit_cost = cost[best_exit * kStates + kStates - 1];
        for (size_t c = 0; c < classes; ++c) {
          const double e = emission(c);
          for (int s = 0; s < kStates; ++s) {
            const size_t i = c * kStates + size_t(s);
            double best = s == kStates - 1 ? cost[i] : INFINITY;
            unsigned char from = 0;
            if (s > 0 && cost[i - 1] < best) best = cost[i - 1], from = 1;
            if (s == 0 && exit_cost + entry_cost < best) best = exit_cost + entry_cost, from = 2;
            next[i] = best + e;
            how[i] = from;
          }
        }
      }
      // Costs relative to the best state, so that they stay small on an endless stream (the path is the same).
      const double least = *std::min_element(next.begin(), next.end());
      for (double& c : next) c -= least;
      std::swap(cost, next);
      from_state.push_back(std::move(how));
      entered_from.push_back(best_exit);
    }
  }

  // The state (class x kStates + state) at frame `to` of the path that reaches `state` at the newest frame.
  size_t trace(size_t state, size_t to) const {
    size_t c = state / kStates;
    int s = int(state % kStates);
    for (size_t f = stepped - 1; f > to; --f) {
      const unsigned char how = from_state[f - oldest][c * kStates + size_t(s)];
      if (how == 1)
        --s;
      else if (how == 2)
        c = entered_from[f - oldest], s = kStates - 1;
    }
    return c * kStates + size_t(s);
  }

  // The state of every frame from `from` to the newest on the best path to the newest frame: ending in the last
  // state of a phone once the audio has ended (as phone_loop.cpp), in any state before.
  std::vector<size_t> best_path(size_t from) const {
    std::vector<size_t> path;
    if (stepped <= from) return path;
    size_t best = finished ? kStates - 1 : 0;
    for (size_t i = 0; i < cost.size(); ++i)
      if ((!finished || int(i % kStates) == kStates - 1) && cost[i] < cost[best]) best = i;
    size_t c = best / kStates;
    int s = int(best % kStates);
    path.resize(stepped - from);
    for (size_t f = stepped; f-- > from;) {
      path[f - from] = c * kStates + size_t(s);
      if (f == 0 || f == from) break;
      const unsigned char how = from_state[f - oldest][c * kStates + size_t(s)];
      if (how == 1)
        --s;
      else if (how == 2)
        c = entered_from[f - oldest], s = kStates - 1;
    }
    return path;
  }

  // Appends the phones of frames [committed_frames, frames) on the path (states from committed_frames on) to `entries`.
  void append(std::vector<StartedPhone>& entries, const std::vector<size_t>& path, size_t frames) const {
    for (size_t f = committed_frames; f < frames; ++f) {
      const std::string& phone = phone_of_class[path[f - committed_frames] / kStates];
      if (entries.empty() || entries.back().phone != phone) entries.push_back({phone, frame_time(f)});
    }
  }

  void commit_frames(size_t frames) {
    if (frames <= committed_frames) return;
    const std::vector<size_t> path = best_path(committed_frames);
    append(committed, path, frames);
    // Fixed-lag decision: only the paths through the committed state at the last committed frame go on, so that
    // later phones continue the committed ones (a phone committed in its first frames is completed to its least
    // length, never left as a fragment where a later best path disagrees).
    if (frames < stepped) {
      const size_t kept = path[frames - 1 - committed_frames];
      for (size_t i = 0; i < cost.size(); ++i)
        if (std::isfinite(cost[i]) && trace(i, frames - 1) != kept) cost[i] = INFINITY;
    }
    committed_frames = frames;
    // Back pointers are needed only from the first uncommitted frame on.
    while (oldest < committed_frames) from_state.pop_front(), entered_from.pop_front(), ++oldest;
    const double keep_from = frame_time(committed_frames) - keep_seconds - posteriors.first_frame_time();
    if (keep_from > 0) posteriors.forget_before(size_t(keep_from / kFrameSeconds));
  }
};

LivePhoneLoop::LivePhoneLoop(const AlignerOptions& options, double keep_seconds, double entry_cost)
    : impl_(std::make_unique<Impl>(options, keep_seconds, entry_cost)) {}
LivePhoneLoop::~LivePhoneLoop() = default;

void LivePhoneLoop::push(std::span<const std::int16_t> samples) {
  Impl& s = *impl_;
  if (s.finished) throw Error("internal: audio pushed into a stream after its end");
  s.posteriors.push(samples);
  s.step_new_frames();
}

void LivePhoneLoop::finish() {
  Impl& s = *impl_;
  if (s.finished) return;
  s.posteriors.finish();
  s.step_new_frames();
  s.finished = true;
  s.commit_frames(s.stepped);
  if (s.committed.empty()) s.committed.push_back({kPause, 0});
}

double LivePhoneLoop::scored_until() const { return impl_->frame_time(impl_->stepped); }

void LivePhoneLoop::commit(double t) {
  Impl& s = *impl_;
  size_t frames = s.committed_frames;
  while (frames < s.stepped && s.frame_time(frames) < t) ++frames;
  s.commit_frames(frames);
}

StreamPhones LivePhoneLoop::phones(double since) const {
  const Impl& s = *impl_;
  std::vector<StartedPhone> phones = started_since(s.committed, since);
  if (!s.finished) s.append(phones, s.best_path(s.committed_frames), s.stepped);
  return stream_phones(phones, s.frame_time(s.committed_frames), scored_until());
}

const LivePhonePosteriors& LivePhoneLoop::posteriors() const { return impl_->posteriors; }

}  // namespace vocalip
