#pragma once
// The shape of a p/b/m's enforced closure in time, shared by the lip motion (a trajectory the units leave open there)
// and the blend weights (every vowel weight, so that a rig's mouth shuts).
#include "core/timeline.h"

namespace vocalip {

// How much of the opening is left at time t near a bilabial segment: 0 over half the segment's length (at least
// kMinClosedSeconds, so that a frame shows it at 25 fps and up however short the p/b/m: a 10 ms P closed for 5 ms
// fell between 30 fps frames) around closure_centre, back to 1 within kClosureRampSeconds outside it (lips close or
// open in about that time; faster would be a visible snap).
inline constexpr double kClosureRampSeconds = 0.08;
inline constexpr double kMinClosedSeconds = 0.04;
// The lips are shut earlier than the middle of an aligned p/b/m: on GRID's training speakers their measured height is
// lowest 30 ms before it (flat from 50 to 10 ms before) and already rising at the middle (bench/consonant_lips.py,
// second table), while the aligner is not late (emuR's hand-labelled boundaries: +2.5 ms on average,
// bench/alignment_accuracy.cpp). So offline the closure is centred there, though never before the segment starts: on
// the leave-one-speaker-out validation the weights' height r rose 0.747 -> 0.764 (width 0.568 -> 0.556), and the
// mouth still shuts at every p/b/m of the transcript.
inline constexpr double kClosureLeadSeconds = 0.03;

// The middle of the segment less lead seconds, but not before its start.
double closure_centre(const PhoneSegment& bilabial, double lead);
double closure_factor(double t, const PhoneSegment& bilabial, double lead);
// How far from closure_centre closure_factor is below 1.
double closure_reach(const PhoneSegment& bilabial);

}  // namespace vocalip
