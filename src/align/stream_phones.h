#pragma once
// What a live stream's phone source gives (align/streaming_aligner.h with a transcript; without one
// align/live_phone_loop.h for English, align/streaming_japanese_decoder.h for Japanese): phones fixed up to a time by a fixed-lag
// decision, provisional ones after it, and the interface both share, so that stream/ synthesises from either.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/timeline.h"

namespace vocalip {

struct StreamPhones {
  // Contiguous from the start of the committed phone containing the asked-for time to scored_until: the
  // committed phones (up to committed_until), then the best path's (provisional: more audio may change them).
  // The last one is cut at scored_until, where the audio scored so far ends.
  std::vector<PhoneSegment> segments;
  double committed_until = 0;
  double scored_until = 0;
  // With a transcript: its phones after the last one on the path, in order, with their words (times 0): what
  // is still to be said. Empty without one.
  std::vector<PhoneSegment> upcoming;
};

// How a phone source keeps its phones: each from its start to the next one's.
struct StartedPhone {
  std::string phone;
  double start = 0;
};

// The committed phones (in order) from the one containing `since` on.
std::vector<StartedPhone> started_since(const std::vector<StartedPhone>& committed, double since);
// StreamPhones of phones in order (the committed ones, then the provisional ones): each ends where the next one starts,
// the last at scored_until; phones of no length are left out.
StreamPhones stream_phones(const std::vector<StartedPhone>& phones, double committed_until, double scored_until);

class StreamPhoneSource {
 public:
  virtual ~StreamPhoneSource() = default;
  // The next samples (16 kHz mono); scores and searches every frame they complete.
  virtual void push(std::span<const std::int16_t> samples) = 0;
  // The audio has ended: scores the last frames and commits everything.
  virtual void finish() = 0;
  // Seconds: where the audio that the scored frames cover ends.
  virtual double scored_until() const = 0;
  // Fixes the phones up to time t (clamped to scored_until()); they never change again.
  virtual void commit(double t) = 0;
  // The phones from the committed one containing time `since` on, as described at StreamPhones.
  virtual StreamPhones phones(double since) const = 0;
};

}  // namespace vocalip
