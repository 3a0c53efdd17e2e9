#pragma once
// Lip motion of a recognised timeline (no transcript). The recogniser's phones are often not the ones spoken
// (on GRID a recognised p/b/m is one 44 % of the time; a vowel frame's lip group agrees 52-61 %), and unit
// selection follows the phones it is given faithfully, with real lips that close, round or open wide: from
// recognised phones its lips matched the measured ones with height r 0.32, against 0.71 from the transcript.
// So a recognised timeline gets the lips expected under that uncertainty instead: the mean of the eq. 1
// trajectories of `samples` timelines whose phones are drawn from P(spoken | recognised) (synth/phone_confusion.h),
// segment by segment, on the recognised segmentation. On the GRID validation this moves height r to about 0.52
// (docs/voice-only.md). Deterministic: the draws come from a fixed seed.
#include "core/timeline.h"
#include "model/unit_model.h"
#include "synth/lip_motion.h"
#include "synth/phone_confusion.h"

namespace vocalip {

// The timeline with each segment's phone replaced by a draw from confusion.given (phones without a row are kept),
// neighbouring equal phones merged. `random` in [0, 1) per segment, in order.
Timeline draw_spoken_phones(const Timeline& recognised, const PhoneConfusion& confusion, const std::vector<double>& random);

// The mean trajectory (at kLipMotionRate, from 0 to the timeline's end) over `samples` drawn timelines; a draw
// without a vowel is the mouth at rest. The result's units and enforced closures are empty, its cost the mean.
// Throws Error as estimate_lip_motion does, and for samples < 1.
LipMotion expected_lip_motion(const Timeline& recognised, const UnitModel& model, const LipMotionOptions& options,
                              const PhoneConfusion& confusion, int samples);

}  // namespace vocalip
