#pragma once
// Streaming lip sync for live avatars: audio arriving in pieces (16 kHz mono) + its transcript -> the weight
// frames of the rig's mouth shapes, each final when it is handed out, with a bounded look-ahead.
//
// Frame k (at t = k / fps) is handed out as soon as the audio up to t + lookahead has arrived, computed from
// what was known at that moment only: so the frames do not depend on how the audio is cut into pieces.
//  - Phones: incremental forced alignment (align/streaming_aligner.h). When frame k is decided, the phones up
//    to t are committed (fixed-lag decision: the search has seen about lookahead - 0.05 s of audio past t, the
//    rest of the look-ahead being the acoustic front end's own delay); what lies beyond t is provisional: the
//    best path's phones to the newest scored frame, then the transcript's next phones at nominal durations.
//  - Synthesis: synthesize() (the offline stage, unchanged) on a window of that timeline: the committed phones
//    of the last `history` seconds before t, the provisional ones after it. Its frames at t are handed out,
//    blended into what was handed out before (the difference to the last frame out decays with time constant
//    seam_seconds), so the output has no jump where one window's result meets the next.
//  - English: the live phone posteriors (align/live_phone_posteriors.h) are scored as the audio arrives, and the lips
//    regressed from them by the live lip regression (default_live_lip_regression()) make
//    SynthesisOptions::transcript_regression_weight of the window's lips, as `animate` mixes the offline regression's.
// Cost per frame out is bounded whatever the stream's length: one synthesis of about history + 0.5 s of
// timeline (at 30 fps one a frame; frames decided at one moment share one), plus the acoustic scoring and
// search of the audio (as the offline aligner's, per 10 ms frame). Memory is bounded too (the committed
// phones aside: a few bytes each).
//
// Without a transcript (English), the lips come from the voice alone as offline (`vocalip animate AUDIO`): regressed
// from the live phone posteriors (align/live_phone_posteriors.h) by the live lip regression (synth/lip_regression.h,
// default_live_lip_regression()), whose taps reach ahead only to the newest posterior scored when the frame is
// decided; the blend weights are fitted on the phones of a fixed-lag phone loop over the same posteriors
// (align/live_phone_loop.h, committed as the aligner's), with a bilabial at each clear peak of the regression's
// "closed"; a closure that shapes the frames out is kept for the windows after (stream/kept_closures.h), so that a
// closure found late still shuts the mouth. Each window holds live_recognition_history seconds before the frame.
// Japanese: the Japanese phone classes decoded from the same live posteriors (align/streaming_japanese_decoder.h),
// synthesised as they are found, each window's result taking over fast (japanese_live_seam_seconds) near a bilabial so
// that one decoded late still shuts the mouth, slower elsewhere (japanese_live_open_seam_seconds); the running cepstral
// mean starts from Japanese speech's (japanese_cepstral_mean_prior()).
//
// One object per stream; the unit model is shared and const (many streams may share one). No global state.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "align/aligner.h"
#include "align/japanese_phone_classes.h"
#include "model/unit_model.h"
#include "synth/synthesize.h"
#include "text/transcript.h"

namespace vocalip {

inline constexpr double kMaxLookahead = 2;  // s

struct StreamOptions {
  double lookahead = 0.15;     // s, 0 .. kMaxLookahead: frame at t out once the audio to t + lookahead is in
  double history = 2;          // s of committed phones before the frame that each synthesis window holds
  double seam_seconds = 0.05;  // s: how fast a new window's result takes over from the frames already out
  SynthesisOptions synthesis;  // fps, rig targets and the synthesis stage's own options
  AlignerOptions aligner;
  Language recognised_language = Language::English;  // without a transcript: the phones recognised
  // Japanese without a transcript: the phone classes decoded (null: default_japanese_phone_classes()); they must
  // outlive the stream. Another table measures the stream fairly where the embedded one has learnt the speech.
  const JapanesePhoneClasses* japanese_classes = nullptr;
  // English: the live lip regression (null: default_live_lip_regression()), for the lips from the voice alone and
  // for the share of them mixed in with a transcript.
  const LipRegression* live_regression = nullptr;
  // Without a transcript, English: the seam time and the regressed closures' threshold (SynthesisOptions::
  // regressed_closure_threshold) instead of seam_seconds and synthesis's. A closure is often found only a window or
  // two before its frame (the regression sees 90 ms ahead), and a slow seam then keeps the mouth from shutting (GRID
  // validation, bench/synthesis_accuracy --only-live: a rig's mouth shut at the transcript's p/b/m per speaker, pooled
  // height r trajectory / shown: seam 0.05 s and threshold 0.3 68.6-100 %, 0.656 / 0.621; 0.03 s and 0.25 68.8-100 %,
  // 0.658 / 0.616; 0.02 s and 0.2 75-100 %, 0.659 / 0.600, every speaker but s26 at least 92 %; with the evidence less
  // half the regressed height, SynthesisOptions::regressed_closure_height_weight: 0.1 75-100 %, 0.659 / 0.621, s31
  // 85.7 %; 0.05 81.2-100 %, 0.659 / 0.622, every speaker but s26 at least 91.4 %; with the closures kept,
  // stream/kept_closures.h: 91.4-100 %, 0.659 / 0.620).
  double live_seam_seconds = 0.02;
  double live_closure_threshold = 0.05;
  // Without a transcript, Japanese: the seam time instead of seam_seconds. The seam keeps the frames out near what the
  // windows before showed, so a bilabial that the decoder's provisional phones have only shortly before its frames go
  // out shut the mouth too late or not at all (ja-speech, bench/japanese_voice_only --classes-by-folder, each folder
  // decoded with a class table that left it out: vowel / pooled r / shut at m/b/p: 0.05 s 55.8 % / 0.585 / 47.8 %;
  // 0.04 s 55.8 % / 0.583 / 55.2 %; 0.03 s 55.1 % / 0.578 / 62.7 %, as offline; 0.02 s 54.4 % / 0.571 / 62.7 %).
  double japanese_live_seam_seconds = 0.03;
  // ... and that seam only near a bilabial of the window (within 0.1 s of the frames out); elsewhere this one, as slow
  // as the vowels measure best (ja-speech as above, with the Japanese cepstral prior: vowel / r / shut at m/b/p 0.03 s
  // everywhere 55.5 % / 0.582 / 64.2 %; 0.05 s away from the bilabials 56.2 % / 0.587 / 64.2 %; without the prior
  // 55.1 % / 0.578 / 62.7 % -> 55.5 % / 0.582 / 62.7 %, 0.08 s 55.2 % / 0.580 / 61.2 %).
  double japanese_live_open_seam_seconds = 0.05;
  // Without a transcript, Japanese: the running cepstral mean's start (null: japanese_cepstral_mean_prior()); it must
  // outlive the stream.
  const std::vector<float>* japanese_cepstral_prior = nullptr;
  // Without a transcript, the s of phones before the frame that each window holds, instead of `history`: the
  // window's cost grows with its length, and the regressed lips need none of it (GRID validation, live height r
  // trajectory / shown at seam 0.05 s and threshold 0.3: 0.5 s 0.656 / 0.623, 1 s 0.655 / 0.623; with the expected
  // lips of before, 2 s 0.426 / 0.417, 0.5 s 0.434 / 0.419).
  double live_recognition_history = 0.5;
};

struct StreamFrame {
  size_t index = 0;             // frame k: at k / fps
  double time = 0;              // seconds
  std::vector<double> weights;  // in [0, 1], one per target, in targets() order (as synthesize()'s WeightTrack)
  LipSample lip;                // the estimated lip motion at the frame (model units, as SynthesisResult::lip)
};

class StreamingLipSync {
 public:
  // Throws Error for options out of range, a transcript without phones, and what synthesize() rejects.
  StreamingLipSync(const UnitModel& model, const Transcript& transcript, const StreamOptions& options = {});
  // Without a transcript: phones by recognition, of options.recognised_language.
  explicit StreamingLipSync(const UnitModel& model, const StreamOptions& options = {});
  ~StreamingLipSync();
  StreamingLipSync(StreamingLipSync&&) noexcept;
  StreamingLipSync& operator=(StreamingLipSync&&) noexcept;

  const std::vector<std::string>& targets() const;

  // The next samples, of any count (16 kHz mono; float in [-1, 1]); returns the frames that became final.
  std::vector<StreamFrame> push(std::span<const std::int16_t> samples);
  std::vector<StreamFrame> push(std::span<const float> samples);
  // The audio has ended: the rest of the frames, through the last one at or before the end, as synthesize()
  // counts them (floor(duration * fps) + 1 in all). Throws Error if no audio came at all. Call once.
  std::vector<StreamFrame> finish();

  double received_seconds() const;
  // The phones committed so far (after finish(): the whole stream's), from 0: what the frames out were made of.
  Timeline timeline() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vocalip
