#pragma once
// A readable summary of a unit model, printed by `vocalip model info`.
#include <string>

#include "model/unit_model.h"

namespace vocalip {

// Speakers (normalisation, units found, kept, dropped and why), target shapes, the vowel -> target table,
// units per key and how many of the possible (left, vowel, right) keys have units.
std::string model_info(const UnitModel& model);

}  // namespace vocalip
