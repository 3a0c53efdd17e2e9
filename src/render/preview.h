#pragma once
// The preview video's frames: a face whose mouth shows the lips the blend weights reproduce, and under it an
// optional strip with the phone and word timeline and the weight curves around the current time. Drawing is a pure
// function of the content and the frame number, so any frame can be drawn alone (and tested alone).
#include <cairo.h>

#include <cstddef>

#include "core/timeline.h"
#include "synth/lip_trajectory.h"
#include "synth/weight_track.h"

namespace vocalip {

struct PreviewContent {
  Timeline timeline;
  WeightTrack weights;          // frame k at k / weights.fps; the frame rate of the preview
  LipTrajectory mouth;          // sum_n K_n w_n: what a rig driven by the weights shows, not the raw estimate
  double duration = 0;          // seconds: the audio's length, else the timeline's end
  double full_open_height = 1;  // the mouth height drawn widest open: the largest target's (K_n) height
};

struct PreviewLayout {
  int width = 640;   // pixels
  int height = 480;
  bool strip = true;  // the phones, words and weight curves under the face
};

// Frames of a preview of `duration` seconds at `fps`: frame k shows time k / fps and lasts 1 / fps, and the
// last frame is the one during which the audio ends, so the video is never shorter than the audio and at most
// one frame longer (ceil, less a nanosecond of slack so that an exact multiple does not gain a frame).
size_t preview_frame_count(double duration, double fps);

// Pixel rectangle that holds the mouth at any opening: where a test measures it.
struct PixelBox {
  int x = 0, y = 0, width = 0, height = 0;
};
PixelBox preview_mouth_box(const PreviewLayout& layout);

// Draws frame `frame` of the preview into `surface`, a CAIRO_FORMAT_ARGB32 image surface of layout's size.
void draw_preview_frame(cairo_surface_t* surface, const PreviewContent& content, const PreviewLayout& layout, size_t frame);

}  // namespace vocalip
