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

// The classes: the five vowels, the devoiced i and u, N, cl, the pause, and the consonants grouped by place as the
// lips and the English phones see them (bilabial nasal and stops apart, since they sound apart). Each phone of
// data/phones/ja.tsv (and Open JTalk's: pau, devoiced A E O) has one; "" for a phone not known.
std::string japanese_phone_class(const std::string& phone);

// Classes and phones, inputs and window set, no coefficients or transitions.
JapanesePhoneClasses japanese_class_layout(std::vector<std::string> inputs, int reach = kJapaneseClassReachFrames,
                                           int step = kJapaneseClassStepFrames, double floor = kJapaneseClassFloor);

// The class index of each frame (the label segment its time falls in), -1 where none.
std::vector<int> japanese_frame_classes(const FramePosteriors& posteriors, const Timeline& labels,
                                        const JapanesePhoneClasses& layout);

class JapaneseClassSums {
 public:
  explicit JapaneseClassSums(JapanesePhoneClasses layout);
  // Adds every labelled frame of one utterance, and its class sequence's transitions.
  void add(const FramePosteriors& posteriors, const Timeline& labels);
  // The coefficients and the transitions (add-half smoothed). Throws Error if a class has no frame.
  JapanesePhoneClasses solve(double ridge = kJapaneseClassRidge) const;
  double frames() const { return total_; }

 private:
  JapanesePhoneClasses layout_;
  double total_ = 0;
  std::vector<double> counts_, sums_, scatter_, transitions_;  // per class; classes x d; d x d; classes x classes
};

}  // namespace vocalip
