#pragma once
// What synthesis requires of a timeline, checked up front so that bad labels give one clear message instead
// of a NaN or a crash further down.
#include "core/timeline.h"

namespace vocalip {

// Throws Error if the timeline is empty, has non-finite, negative, empty, unsorted or overlapping segments,
// unknown phones, or no vowel.
void check_timeline(const Timeline& timeline);

}  // namespace vocalip
