#pragma once
// Whether phones recognised from the voice alone can be trusted to be speech: music and noise are recognised without
// a crash, but the lips then move to sounds no one said. The phone loop over the frame-level phone posteriors
// (phone_loop.h) hears most of their sound as pauses (the models of silence and noise), where it hears clean speech as
// phones: so the share of a recording's sound that the loop puts in pauses says how unsure the recognition is.
// Measured on development speech, music and noise (bench/run_recognition_confidence.sh, docs/voice-only.md,
// English): English and Japanese speech at most 0.44 (all 1,065 GRID training utterances among them), music 0.70-1.00
// (0.61-1.00 over a stream's first 3 s), white, pink and brown noise that sounds 1.00.
// Other measures tried while choosing it told music from speech less well (the Japanese classes' score margin, pitch
// strength) or not at all (posterior entropy, the loop's agreement with each frame's best phone), and none told English
// from Japanese speech; nor did the measures of rhythm, phonotactics and the two languages' models' fit looked for since
// (bench/recognition_confidence.cpp, docs/voice-only.md), so speech in another language than --lang does
// not warn.
#include "audio/audio.h"
#include "core/frame_posteriors.h"
#include "core/timeline.h"

namespace vocalip {

// dBFS: quieter frames are no sound (room tone); and a frame this far below the loudest one is not counted either
// (the quiet ends of words, breaths).
inline constexpr double kSoundFloorDb = -45;
inline constexpr double kSoundRangeDb = 20;
// Above this share of its sound in pauses, a recording's recognition is unsure: between speech's largest and music's
// least on the development inputs, nearer music's (a false warning on speech costs more than a missed one on music).
inline constexpr double kUnsurePauseShare = 0.55;

// Of audio's 10 ms frames that sound (RMS at least kSoundFloorDb and within kSoundRangeDb of the loudest frame), the
// share inside pauses of `phones` (the loop's English timeline over the same audio). 0 where nothing sounds.
double sound_in_pauses(const Audio& audio, const Timeline& phones);

// sound_in_pauses of the English phone loop over posteriors (the audio's, phone_posteriors.h), above kUnsurePauseShare.
bool recognition_unsure(const Audio& audio, const FramePosteriors& posteriors);

// The one-line warning for it.
inline constexpr const char* kUnsureRecognitionWarning =
    "most of the sound is not heard as speech (music or noise?): the phones recognised from it, and the mouth moving to "
    "them, are unsure";

}  // namespace vocalip
