#pragma once
// Blend weights by Gaussian fitting (the poster's eq. 2): the estimated lip trajectory x(t) is explained as
//   x(t) ~ sum_n K_n w_n(t),   w_n(t) = sum_m A_nm exp(-(t - p_nm)^2 / 2 sigma_nm^2),
// with the Gaussians of target n only in segments whose group target n may occupy (a vowel target: segments
// of that vowel), and one more in every run of consonants between vowels, of the vowel it leads into
// (BlendOptions::coarticulate_consonants); each centre p_nm bounded to its own share of its segment (or run),
// 0 <= A <= 1 and sigma within [min_sigma, max_sigma]. At bilabials the vowel weights are multiplied by a known closure gain, inside the
// fit, so that the rig's mouth closes there; likewise over a leading and a trailing pause, so that the mouth
// is at rest where the timeline starts and ends. The loss is soft-L1 (a smooth absolute error, as the poster's
// |.|), minimised by Levenberg-Marquardt with iteratively reweighted normal equations; these are banded (a
// Gaussian reaches only a few segments) and solved by banded Cholesky. The fit runs in windows split at pauses
// longer than two Gaussians reach (7 max_sigma), where nothing moves, so its cost is linear in the length of
// the speech.
#include <string>
#include <vector>

#include "core/timeline.h"
#include "model/unit_model.h"
#include "synth/bilabial_closure.h"
#include "synth/lip_trajectory.h"
#include "synth/weight_track.h"

namespace vocalip {

struct BlendTarget {
  std::string name;
  LipSample shape;                  // K_n: the rig shape's lip displacement in model units
  std::vector<std::string> groups;  // segment groups its Gaussians may sit in (lip groups / vowel targets)
  bool operator==(const BlendTarget&) const = default;
};

// A stretch of the timeline as eq. 2 sees it: group is the vowel target of a vowel (each half of a
// diphthong is its own segment), the lip group of a consonant, or "sil".
struct BlendSegment {
  double start = 0;
  double end = 0;
  std::string group;
};

struct BlendOptions {
  // Defaults chosen on a development split of the GRID s1 training data (before issue 11; synthesis_accuracy --set
  // now tries them on the leave-one-speaker-out validation).
  double loss_scale = 0.05;  // soft-L1 knee, model units: errors beyond it count linearly
  // Of width errors in the loss, relative to height errors. The vowel targets span only a few directions of
  // (width, height), so much of the trajectory's width cannot be shown; weighting it fully bends the heights
  // towards width errors the rig cannot fix anyway (s1 development, with the consonants' Gaussians: shown
  // height r 0.805 at 0.1, 0.804 at 0.25, 0.807 at 0.5, 0.805 at 1; width r 0.352, 0.375, 0.392, 0.393). With
  // consonant_targets, on the leave-one-speaker-out validation (pooled speech-frame r shown, height / width): 0.3
  // 0.743 / 0.544, 0.5 0.739 / 0.556, 0.7 0.731 / 0.567; s4 adapted on half of grid-adapt 0.812, 0.809, 0.805;
  // Japanese voice alone against the transcript's weights (bench/japanese_voice_only) offline 61.2 %, 64.1 % at 0.5.
  double width_weight = 0.5;
  // A Gaussian narrower than min_sigma opens or closes the mouth faster than lips move; one wider than
  // max_sigma blurs neighbouring syllables together and opens the mouth in the short pauses around them
  // (development: shown height r 0.803 at 0.12, 0.807 at 0.16, 0.806 at 0.2; width r 0.391, 0.392, 0.394).
  double min_sigma = 0.03;
  double max_sigma = 0.16;
  // s: a segment gets one Gaussian per this much of its length, rounded (at least 1), so a vowel of 150 ms or more
  // gets two: a slow speaker's long vowel opens, holds and narrows again, and one Gaussian draws it as a single hump.
  // Leave-one-speaker-out validation, pooled speech-frame height r of what the weights show (s3, the slowest
  // speaker, vowels twice s1's length): 0.2 -> 0.764 (0.683), 0.14 -> 0.766 (0.692), 0.12 -> 0.766 (0.694),
  // 0.1 -> 0.767 (0.695), 0.07 -> 0.766 (0.699); s4 adapted on half of grid-adapt 0.847 -> 0.852; synthesis time
  // the same within 1 %.
  double gaussian_spacing = 0.1;
  // A vowel's Gaussians stay in its segment (as the poster's). Every run of consonants between vowels gets
  // one Gaussian of its own, of the vowel it leads into (of the vowel it follows where a pause or the end
  // comes next): the lips shape the coming vowel through the consonants before it (anticipatory
  // coarticulation), and without these the weights sag between vowels where the lips stay open
  // (development: shown height r 0.790 -> 0.807, width r 0.374 -> 0.392; one per consonant instead of per
  // run: about the same at 1.3 times the cost; of the vowel the consonants follow: the same height, width
  // 0.371; of both vowels: 0.775 / 0.366; letting the vowels' first and last Gaussians move into the
  // consonants instead, as an earlier version did: 0.790 / 0.374, and on top of these: no better).
  bool coarticulate_consonants = true;
  // Targets a run of consonants between two vowels also gets a Gaussian of each, beside the coming vowel's: between
  // vowels the lips spread or round by the consonants' own manner (s, t spread them; w, sh, r round them) as much as
  // by the coming vowel, and the rig shows width only through these two shapes. At a pause the run only leads into
  // or out of its vowel (loud noise into the live stream then keeps the mouth at rest). Leave-one-speaker-out
  // validation (bench/synthesis_accuracy, pooled speech-frame r of what the weights show, height / width, at
  // width_weight 0.5): the coming vowel's alone 0.738 / 0.476; i and u between two vowels 0.739 / 0.556 at 1.8 times
  // the synthesis time; in every run 0.741 / 0.573; all five in every run 0.743 / 0.584 at about 5 times; the vowel
  // before instead 0.713 / 0.478, or a 0.663 / 0.496 (these carry the last vowel's opening over, or open the
  // consonants).
  std::vector<std::string> consonant_targets = {"i", "u"};
  // The weights of targets not made for bilabials fall to 0 at every p/b/m segment, closure_lead s ahead of its middle
  // (closure_factor, synth/bilabial_closure.h), so that a rig's mouth closes there; the fit knows this and fits
  // the Gaussians to the lips as closed, instead of cutting them down afterwards.
  bool close_bilabials = true;
  double closure_lead = kClosureLeadSeconds;  // s, as LipMotionOptions::closure_lead
  // The weights rise from 0 over a leading pause / fall to 0 over a trailing one (as LipMotionOptions'
  // rest_at_start / rest_at_end: false for a window cut from a longer stream).
  bool rest_at_start = true;
  bool rest_at_end = true;
  int max_iterations = 20;
};

struct GaussianComponent {
  size_t target = 0;  // index into the targets
  double amplitude = 0, centre = 0, sigma = 0;
};

struct BlendFit {
  WeightTrack weights;                 // at the requested fps, clamped to [0, 1]
  std::vector<GaussianComponent> components;
};

// The model's five vowel targets as rig shapes. K_n is scaled up from the model's median peak to the 90th
// percentile of how far the model's units of vowel n reach along it, so that w_n = 1 is a full-strength
// vowel and the fitted weights stay within [0, 1] in practice instead of clipping on every open vowel.
std::vector<BlendTarget> vowel_blend_targets(const UnitModel& model);

// The timeline cut as eq. 2 needs it (vowels mapped to targets by the model, as lip motion does).
std::vector<BlendSegment> blend_segments(const Timeline& timeline, const UnitModel& model);

// Fits the Gaussians to the trajectory and samples the weights at frames k / fps, k = 0 .. duration * fps.
BlendFit fit_blend_weights(const LipTrajectory& trajectory, const std::vector<BlendSegment>& segments,
                           const std::vector<BlendTarget>& targets, double fps, double duration,
                           const BlendOptions& options = {});

// sum_n K_n w_n(frame): the lips the weights show.
LipTrajectory reproduce_lips(const WeightTrack& weights, const std::vector<BlendTarget>& targets);

}  // namespace vocalip
