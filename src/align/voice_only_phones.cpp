#include "align/voice_only_phones.h"

#include "align/japanese_phone_decoder.h"
#include "align/phone_loop.h"
#include "align/phone_posteriors.h"
#include "align/phone_recognition.h"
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
  auto posteriors = [&] { return scorer ? scorer->score(audio) : PhonePosteriorScorer().score(audio); };
  bool unsure = false;
  if (for_synthesis && language == Language::English) {
    // The lips are regressed from the phone posteriors, and fitted on the phones of a loop over them.
    out.posteriors = posteriors();
    out.timeline = phone_loop_timeline(*out.posteriors, input.duration());
    unsure = sound_in_pauses(audio, out.timeline) > kUnsurePauseShare;
  } else if (language == Language::Japanese) {
    // Japanese phone classes decoded from the same posteriors (japanese_phone_decoder.h); the lips come from the
    // phones, as with a transcript (the English lip regression does not tell Japanese vowels apart).
    if (input.samples.empty() || input.sample_rate <= 0) throw Error("the audio is empty: there is nothing to recognise");
    const FramePosteriors scored = posteriors();
    out.timeline = decode_japanese_phones(scored, input.duration());
    unsure = recognition_unsure(audio, scored);  // the Japanese classes hear much of music as speech: the loop does not
    if (progress) progress(1.0);
  } else {
    out.timeline = recognise_phones(audio, {}, progress);
    // PocketSphinx's phones tell music from speech less well than the loop's (bench/run_recognition_confidence.sh),
    // so the posteriors are scored and the loop run for the check.
    unsure = !audio.samples.empty() && recognition_unsure(audio, posteriors());
  }
  if (narrow_band(audio)) out.warnings.push_back(kNarrowBandWarning);
  if (unsure) out.warnings.push_back(kUnsureRecognitionWarning);
  out.timeline.low_confidence = !out.warnings.empty();
  return out;
}

}  // namespace vocalip
