#include "synth/synthesize.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "core/error.h"
#include "phones/phone_set.h"
#include "synth/expected_lip_motion.h"
#include "synth/timeline_check.h"

namespace vocalip {
namespace {

std::vector<BlendTarget> checked_targets(const UnitModel& model, const std::vector<BlendTarget>& extra) {
  std::vector<BlendTarget> targets = vowel_blend_targets(model);
  std::set<std::string> names;
  for (const BlendTarget& t : targets) names.insert(t.name);
  const std::vector<std::string>& groups = lip_groups();
  for (const BlendTarget& t : extra) {
    if (t.name.empty() || !names.insert(t.name).second)
      throw Error("extra target '" + t.name + "' needs a name of its own (the model already has a, i, u, e, o)");
    if (!std::isfinite(t.shape.width) || !std::isfinite(t.shape.height))
      throw Error("extra target '" + t.name + "' has a non-finite shape");
    if (t.groups.empty()) throw Error("extra target '" + t.name + "' names no lip group to sit in");
    for (const std::string& g : t.groups)
      if (std::find(groups.begin(), groups.end(), g) == groups.end())
        throw Error("extra target '" + t.name + "': unknown lip group '" + g + "' (see data/phones/groups.tsv)");
    targets.push_back(t);
  }
  return targets;
}

// A recognised timeline of no vowel (silence, noise, a breath: nothing was spoken) is the mouth at rest, not an
// error: without a transcript nobody claimed there was speech.
bool at_rest(const Timeline& timeline) {
  if (!timeline.recognised || timeline.segments.empty()) return false;
  const PhoneSet& set = phone_set(timeline.language);
  return std::none_of(timeline.segments.begin(), timeline.segments.end(), [&](const PhoneSegment& s) {
    auto phone = set.find(s.phone);
    return phone && phone->kind == PhoneKind::Vowel;
  });
}

// The regressed lips (at kLipMotionRate, as the expected ones), weighted against `expected` (empty at weight 1).
RegressedLips mixed_with_regression(const LipTrajectory& expected, const SynthesisOptions& options, double w, double duration) {
  const LipRegression& regression = options.regression ? *options.regression : default_lip_regression();
  if (regression.classes.empty()) throw Error("this build has no lip regression for lips from the voice alone");
  RegressedLips out = regress_lips(*options.posteriors, regression, duration);
  std::vector<LipSample>& lips = out.lips.samples;
  if (w < 1)
    for (size_t i = 0; i < lips.size(); ++i) {
      const LipSample e = expected.at(out.lips.time(i));
      lips[i] = {w * lips[i].width + (1 - w) * e.width, w * lips[i].height + (1 - w) * e.height};
    }
  return out;
}

}  // namespace

SynthesisResult synthesize(const Timeline& timeline, const UnitModel& model, const SynthesisOptions& options) {
  if (!(options.fps >= kMinFps && options.fps <= kMaxFps)) {
    std::ostringstream message;
    message << "frame rate " << options.fps << " is out of range; give an fps from " << kMinFps << " to " << kMaxFps;
    throw Error(message.str());
  }
  SynthesisResult result;
  result.targets = checked_targets(model, options.extra_targets);
  if (at_rest(timeline)) {
    const double duration = timeline.segments.back().end;
    const size_t frames = static_cast<size_t>(std::floor(duration * options.fps + 1e-9)) + 1;
    result.motion.trajectory = {0, kLipMotionRate, std::vector<LipSample>(static_cast<size_t>(duration * kLipMotionRate) + 1)};
    result.weights.fps = options.fps;
    for (const BlendTarget& t : result.targets) result.weights.targets.push_back(t.name);
    result.weights.weights.assign(result.targets.size(), std::vector<double>(frames, 0.0));
    result.lip = resample(result.motion.trajectory, options.fps, frames);
    result.reproduction = reproduce_lips(result.weights, result.targets);
    return result;
  }
  if (options.recognition_samples < 0) throw Error("internal: recognition_samples must not be negative");
  // The lip regression is learnt on English lips; the confusions are counted for each language's recogniser.
  const bool recognised_english = timeline.recognised && timeline.language == Language::English;
  const bool regressed = recognised_english && options.posteriors;
  if (regressed && !(options.regression_weight >= 0 && options.regression_weight <= 1))
    throw Error("internal: regression_weight must be within [0, 1]");
  if (!(options.transcript_regression_weight >= 0 && options.transcript_regression_weight <= 1))
    throw Error("internal: transcript_regression_weight must be within [0, 1]");
  if (regressed) check_timeline(timeline);  // lip motion checks it on the other paths

  if (regressed && options.regression_weight == 1)
    result.motion.trajectory = {};
  else if (timeline.recognised && options.recognition_samples > 0)
    result.motion = expected_lip_motion(timeline, model, options.motion,
                                        options.confusion ? *options.confusion : default_phone_confusion(timeline.language),
                                        options.recognition_samples);
  else
    result.motion = estimate_lip_motion(timeline, model, options.motion);
  // With the regression, the blend fit closes the mouth at its closures too.
  Timeline blend_timeline;
  const double duration = timeline.segments.back().end;
  if (regressed) {
    RegressedLips regressed_lips = mixed_with_regression(result.motion.trajectory, options, options.regression_weight, duration);
    result.regressed_closures = regressed_closures(timeline, regressed_lips, options.regressed_closure_threshold,
                                                   options.regressed_closure_height_weight);
    blend_timeline = with_closures(timeline, result.regressed_closures);
    result.motion.trajectory = std::move(regressed_lips.lips);
  } else if (options.posteriors && options.transcript_regression_weight > 0 && timeline.language == Language::English) {
    result.motion.trajectory =
        mixed_with_regression(result.motion.trajectory, options, options.transcript_regression_weight, duration).lips;
  }
  BlendFit fit = fit_blend_weights(result.motion.trajectory, blend_segments(regressed ? blend_timeline : timeline, model),
                                   result.targets, options.fps, duration, options.blend);
  result.weights = std::move(fit.weights);
  result.lip = resample(result.motion.trajectory, options.fps, result.weights.frames());
  result.reproduction = reproduce_lips(result.weights, result.targets);
  return result;
}

}  // namespace vocalip
