#pragma once
// A speaker's neutral mouth and range, from their own lips and timelines: what turns measured lips into the model's
// units (model/unit_model.h: displacement from the neutral, divided by the range).
//
// The neutral is the closed mouth, found where the lips must close: the lowest inner height within each bilabial (p b
// m) of the timelines, the median over them, and the width there. It is not the leading silence: many people rest
// with their lips apart (GRID s2, s4, s5 read 0.13-0.21 interocular units at rest against 0.02 at b/p). The range is
// the spread of the lips in speech: how far above the closed mouth the top kRangeQuantile of speech heights reach,
// and how far the width strays from the neutral width. A speaker with too few bilabials falls back to the low end of
// the spread (kClosedQuantile of speech heights).
#include <string>
#include <vector>

#include "core/timeline.h"
#include "model/unit_model.h"
#include "tracks/lip_track.h"

namespace vocalip {

// Lips divided by the interocular distance: comparable across video sizes and speakers.
struct ScaledFrame {
  double time = 0;
  double width = 0;
  double height = 0;
  bool valid = false;
};

std::vector<ScaledFrame> scaled_frames(const LipTrack& track);

// One utterance of the speaker: scaled lips and the timeline on their clock.
struct SpeakerTake {
  const std::vector<ScaledFrame>* frames = nullptr;
  const Timeline* timeline = nullptr;
};

inline constexpr double kRangeQuantile = 0.95;
inline constexpr double kClosedQuantile = 0.05;
inline constexpr size_t kMinClosures = 3;

// SpeakerModel with name, neutral and scales set (counts left at 0). Throws Error naming the speaker when no frame of
// speech is validly tracked or the lips hardly move.
SpeakerModel speaker_normalisation(const std::string& name, const std::vector<SpeakerTake>& takes);

// Robust statistics the trainer shares.
double quantile(std::vector<double> values, double q);
double median(std::vector<double> values);

}  // namespace vocalip
