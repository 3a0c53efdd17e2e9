#pragma once
// The English phone timeline of a recording without its transcript by PocketSphinx's phone recogniser
// (streaming_recogniser.h) run over the whole of it: ARPAbet phones. The commands take the phones of a loop over the
// phone posteriors instead (voice_only_phones.h: better phones, a tenth of the time); this decoding stays for the
// benches' comparisons.
#include "align/aligner.h"
#include "audio/audio.h"
#include "core/timeline.h"

namespace vocalip {

// Segments contiguous from 0 to the audio's end (pauses "sil"), words empty, Timeline::recognised and language
// set. Audio at another rate than 16 kHz is resampled. progress as Aligner::align's. Throws Error if the audio is
// empty or the recogniser's model files are missing.
Timeline recognise_phones(const Audio& audio, const AlignerOptions& options = {}, const Progress& progress = {});

// Whether the audio is narrow band (telephone: next to nothing above 4 kHz, whatever rate it is stored at), where
// the acoustic model hears fricatives and bursts: phones recognised from it are less sure (40 GRID training sentences
// at 8 kHz: the aligned vowel recognised on 37 % of vowel frames, 51 % wideband; a consonant's lip group on 35 %, 57 %
// wideband): voice_only_phones (voice_only_phones.h) marks the timeline low_confidence.
bool narrow_band(const Audio& audio);
// The one-line warning for it.
inline constexpr const char* kNarrowBandWarning =
    "the audio has next to nothing above 4 kHz (narrow band, as telephone audio): the phones recognised from it are less "
    "sure (GRID at 8 kHz: the right vowel on 37 % of vowel frames, 51 % wideband); a transcript or wideband audio does "
    "better";

}  // namespace vocalip
