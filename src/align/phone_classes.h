#pragma once
// Private to align/: the posterior of each context-independent phone in one frame, from the senone costs: the
// softmax over the phones of each one's best state log-likelihood (times a scale). What phone_posteriors.cpp gives
// for a recording and live_phone_posteriors.cpp for a live stream.
#include <cstdint>
#include <string>
#include <vector>

#include "align/acoustic_model.h"

namespace vocalip::align {

struct PhoneClasses {
  std::vector<std::string> phones;
  std::vector<PhoneHmm> hmms;  // each phone's context-independent states
  std::vector<int> senones;    // every one of those states' senones: the scorer is asked for these alone

  explicit PhoneClasses(const AcousticModel& model);
  // Appends the frame's posteriors, one per phone, to out.
  void append_posteriors(const std::int16_t* costs, double scale, std::vector<float>& out) const;
};

}  // namespace vocalip::align
