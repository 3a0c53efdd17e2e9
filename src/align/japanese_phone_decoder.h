#pragma once
// Japanese phones from the voice alone: the frame-level English phone posteriors (phone_posteriors.h) scored as
// Japanese phone classes (japanese_phone_classes.h), and the best path through them under the class bigram. Each
// class is at least minimum_frames long (a chain of states, the last one looping); entering one costs entry_cost
// plus language_weight times minus its log bigram probability. Offline (decode_japanese_phones) and live
// (streaming_japanese_decoder.h) run the same search, JapanesePhoneSearch.
#include <cstddef>
#include <vector>

#include "align/japanese_phone_classes.h"
#include "core/frame_posteriors.h"
#include "core/timeline.h"

namespace vocalip {

// Chosen on 250 held-out Open JTalk sentences (tools/train_ja_phone_classes.cpp --evaluate: the vowel on 86.0-87.1 %
// of its frames at scales 0.1-0.4, language weights 1-2, 2-4 minimum frames), the bilabial bonus on ja-speech, the
// development set (bench/japanese_voice_only: dominant vowel / weights r / mouth closed at the m/b/p: 0 nats 58.8 % /
// 0.571 / 26.9 %, 1 57.7 % / 0.578 / 49.3 %, 1.5 57.9 % / 0.584 / 59.7 %, 2 55.0 % / 0.561 / 70.1 %).
struct JapaneseDecoderOptions {
  double score_scale = 0.2;  // the class scores are log-likelihoods of correlated taps: overconfident
  double language_weight = 1;
  double entry_cost = 0;
  int minimum_frames = 3;
  // nats a frame, added to the bilabial classes' scaled scores: the mouth must shut at a p/b/m, and the classes
  // find too few of them in real speech. m gets its own: it is mostly heard as n or N, nasals as it is, where b and p
  // have a closure and a burst of their own. Chosen on ja-speech, each folder with the class table and confusions
  // that left it out (offline vowel / r / shut at m/b/p; live vowel / shut): both 1.25 (as before) 61.7 % / 0.643 /
  // 62.7 %, 55.1 % / 62.7 %; m 1.5, b/p 1 62.9 % / 0.654 / 71.6 %, 54.7 % / 67.2 % (kept; live
  // 55.9 % / 65.7 % once the live cepstral mean started from Japanese speech's); m 2, b/p 1 61.4 % / 0.641
  // / 73.1 %; m 2.25, b/p 1.25 61.4 % / 0.634 / 82.1 %, 53.1 % / 79.1 %; m 3, b/p 1.5 56.5 % / 0.607 / 86.6 %.
  double bilabial_bonus = 1;  // b and p
  double m_bonus = 1.5;       // m (and my)
};

// The Viterbi search, a frame at a time.
class JapanesePhoneSearch {
 public:
  explicit JapanesePhoneSearch(const JapanesePhoneClasses& model, const JapaneseDecoderOptions& options = {});
  // The next frame's class scores (japanese_class_scores' row).
  void advance(const double* scores);
  size_t frames() const { return frames_; }
  // The class of every frame from `from` (not before the frame last given to forget_before) to frames() on the best path so far;
  // `ended`: the audio has ended, so the path ends a class's chain (not in the middle of a class shorter than minimum_frames).
  std::vector<size_t> best_path(size_t from, bool ended = false) const;
  // The search's memory of frames before this one is let go: best_path asks for none of them again.
  void forget_before(size_t frame);

 private:
  size_t classes_, states_;
  std::vector<double> enter_, bonus_;  // classes x classes: the cost of leaving one and entering the other
  double scale_, entry_cost_;
  size_t frames_ = 0, first_kept_ = 0;
  std::vector<double> cost_, next_;
  std::vector<unsigned char> how_, left_;  // per kept frame: how each state was reached; the class left on entries
};

// Japanese phones (each class's phone; the pause "sil"), contiguous from 0 to duration, neighbouring equal phones
// one segment, Timeline::recognised and language set. No frames: one pause. Throws Error as japanese_class_scores.
Timeline decode_japanese_phones(const FramePosteriors& posteriors, double duration,
                                const JapanesePhoneClasses& model = default_japanese_phone_classes(),
                                const JapaneseDecoderOptions& options = {});

// The segments of per-frame classes (frame f of `labels` is frame first + f of the posteriors' clock): boundaries
// halfway between two frames' times, as the aligner places them; frame 0 of the clock starts at 0.
std::vector<PhoneSegment> japanese_segments(const std::vector<size_t>& labels, size_t first, double first_frame_time,
                                            double frame_seconds, const JapanesePhoneClasses& model);

}  // namespace vocalip
