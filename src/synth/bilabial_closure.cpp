#include "synth/bilabial_closure.h"

#include <algorithm>
#include <cmath>

#include "synth/lip_motion.h"

namespace vocalip {
namespace {

double closed_half_width(const PhoneSegment& bilabial) {
  return std::max((bilabial.end - bilabial.start) / 4, kMinClosedSeconds / 2);
}

}  // namespace

double closure_centre(const PhoneSegment& bilabial, double lead) {
  return std::max(bilabial.start, (bilabial.start + bilabial.end) / 2 - lead);
}

double closure_factor(double t, const PhoneSegment& bilabial, double lead) {
  return raised_cosine((std::abs(t - closure_centre(bilabial, lead)) - closed_half_width(bilabial)) / kClosureRampSeconds);
}

double closure_reach(const PhoneSegment& bilabial) { return closed_half_width(bilabial) + kClosureRampSeconds; }

}  // namespace vocalip
