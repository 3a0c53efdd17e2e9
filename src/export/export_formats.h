#pragma once
// Internal to export/: each format's writer, and what several of them share. The writers take an animation
// that exporter.cpp has checked (rows agree with targets, values finite, at least one frame, duration > 0).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "export/animation.h"
#include "export/exporter.h"

namespace vocalip::export_detail {

// Throws Error for an inconsistent animation (see export_bytes); the writers below take checked ones.
void check_animation(const Animation& animation);

std::string write_animation_json(const Animation& animation);
std::string write_animation_csv(const Animation& animation);
std::string write_vmd(const Animation& animation, const ExportOptions& options);
std::string write_live2d_motion(const Animation& animation, const ExportOptions& options);
std::string write_rhubarb_json(const Animation& animation, const ExportOptions& options);
std::string write_rhubarb_tsv(const Animation& animation);
std::string write_vrma(const Animation& animation, const ExportOptions& options);

// The weights' frame times up to the duration, then the duration itself: the sample times of the keyframe
// formats, whose curves run from 0 to the end of the audio.
std::vector<double> sample_times(double fps, double duration);
// The weight of a target at time t: linear between frames, the first and last frame held beyond the ends.
double weight_at(const WeightTrack& track, size_t target, double t);
// Index of the target in the track, if it has one by that name.
std::optional<size_t> target_index(const WeightTrack& track, std::string_view name);
// Whether a target is one of the five vowels a i u e o (rather than an extra rig shape).
bool is_vowel_target(std::string_view target);
// "'x', 'y', 'z'": the track's targets, for error messages.
std::string target_list(const WeightTrack& track);

// The VRM expression preset of each vowel target (data/export/vrm_expressions.tsv): a -> aa (VRM 1.0), a (0.x).
struct VrmPreset {
  std::string target, vrm1, vrm0;
};
const std::vector<VrmPreset>& vrm_presets();

// value rounded to a number of decimals, so that files carry no more digits than the data has.
double rounded(double value, int decimals);
// value with a fixed number of decimals, trailing zeros dropped ("0.25", "1", "0"), independent of the locale.
std::string decimal_text(double value, int decimals);

}  // namespace vocalip::export_detail
