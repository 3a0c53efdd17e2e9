#pragma once
// The closures a live stream without a transcript keeps (stream/streaming_lip_sync.h). Each window finds its closures
// afresh from the regressed "closed" (synth/lip_regression.h), but the peak test reads evidence half the spacing past a
// peak, which is not scored yet when the frames around the peak are decided: a closure is often found only as its own
// frames go out, and one found from the evidence at a window's end may be gone from the next window. Either way the
// rig's mouth began to shut and opened again a frame or two later, too soon to be shut. So a closure that shapes the
// frames decided now is kept, a bilabial of every later window's timeline, and one found late is moved so that enough
// of it lies ahead to shut the mouth.
#include <vector>

namespace vocalip {

// How much of a closure found after its first frames are out lies from the first frame decided now on (GRID
// validation, bench/synthesis_accuracy --only-live: a rig's mouth shut at s26's p/b/m 93.8 %; not moved, 87.5 %; moved
// whole, kRegressedClosureSeconds, 93.8 %, but shown height r on s1 / s26 / s31 0.609 / 0.280 / 0.717 against 0.613 /
// 0.285 / 0.723).
inline constexpr double kLateClosureSeconds = 0.04;

// Adds to `kept` (centres in s, in time order) the closures of `found` (centres, in time order) that shape the frames
// decided now, from `first` to `last` (s): those that begin by `last` and end after `first`. One that began before
// `first` is moved so that kLateClosureSeconds of it lie from `first` on; one within kRegressedClosureSpacingSeconds of
// one kept is left out.
void keep_closures(std::vector<double>& kept, const std::vector<double>& found, double first, double last);

}  // namespace vocalip
