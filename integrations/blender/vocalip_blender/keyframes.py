"""Keyframe reduction, the same as vocalip's exporters do (src/export/keyframes.cpp): a weight sampled every
frame becomes the few keys from which linear interpolation gives every sample back within a tolerance."""

import math


def keyframes_within(values, tolerance):
    """Indices of the samples to keep, ascending, always the first and the last. Greedy, one pass: each key
    reaches as far as one line can, found by narrowing the window of slopes that still pass every sample."""
    if not values:
        return []
    kept = [0]
    anchor = 0
    lowest, highest = -math.inf, math.inf
    for j in range(1, len(values)):
        slope = (values[j] - values[anchor]) / (j - anchor)
        if not lowest <= slope <= highest:
            # No line from the anchor reaches j: the last sample that could be reached becomes a key.
            anchor = j - 1
            kept.append(anchor)
            lowest, highest = -math.inf, math.inf
        distance = j - anchor
        lowest = max(lowest, (values[j] - tolerance - values[anchor]) / distance)
        highest = min(highest, (values[j] + tolerance - values[anchor]) / distance)
    if kept[-1] != len(values) - 1:
        kept.append(len(values) - 1)
    return kept
