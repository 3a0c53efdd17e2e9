#include "align/voice_only_phones.h"

#include "align/japanese_phone_decoder.h"
#include "align/phone_loop.h"
#include "align/phone_posteriors.h"
#include "align/phone_recognition.h"  // narrow_band
#include "align/recognition_confidence.h"
#include "core/error.h"

namespace vocalip {

VoiceOnlyPhones voice_only_phones(const Audio& input, Language language, bool for_synthesis, const Progress& progress,
                                  PhonePosteriorScorer* scorer) {
  std::optional<Audio> resampled;
  if (input.sample_rate != kAlignSampleRate && !input.samples.empty())
    resampled = to_mono_resampled(input.samples, 1, input.sample_rate);
  const Audio& audio = resampled ? *resampled : input;
  VoiceOnlyPhones out;
  // Digital silence: one pause. (The acoustic model hears a vowel in all-zero frames, OY at 0.3; load_audio turns
  // such files away, but a caller's samples may be silent.)
  if (is_silent(input) && input.duration() > 0) {
    out.timeline.recognised = true;
    out.timeline.language = language;
    out.timeline.segments.push_back({0, input.duration(), kPause, ""});
    if (progress) progress(1.0);
    return out;
  }
  if (input.samples.empty() || input.sample_rate <= 0) throw Error("the audio is empty: there is nothing to recognise");
  // The scoring is nearly all of the work: its progress, less the end, which comes after the search below.
  const Progress scoring = [&](double done) {
    if (progress) progress(std::min(done, 0.99));
  };
  FramePosteriors posteriors =
      scorer ? scorer->score(audio, kPosteriorScale, scoring) : PhonePosteriorScorer().score(audio, kPosteriorScale, scoring);
  bool unsure = false;
  if (language == Language::English) {
    // A loop over the posteriors; its phones are also the better phones for `align` (bench/recognised_phones.py: more
    // frames of the aligned phone, of its lip group and of p/b/m than PocketSphinx's phone decoding gives).
    out.timeline = phone_loop_timeline(posteriors, input.duration());
    unsure = sound_in_pauses(audio, out.timeline) > kUnsurePauseShare;
    if (for_synthesis) out.posteriors = std::move(posteriors);  // the lips are regressed from them
  } else {
    // Japanese phone classes decoded from the same posteriors (japanese_phone_decoder.h); the lips come from the
    // phones, as with a transcript (the English lip regression does not tell Japanese vowels apart, and its closures
    // fall at pauses and k/t, not at Japanese m: docs/voice-only.md, Japanese).
    out.timeline = decode_japanese_phones(posteriors, input.duration());
    unsure = recognition_unsure(audio, posteriors);  // the Japanese classes hear much of music as speech: the loop does not
  }
  if (progress) progress(1.0);
  if (narrow_band(audio)) out.warnings.push_back(kNarrowBandWarning);
  if (unsure) out.warnings.push_back(kUnsureRecognitionWarning);
  out.timeline.low_confidence = !out.warnings.empty();
  return out;
}

}  // namespace vocalip
