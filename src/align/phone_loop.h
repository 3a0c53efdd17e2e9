#pragma once
// Phones from frame-level phone posteriors alone (align/phone_posteriors.h): the best path through a loop of the
// context-independent phones, each at least kPhoneLoopMinimumFrames long, with a cost for every phone entered. No
// phone language model and no second acoustic pass: the posteriors scored once serve the lips and the segmentation
// their blend weights are fitted on, for a tenth of the time of PocketSphinx's phone decoding (phone_recognition.h),
// and its phones are better than that decoding's (bench/recognised_phones.py, against the forced alignment, per 10 ms
// of speech: the aligned phone 48.3 % against 44.2 %, its lip group 58.6 / 56.0 %, p/b/m frames found 57.6 / 48.9 %
// on GRID s3, s5, s31; on the Australian English of emuR 51.1 / 44.9 %, 66.9 / 63.5 %, 84.4 / 81.1 %): `align`
// without a transcript gives them too (voice_only_phones.h).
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
