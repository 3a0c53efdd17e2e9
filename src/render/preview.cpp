#include "render/preview.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

namespace vocalip {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFaceShareWithStrip = 0.68;  // of the frame's height; the strip takes the rest
constexpr double kStripSeconds = 2;            // time shown across the strip, the current time in its middle
constexpr double kMouthWidthGain = 0.6;        // half width = base * (1 + gain * width / full_open_height)

struct Rgb {
  double r, g, b;
};
constexpr Rgb kBackground{0.93, 0.94, 0.96};
constexpr Rgb kSkin{0.98, 0.86, 0.74};
constexpr Rgb kOutline{0.45, 0.32, 0.25};
constexpr Rgb kMouthInside{0.25, 0.05, 0.08};  // darkest thing in the mouth box: what a test counts
constexpr Rgb kLips{0.80, 0.42, 0.42};
constexpr Rgb kInk{0.15, 0.15, 0.18};
constexpr Rgb kPlayhead{0.85, 0.1, 0.1};

void set_colour(cairo_t* cr, Rgb c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

Rgb target_colour(size_t n) {
  static constexpr std::array<Rgb, 5> vowels{{{0.85, 0.2, 0.2}, {0.2, 0.6, 0.2}, {0.2, 0.35, 0.85}, {0.9, 0.55, 0.1}, {0.55, 0.25, 0.7}}};
  return n < vowels.size() ? vowels[n] : Rgb{0.5, 0.5, 0.5};
}

// The face's geometry, from the layout alone: the mouth box and the drawing must agree.
struct FaceGeometry {
  double centre_x, centre_y, radius;
  double mouth_x() const { return centre_x; }
  double mouth_y() const { return centre_y + 0.5 * radius; }
  double mouth_base_half_width() const { return 0.28 * radius; }
  double mouth_max_half_height() const { return 0.22 * radius; }
};

int face_height(const PreviewLayout& layout) {
  return layout.strip ? static_cast<int>(std::lround(layout.height * kFaceShareWithStrip)) : layout.height;
}

FaceGeometry face_geometry(const PreviewLayout& layout) {
  const double height = face_height(layout);
  return {layout.width / 2.0, height / 2.0, 0.44 * std::min<double>(layout.width, height)};
}

void ellipse_path(cairo_t* cr, double x, double y, double half_width, double half_height) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_scale(cr, half_width, half_height);
  cairo_new_sub_path(cr);
  cairo_arc(cr, 0, 0, 1, 0, 2 * kPi);
  cairo_restore(cr);
}

void draw_face(cairo_t* cr, const FaceGeometry& face, LipSample lips, double full_open_height) {
  const double r = face.radius;
  ellipse_path(cr, face.centre_x, face.centre_y, 0.8 * r, r);
  set_colour(cr, kSkin);
  cairo_fill_preserve(cr);
  set_colour(cr, kOutline);
  cairo_set_line_width(cr, 0.02 * r);
  cairo_stroke(cr);

  for (double side : {-1.0, 1.0}) {
    ellipse_path(cr, face.centre_x + side * 0.3 * r, face.centre_y - 0.25 * r, 0.07 * r, 0.1 * r);
    set_colour(cr, kInk);
    cairo_fill(cr);
  }
  // The nose in the skin's outline colour, lighter than the mouth's inside so it never counts as mouth.
  cairo_move_to(cr, face.centre_x, face.centre_y - 0.05 * r);
  cairo_line_to(cr, face.centre_x - 0.05 * r, face.centre_y + 0.15 * r);
  cairo_line_to(cr, face.centre_x + 0.02 * r, face.centre_y + 0.17 * r);
  set_colour(cr, kLips);
  cairo_set_line_width(cr, 0.015 * r);
  cairo_stroke(cr);

  // The mouth: its height follows the reproduced opening (closed lips: a line), its width the reproduced
  // spread (positive: wider, negative: rounded and narrower).
  const double scale = full_open_height > 0 ? full_open_height : 1;
  const double opening = std::clamp(lips.height / scale, 0.0, 1.0);
  const double spread = std::clamp(1 + kMouthWidthGain * lips.width / scale, 0.4, 1.6);
  const double half_width = face.mouth_base_half_width() * spread;
  const double half_height = face.mouth_max_half_height() * opening;
  const double lip_line = 0.035 * r;
  if (half_height > 0.5) {
    ellipse_path(cr, face.mouth_x(), face.mouth_y(), half_width, half_height);
    set_colour(cr, kMouthInside);
    cairo_fill_preserve(cr);
  } else {
    cairo_move_to(cr, face.mouth_x() - half_width, face.mouth_y());
    cairo_line_to(cr, face.mouth_x() + half_width, face.mouth_y());
  }
  set_colour(cr, kLips);
  cairo_set_line_width(cr, lip_line);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_stroke(cr);
}

// The phones and the weight curves from kStripSeconds / 2 before to after `time`, with a playhead at `time`.
void draw_strip(cairo_t* cr, const PreviewContent& content, const PreviewLayout& layout, double time) {
  const double top = face_height(layout);
  const double height = layout.height - top;
  const double pixels_per_second = layout.width / kStripSeconds;
  auto x_of = [&](double t) { return layout.width / 2.0 + (t - time) * pixels_per_second; };

  cairo_rectangle(cr, 0, top, layout.width, height);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_fill(cr);

  // Phones: a band of labelled boxes along the top of the strip.
  const double phone_band = 0.28 * height;
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, std::max(8.0, 0.34 * phone_band));
  cairo_set_line_width(cr, 1);
  for (const PhoneSegment& segment : content.timeline.segments) {
    const double x0 = x_of(segment.start), x1 = x_of(segment.end);
    if (x1 < 0 || x0 > layout.width) continue;
    const bool pause = segment.phone == kPause;
    cairo_rectangle(cr, x0, top, x1 - x0, phone_band);
    cairo_set_source_rgb(cr, pause ? 0.85 : 0.92, pause ? 0.85 : 0.95, pause ? 0.85 : 1.0);
    cairo_fill_preserve(cr);
    set_colour(cr, kInk);
    cairo_stroke(cr);
    if (pause) continue;
    cairo_text_extents_t extents;
    cairo_text_extents(cr, segment.phone.c_str(), &extents);
    if (extents.x_advance > x1 - x0) continue;  // a label wider than its phone would overlap its neighbours
    cairo_move_to(cr, (x0 + x1 - extents.x_advance) / 2, top + phone_band / 2 + extents.height / 2);
    cairo_show_text(cr, segment.phone.c_str());
  }

  // Words: a band under the phones, one box per run of phones of the same word, so that a user finds the
  // line's text in the timeline. (Consecutive repeats of one word, "the the", share a box: the timeline
  // keeps each phone's word, not its position in the transcript.)
  const double word_top = top + phone_band;
  const double word_band = 0.18 * height;
  cairo_set_font_size(cr, std::max(8.0, 0.55 * word_band));
  // cairo's text calls draw every glyph from one font, with no fallback: Japanese words get a font that has
  // kana and kanji (IPA Gothic, installed by the setup script; fontconfig picks a near one if it is absent).
  auto select_font_for = [cr](const std::string& text) {
    const bool ascii = std::all_of(text.begin(), text.end(), [](char c) { return static_cast<unsigned char>(c) < 0x80; });
    cairo_select_font_face(cr, ascii ? "sans-serif" : "IPAGothic", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  };
  for (size_t i = 0; i < content.timeline.segments.size();) {
    const std::string& word = content.timeline.segments[i].word;
    size_t end = i + 1;
    while (end < content.timeline.segments.size() && content.timeline.segments[end].word == word) ++end;
    const double x0 = x_of(content.timeline.segments[i].start), x1 = x_of(content.timeline.segments[end - 1].end);
    i = end;
    if (word.empty() || x1 < 0 || x0 > layout.width) continue;
    cairo_rectangle(cr, x0, word_top, x1 - x0, word_band);
    cairo_set_source_rgb(cr, 0.97, 0.97, 0.90);
    cairo_fill_preserve(cr);
    set_colour(cr, kInk);
    cairo_stroke(cr);
    select_font_for(word);
    cairo_text_extents_t extents;
    cairo_text_extents(cr, word.c_str(), &extents);
    if (extents.x_advance > x1 - x0) continue;
    cairo_move_to(cr, (x0 + x1 - extents.x_advance) / 2, word_top + word_band / 2 + extents.height / 2);
    cairo_show_text(cr, word.c_str());
  }

  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  // Weight curves: 0 at the bottom of the strip, 1 just under the word band.
  const WeightTrack& track = content.weights;
  const double curve_bottom = layout.height - 4;
  const double curve_height = curve_bottom - (word_top + word_band + 4);
  const long first = std::max(0L, static_cast<long>(std::floor((time - kStripSeconds / 2) * track.fps)));
  const long last = std::min(static_cast<long>(track.frames()) - 1, static_cast<long>(std::ceil((time + kStripSeconds / 2) * track.fps)));
  cairo_set_line_width(cr, 2);
  cairo_set_font_size(cr, std::max(8.0, 0.12 * height));
  for (size_t n = 0; n < track.weights.size(); ++n) {
    set_colour(cr, target_colour(n));
    for (long j = first; j <= last; ++j) {
      const double x = x_of(static_cast<double>(j) / track.fps), y = curve_bottom - track.weights[n][j] * curve_height;
      if (j == first) cairo_move_to(cr, x, y); else cairo_line_to(cr, x, y);
    }
    cairo_stroke(cr);
    cairo_move_to(cr, 6 + 0.05 * layout.width * n, word_top + word_band + 0.14 * height);
    cairo_show_text(cr, track.targets[n].c_str());
  }

  set_colour(cr, kPlayhead);
  cairo_move_to(cr, layout.width / 2.0, top);
  cairo_line_to(cr, layout.width / 2.0, layout.height);
  cairo_stroke(cr);
}

}  // namespace

size_t preview_frame_count(double duration, double fps) {
  if (!(duration > 0) || !(fps > 0)) return 0;
  return static_cast<size_t>(std::ceil(duration * fps - 1e-9 * fps));
}

PixelBox preview_mouth_box(const PreviewLayout& layout) {
  const FaceGeometry face = face_geometry(layout);
  const double half_width = face.mouth_base_half_width() * 1.6 + 0.05 * face.radius;
  const double half_height = face.mouth_max_half_height() + 0.05 * face.radius;
  return {static_cast<int>(face.mouth_x() - half_width), static_cast<int>(face.mouth_y() - half_height),
          static_cast<int>(2 * half_width), static_cast<int>(2 * half_height)};
}

void draw_preview_frame(cairo_surface_t* surface, const PreviewContent& content, const PreviewLayout& layout, size_t frame) {
  const double time = static_cast<double>(frame) / content.weights.fps;
  cairo_t* cr = cairo_create(surface);
  set_colour(cr, kBackground);
  cairo_paint(cr);
  draw_face(cr, face_geometry(layout), content.mouth.at(time), content.full_open_height);

  char clock[32];
  std::snprintf(clock, sizeof clock, "%.2f s", time);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, std::max(10.0, 0.03 * layout.height));
  set_colour(cr, kInk);
  cairo_move_to(cr, 8, 8 + 0.03 * layout.height);
  cairo_show_text(cr, clock);

  if (layout.strip) draw_strip(cr, content, layout, time);
  cairo_destroy(cr);
  cairo_surface_flush(surface);
}

}  // namespace vocalip
