#pragma once
// The default model, built into the library from data/model/default.vocalip (trained from GRID by
// scripts/train_default_model.sh), so that synthesis needs no model file.
#include "model/unit_model.h"

namespace vocalip {

inline constexpr const char* kDefaultModelName = "model/default.vocalip";  // its name among the embedded files

// Parsed on first use, once (thread-safe). Throws Error if this build has no embedded default model or it does
// not parse; a later call tries again.
const UnitModel& default_model();

}  // namespace vocalip
