#pragma once
// How Japanese phones look through the English phone posteriors (align/phone_posteriors.h), learnt from Japanese
// speech with known phone timings (tools/train_ja_phone_classes.cpp: Open JTalk speaking JSUT's sentences), for
// Japanese recognition from the voice alone (japanese_phone_decoder.h). The English acoustic phones mapped one to
// one onto Japanese ones recognised the vowel on 21-63 % of its frames; here each Japanese class has a linear score
// over a window of posteriors, and the classes follow JSUT's phone bigram.
//
// Features of frame f: a bias 1, then for each tap offset o and input class c, log(max(floor, m)) where m is the
// mean posterior of c over the tap_frames frames centred on f + o (frames beyond the recording repeat its first or
// last one). A class's score is its coefficients' dot product with them: linear discriminant analysis, so the score
// is the class's log-likelihood of the features up to a term common to all classes.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/frame_posteriors.h"

namespace vocalip {

struct JapanesePhoneClasses {
  std::vector<std::string> inputs;  // the posteriors' classes, in feature order
  std::vector<int> taps;            // frame offsets of the window's taps
  int tap_frames = 3;
  double floor = 1e-3;
  std::vector<std::string> names;   // the classes
  std::vector<std::string> phones;  // the Japanese phone (data/phones/ja.tsv; sil for the pause) each class is written as
  std::vector<std::vector<double>> coefficients;  // per class: the bias, then one per tap and input (tap-major)
  std::vector<double> transitions;                // classes x classes, row "from": log P(to | from), no self-loops
  size_t features() const { return 1 + taps.size() * inputs.size(); }
  bool operator==(const JapanesePhoneClasses&) const = default;
};

// Features of frames [from, to) (to clamped to the frames), row by row. The posteriors must have every input class
// (any order); throws Error naming the first one missing.
std::vector<double> japanese_class_features(const FramePosteriors& posteriors, const JapanesePhoneClasses& model, size_t from = 0,
                                            size_t to = SIZE_MAX);

// Class scores of frames [from, to), classes a row. Throws Error as japanese_class_features does.
std::vector<double> japanese_class_scores(const FramePosteriors& posteriors, const JapanesePhoneClasses& model, size_t from = 0,
                                          size_t to = SIZE_MAX);

// How many frames either side of a frame its features read.
int japanese_class_reach(const JapanesePhoneClasses& model);

// The file format (data/recognition/ja_phone_classes.tsv), '#' comments: rows "inputs NAME...", "taps OFFSET...",
// "tap_frames N", "floor X", then per class "class NAME PHONE BIAS COEFFICIENT...", then "transition FROM TO LOGP"
// for every pair of different classes. Throws Error naming the source and line.
JapanesePhoneClasses parse_japanese_phone_classes(std::string_view tsv, std::string_view source);
std::string japanese_phone_classes_tsv(const JapanesePhoneClasses& model, std::string_view comment);

// data/recognition/ja_phone_classes.tsv, parsed on first use. Throws Error if it is not embedded.
const JapanesePhoneClasses& default_japanese_phone_classes();

}  // namespace vocalip
