#pragma once
// Rhubarb Lip Sync compatible mouth cues: the animation as a sequence of the nine mouth drawings that 2D
// animation uses (A-H and X, as Rhubarb's README defines them), for the Blender, After Effects, Godot, Spine
// and other integrations that read Rhubarb's files.
//
// Each frame of the weight track within a segment of the timeline gets the shape that
// data/export/rhubarb_shapes.tsv gives its phone or lip group: in vowels the group of the target whose weight
// dominates the frame, and where the table says so, a more open shape when the lip trajectory is open enough.
// Times outside the timeline's segments are pauses. Then, as Rhubarb does: times are whole centiseconds,
// equal neighbours merge, and a cue shorter than kMinimumCueSeconds is absorbed by the cue before it (by the
// one after it when the one before is a closed mouth, which should not be held into a vowel). A short closed
// mouth (A) instead takes what it lacks from its neighbours as far as they can spare it, so that every
// bilabial closure shows. The first and the last cue always stay.
#include <string>
#include <vector>

#include "export/animation.h"

namespace vocalip {

// Rhubarb's shortest mouth shape (7 cs): shorter ones flicker.
inline constexpr double kMinimumCueSeconds = 0.07;

struct MouthCue {
  double start = 0;  // seconds, a whole number of centiseconds
  double end = 0;
  char shape = 'X';  // A-H or X
  bool operator==(const MouthCue&) const = default;
};

// Contiguous cues from 0 to the duration truncated to centiseconds (Rhubarb's end of the recording); one
// empty X cue at 0 for a duration under 10 ms. Throws Error for a phone outside the timeline's language.
std::vector<MouthCue> mouth_cues(const Animation& animation);

}  // namespace vocalip
