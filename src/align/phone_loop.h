#pragma once
// Phones from frame-level phone posteriors alone (align/phone_posteriors.h): the best path through a loop of the
// context-independent phones, each at least kPhoneLoopMinimumFrames long, with a cost for every phone entered. No
// phone language model and no second acoustic pass: the posteriors scored once serve the lips and the segmentation
// their blend weights are fitted on, for a tenth of the time of PocketSphinx's phone decoding (phone_recognition.h),
// whose phones are better (its phone language model), and which `align` without a transcript and live streams use.
#include "core/frame_posteriors.h"
#include "core/timeline.h"

namespace vocalip {

inline constexpr int kPhoneLoopMinimumFrames = 3;
// nats. On the GRID validation folds (bench/synthesis_accuracy --voice-only, the lips regressed, the weights fitted on
// these phones) the shown height r is 0.636 at 4, 0.643 at 10, 0.642 at 20 (0.643 on PocketSphinx's phones).
inline constexpr double kPhoneLoopEntryCost = 10;

// English phones (ARPAbet; silence and the noise models are pauses, neighbouring equal phones one segment), contiguous
// from 0 to duration, Timeline::recognised set. No frames: one pause.
Timeline phone_loop_timeline(const FramePosteriors& posteriors, double duration, double entry_cost = kPhoneLoopEntryCost);

}  // namespace vocalip
