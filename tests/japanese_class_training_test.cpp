// Learning the Japanese phone classes (training/japanese_class_training.h): English speech read as Japanese phones,
// and other speech joining only the covariance within the classes.
#include "training/japanese_class_training.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"

namespace vocalip {
namespace {

Timeline timeline(const std::vector<PhoneSegment>& segments) {
  Timeline t;
  t.segments = segments;
  return t;
}

TEST(JapaneseClassTraining, EnglishPhonesReadAsJapaneseAndDiphthongsSplitInHalves) {
  const Timeline japanese = english_as_japanese(
      timeline({{0, 0.2, "sil", ""}, {0.2, 0.3, "B", "bye"}, {0.3, 0.5, "AY", "bye"}, {0.5, 0.6, "ER", "her"}}));
  EXPECT_EQ(japanese.language, Language::Japanese);
  const std::vector<std::string> phones = {"sil", "b", "a", "i", "ER"};
  ASSERT_EQ(japanese.segments.size(), phones.size());
  for (size_t i = 0; i < phones.size(); ++i) EXPECT_EQ(japanese.segments[i].phone, phones[i]) << i;
  EXPECT_DOUBLE_EQ(japanese.segments[2].end, 0.4);
  EXPECT_EQ(japanese.segments[3].start, japanese.segments[2].end);
  EXPECT_EQ(japanese.segments[3].end, 0.5);
  EXPECT_EQ(japanese.segments[2].word, "bye");
  // Every English phone but ER, TH and DH is heard as a Japanese phone some class has.
  for (const char* phone : {"AA", "AE", "AH", "AO", "EH", "IH", "IY", "UH", "UW", "M", "P", "F", "V", "W", "S",
                            "Z",  "SH", "ZH", "CH", "JH", "T",  "D",  "N",  "NG", "L", "R", "Y", "K", "G", "HH"})
    EXPECT_NE(japanese_phone_class(english_as_japanese(timeline({{0, 1, phone, ""}})).segments[0].phone), "") << phone;
  for (const char* phone : {"ER", "TH", "DH"})
    EXPECT_EQ(japanese_phone_class(english_as_japanese(timeline({{0, 1, phone, ""}})).segments[0].phone), "") << phone;
}

// Speech that goes through every class, 10 frames each, twice: two inputs' posteriors that depend on the class, with
// noise from a fixed sequence (seed apart).
struct Speech {
  FramePosteriors posteriors;
  Timeline labels;
};

Speech speech(const JapanesePhoneClasses& layout, double seed) {
  Speech s;
  s.posteriors.classes = {"AA", "SIL"};
  s.posteriors.frame_seconds = 0.01;
  const size_t k = layout.phones.size();
  for (size_t f = 0; f < 20 * k; ++f) {
    const size_t c = (f / 10) % k;
    const double noise = 0.05 * std::sin(double(f) * 1.7 + seed), aa = 0.05 + 0.9 * double(c) / double(k) + noise;
    s.posteriors.values.push_back(float(std::clamp(aa, 0.01, 0.99)));
    s.posteriors.values.push_back(float(std::clamp(1 - aa + noise * std::cos(double(f) + seed), 0.01, 0.99)));
    if (f % 10 == 0) s.labels.segments.push_back({double(f) * 0.01 - 0.005, double(f + 10) * 0.01 - 0.005, layout.phones[c], ""});
  }
  s.labels.segments.front().start = 0;
  return s;
}

TEST(JapaneseClassTraining, SpreadJoinsOnlyTheCovarianceWithinTheClasses) {
  const JapanesePhoneClasses layout = japanese_class_layout({"AA", "SIL"}, 1, 1);
  const Speech own = speech(layout, 0), other = speech(layout, 2);
  JapaneseClassSums sums(layout), same(layout), different(layout);
  sums.add(own.posteriors, own.labels);
  same.add(own.posteriors, own.labels, 5, false);  // the same frames weighing 5: the same covariance, so the same classes
  different.add(other.posteriors, other.labels, 5, false);
  const JapanesePhoneClasses alone = sums.solve(), with_same = sums.solve(kJapaneseClassRidge, &same),
                             with_other = sums.solve(kJapaneseClassRidge, &different);
  ASSERT_EQ(alone.coefficients.size(), layout.names.size());
  double same_difference = 0, other_difference = 0;
  for (size_t c = 0; c < alone.coefficients.size(); ++c)
    for (size_t j = 0; j < alone.features(); ++j) {
      same_difference = std::max(same_difference, std::abs(with_same.coefficients[c][j] - alone.coefficients[c][j]));
      other_difference = std::max(other_difference, std::abs(with_other.coefficients[c][j] - alone.coefficients[c][j]));
    }
  EXPECT_LT(same_difference, 1e-6);
  EXPECT_GT(other_difference, 1e-3);
  EXPECT_EQ(with_other.transitions, alone.transitions);  // the spread's phone order is not counted
  // Every class needs frames of its own: a spread cannot stand in for them.
  JapaneseClassSums empty(layout);
  EXPECT_THROW(empty.solve(kJapaneseClassRidge, &same), Error);
}

}  // namespace
}  // namespace vocalip
