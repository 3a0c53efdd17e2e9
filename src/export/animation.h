#pragma once
// What the export stage writes: a phoneme timeline and the animation synthesised for it, as plain data. The
// caller fills it from a SynthesisResult (timeline, weights, lip) and the audio's duration, so export needs
// nothing of synthesis but these three types.
#include "core/timeline.h"
#include "synth/lip_trajectory.h"
#include "synth/weight_track.h"

namespace vocalip {

struct Animation {
  Timeline timeline;
  WeightTrack weights;  // frame k at k / fps; targets "a" "i" "u" "e" "o", then any extra rig shapes
  LipTrajectory lip;    // the lip motion the weights animate, any sample rate (empty: a neutral mouth)
  double duration = 0;  // seconds: the length of the audio, or the end of the timeline without audio
};

}  // namespace vocalip
