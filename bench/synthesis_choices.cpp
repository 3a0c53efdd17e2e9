#include "synthesis_choices.h"

#include <exception>
#include <map>
#include <string>
#include <vector>

#include "core/error.h"
#include "phones/phone_set.h"

namespace vocalip::bench {
namespace {

// The aligned phones as "posteriors" at the posteriors' frame times: 1 for the phone the frame lies in.
FramePosteriors aligned_one_hot(const Timeline& timeline, const FramePosteriors& like) {
  FramePosteriors out;
  out.first_frame_time = like.first_frame_time, out.frame_seconds = like.frame_seconds;
  out.classes.push_back(std::string("aligned ") + kPause);
  for (const PhoneInfo& p : phone_set(Language::English).phones())
    if (p.name != kPause) out.classes.push_back("aligned " + p.name);
  std::map<std::string, size_t> index;
  for (size_t c = 0; c < out.classes.size(); ++c) index[out.classes[c]] = c;
  size_t s = 0;
  for (size_t f = 0; f < like.frames(); ++f) {
    const double t = like.first_frame_time + double(f) * like.frame_seconds;
    while (s + 1 < timeline.segments.size() && timeline.segments[s].end <= t) ++s;
    std::vector<float> row(out.classes.size(), 0.0f);
    auto found = index.find("aligned " + timeline.segments[s].phone);
    row[found != index.end() ? found->second : 0] = 1;
    out.values.insert(out.values.end(), row.begin(), row.end());
  }
  return out;
}

}  // namespace

void set_choice(Choices& choices, const std::string& assignment) {
  SynthesisOptions& o = choices.synthesis;
  TrainingOptions& training = choices.training;
  AdaptationOptions& adaptation = choices.adaptation;
  RegressionChoice& regression = choices.regression;
  const size_t equals = assignment.find('=');
  if (equals == std::string::npos) throw Error("--set wants NAME=VALUE, not '" + assignment + "'");
  const std::string name = assignment.substr(0, equals);
  double value = 0;
  try {
    value = std::stod(assignment.substr(equals + 1));
  } catch (const std::exception&) {
    throw Error("--set " + name + ": '" + assignment.substr(equals + 1) + "' is not a number");
  }
  const std::map<std::string, double*> reals = {
      {"scale_prior", &o.motion.scale_prior},
      {"gradient_time_scale", &o.motion.gradient_time_scale},
      {"max_stretch", &o.motion.max_stretch},
      {"phone_mismatch_cost", &o.motion.phone_mismatch_cost},
      {"duration_mismatch_cost", &o.motion.duration_mismatch_cost},
      {"typicality_cost", &o.motion.typicality_cost},
      {"selection_temperature", &o.motion.selection_temperature},
      {"min_overlap", &o.motion.min_overlap},
      {"relax_seconds", &o.motion.relax_seconds},
      {"closed_height", &o.motion.closed_height},
      {"max_speed", &o.motion.max_speed},
      {"loss_scale", &o.blend.loss_scale},
      {"min_sigma", &o.blend.min_sigma},
      {"max_sigma", &o.blend.max_sigma},
      {"gaussian_spacing", &o.blend.gaussian_spacing},
      {"width_weight", &o.blend.width_weight},
      {"regressed_closure_threshold", &o.regressed_closure_threshold},
      {"regressed_closure_height_weight", &o.regressed_closure_height_weight},
      {"speaker_balance", &training.speaker_balance},
      {"outlier_sigmas", &training.outlier_sigmas},
      {"target_prior_peaks", &adaptation.target_prior_peaks},
      {"regression_ridge", &regression.ridge},
      {"posterior_scale", &regression.posterior_scale},
      {"loop_entry_cost", &regression.loop_entry_cost},
      {"regression_weight", &regression.weight},
      {"transcript_regression_weight", &regression.transcript_weight},
      {"live_ridge", &regression.live_ridge},
      {"live_history", &regression.live_history},
      {"live_seam", &regression.live_seam},
      {"live_closure_threshold", &regression.live_closure_threshold},
  };
  const std::map<std::string, int*> counts = {
      {"recognition_samples", &o.recognition_samples},
      {"max_iterations", &o.blend.max_iterations},
      {"max_instances_per_key", &training.max_instances_per_key},
      {"base_instances_kept", &adaptation.base_instances_kept},
      {"transcript_features", &regression.transcript_features},
      {"regression_reach", &regression.reach},
      {"regression_step", &regression.step},
      {"live_ahead", &regression.live_ahead},
      {"fewer_fold_speakers", &choices.fewer_fold_speakers},
  };
  const std::map<std::string, bool*> switches = {
      {"enforce_bilabial_closure", &o.motion.enforce_bilabial_closure},
      {"close_bilabials", &o.blend.close_bilabials},
      {"coarticulate_consonants", &o.blend.coarticulate_consonants},
  };
  if (auto r = reals.find(name); r != reals.end())
    *r->second = value;
  else if (auto c = counts.find(name); c != counts.end())
    *c->second = static_cast<int>(value);
  else if (auto b = switches.find(name); b != switches.end())
    *b->second = value != 0;
  else
    throw Error("--set: unknown option '" + name + "'");
}

FramePosteriors transcript_features(const Timeline& timeline, const FramePosteriors& posteriors, int kind) {
  if (kind == 0) return posteriors;
  const FramePosteriors one_hot = aligned_one_hot(timeline, posteriors);
  if (kind == 1) return one_hot;
  FramePosteriors out = posteriors;
  out.classes.insert(out.classes.end(), one_hot.classes.begin(), one_hot.classes.end());
  out.values.clear();
  for (size_t f = 0; f < posteriors.frames(); ++f) {
    out.values.insert(out.values.end(), posteriors.frame(f), posteriors.frame(f) + posteriors.classes.size());
    out.values.insert(out.values.end(), one_hot.frame(f), one_hot.frame(f) + one_hot.classes.size());
  }
  return out;
}

}  // namespace vocalip::bench
