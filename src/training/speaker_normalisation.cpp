#include "training/speaker_normalisation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "phones/phone_set.h"

namespace vocalip {
namespace {

// A bilabial's closure may fall a video frame either side of the aligned phone (25 fps video, 10 ms phones).
constexpr double kClosureSlackSeconds = 0.04;

struct Closure {
  double width = 0;
  double height = 0;
};

// The most closed tracked frame within each bilabial of the timeline.
void collect_closures(const std::vector<ScaledFrame>& frames, const Timeline& timeline, std::vector<Closure>& out) {
  for (size_t i = 0; i < timeline.segments.size(); ++i) {
    if (lip_group(timeline, i) != "bilabial") continue;
    const PhoneSegment& s = timeline.segments[i];
    const ScaledFrame* lowest = nullptr;
    for (const ScaledFrame& f : frames)
      if (f.valid && f.time >= s.start - kClosureSlackSeconds && f.time <= s.end + kClosureSlackSeconds &&
          (!lowest || f.height < lowest->height))
        lowest = &f;
    if (lowest) out.push_back({lowest->width, lowest->height});
  }
}

void collect_speech(const std::vector<ScaledFrame>& frames, const Timeline& timeline, std::vector<double>& widths,
                    std::vector<double>& heights) {
  size_t seg = 0;
  const auto& segs = timeline.segments;
  for (const ScaledFrame& f : frames) {
    if (!f.valid) continue;
    while (seg < segs.size() && segs[seg].end <= f.time) ++seg;
    if (seg == segs.size()) break;
    if (f.time < segs[seg].start || segs[seg].phone == kPause) continue;
    widths.push_back(f.width);
    heights.push_back(f.height);
  }
}

}  // namespace

std::vector<ScaledFrame> scaled_frames(const LipTrack& track) {
  std::vector<ScaledFrame> out;
  out.reserve(track.frames.size());
  for (const LipFrame& f : track.frames) out.push_back({f.time, f.width / f.face_scale, f.inner_height / f.face_scale, f.valid});
  return out;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  double pos = q * static_cast<double>(values.size() - 1);
  size_t lo = static_cast<size_t>(pos);
  size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

double median(std::vector<double> values) { return quantile(std::move(values), 0.5); }

SpeakerModel speaker_normalisation(const std::string& name, const std::vector<SpeakerTake>& takes) {
  std::vector<Closure> closures;
  std::vector<double> speech_width, speech_height;
  for (const SpeakerTake& take : takes) {
    collect_closures(*take.frames, *take.timeline, closures);
    collect_speech(*take.frames, *take.timeline, speech_width, speech_height);
  }
  if (speech_height.empty())
    throw Error("speaker " + name + ": no validly tracked frame during speech; check the lip tracks and their timelines");
  double w0 = 0, h0 = 0;
  if (closures.size() >= kMinClosures) {
    std::vector<double> widths, heights;
    for (const Closure& c : closures) widths.push_back(c.width), heights.push_back(c.height);
    w0 = median(widths), h0 = median(heights);
  } else {
    w0 = median(speech_width), h0 = quantile(speech_height, kClosedQuantile);
  }
  std::vector<double> width_excursion;
  for (double w : speech_width) width_excursion.push_back(std::abs(w - w0));
  const double width_scale = quantile(width_excursion, kRangeQuantile);
  const double height_scale = quantile(speech_height, kRangeQuantile) - h0;
  if (!(width_scale > 1e-4) || !(height_scale > 1e-4))
    throw Error("speaker " + name + ": the lips hardly move during speech; check the lip tracks");
  SpeakerModel speaker;
  speaker.name = name;
  speaker.neutral_width = static_cast<float>(w0);
  speaker.neutral_height = static_cast<float>(h0);
  speaker.width_scale = static_cast<float>(width_scale);
  speaker.height_scale = static_cast<float>(height_scale);
  return speaker;
}

}  // namespace vocalip
