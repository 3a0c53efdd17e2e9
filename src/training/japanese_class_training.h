#pragma once
// Learning the Japanese phone classes (align/japanese_phone_classes.h) from Japanese speech with exact phone labels
// (Open JTalk's): linear discriminant analysis of the posterior-window features of each labelled frame (the class
// means and one covariance within the classes, so that each class's score is its Gaussian log-likelihood up to a
// term common to all), and the class bigram counted on the same labels.
#include <string>
#include <vector>

#include "align/japanese_phone_classes.h"
#include "core/frame_posteriors.h"
#include "core/timeline.h"

namespace vocalip {

// The window (taps every step frames out to reach frames either side, each the mean over step frames) and the
// floor of the log. Chosen on held-out Open JTalk speech (tools/train_ja_phone_classes.cpp --evaluate).
inline constexpr int kJapaneseClassReachFrames = 9;
inline constexpr int kJapaneseClassStepFrames = 3;
inline constexpr double kJapaneseClassFloor = 1e-3;
// Added to the covariance's diagonal, relative to its mean diagonal.
inline constexpr double kJapaneseClassRidge = 1e-3;
// How much each frame of real English speech (GRID, english_as_japanese) weighs in the covariance within the classes
// against one of Open JTalk's (JapaneseClassSums::solve's spread). Chosen on ja-speech (tools/train_ja_phone_classes.cpp
// --grid-weight; docs/voice-only.md, Japanese).
inline constexpr double kJapaneseClassGridWeight = 3;
// How much each frame of real Japanese speech (ja-speech, forced-aligned to its transcript) weighs against one of
// Open JTalk's, in the class means and the covariance. Chosen on ja-speech, leaving each of its folders out in turn.
inline constexpr double kJapaneseClassRealWeight = 30;

// The classes: the five vowels, the devoiced i and u, N, cl, the pause, and the consonants grouped by place as the
// lips and the English phones see them (bilabial nasal and stops apart, since they sound apart). Each phone of
// data/phones/ja.tsv (and Open JTalk's: pau, devoiced A E O) has one; "" for a phone not known.
std::string japanese_phone_class(const std::string& phone);

// Classes and phones, inputs and window set, no coefficients or transitions.
JapanesePhoneClasses japanese_class_layout(std::vector<std::string> inputs, int reach = kJapaneseClassReachFrames,
                                           int step = kJapaneseClassStepFrames, double floor = kJapaneseClassFloor);

// An English (en-us) phone timeline, as from the forced aligner, written as the Japanese phones each phone is heard
// as, so that real English speakers teach the classes how real voices look (JapaneseClassSums::add): vowels by
// quality (AA AE AH a, IY IH i, UW UH u, EH e, AO o), the diphthongs split in halves (AY a i, AW a u, EY e i, OW o u,
// OY o i), consonants by place (V f, Z s, ZH JH CH sh, D t, L r, NG N, G k, HH h); ER, TH and DH, which Japanese
// lacks, stay as they are (no class has them: their frames are not learnt from).
Timeline english_as_japanese(const Timeline& english);

// The class index of each frame (the label segment its time falls in), -1 where none.
std::vector<int> japanese_frame_classes(const FramePosteriors& posteriors, const Timeline& labels,
                                        const JapanesePhoneClasses& layout);

class JapaneseClassSums {
 public:
  explicit JapaneseClassSums(JapanesePhoneClasses layout);
  // Adds every labelled frame of one utterance, each counted weight times, and (if phonotactics) its class sequence's
  // transitions (not for English speech: its phone order is not Japanese).
  void add(const FramePosteriors& posteriors, const Timeline& labels, double weight = 1, bool phonotactics = true);
  // The coefficients and the transitions (add-half smoothed). With spread, its frames' scatter about its own class
  // means joins the covariance within the classes (and only that: other speech, other voices, without moving the
  // class means or the phonotactics). Throws Error if a class has no frame.
  JapanesePhoneClasses solve(double ridge = kJapaneseClassRidge, const JapaneseClassSums* spread = nullptr) const;
  double frames() const { return total_; }
  const JapanesePhoneClasses& layout() const { return layout_; }

 private:
  std::vector<double> class_means() const;     // features x classes, column-major (0 for a class with no frame)
  std::vector<double> within_scatter() const;  // the frames' scatter about their class's mean, features x features
  JapanesePhoneClasses layout_;
  double total_ = 0;
  std::vector<double> counts_, sums_, scatter_, transitions_;  // per class; classes x d; d x d; classes x classes
};

}  // namespace vocalip
