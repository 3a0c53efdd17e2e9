// Accuracy of speech-animation synthesis on real lips (issue 4): trains the unit model on the GRID training
// split, synthesises every validation utterance from its timeline, and compares with the measured lips,
// normalised the same way as the model's units. Prints one table; every row comes from this one run.
//
//   synthesis_accuracy [--grid DIR] [--development]
//
// --development is for choosing parameters without looking at the validation split: it trains on the
// training split minus every 10th utterance (positions 4, 14, ...) and evaluates on those only.
//
// Sets: held-out s1 sentences (normalised with the model's s1 neutral and range), and the held-out speakers
// s26 and s31, each normalised with its own neutral and range (computed by the model's training code from
// that speaker's lips alone: a rig or a user calibrates to their own face; no unit of theirs is used).
// Metrics over every validly tracked frame inside the timeline: pooled Pearson correlation and RMSE of
// height and of width, for the estimated trajectory (eq. 1) and for the one the weights show (sum K_n w_n,
// eq. 2); closure rate: the share of p/b/m segments whose height, within one video frame of the segment,
// reaches the closed level (the 90th percentile of the measured heights in relaxed pauses of the training
// split: as closed as the mouth is in silence). data/grid-eval is never read.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "model/grid_corpus.h"
#include "model/train.h"
#include "model/vocalic_units.h"
#include "phones/phone_set.h"
#include "synth/synthesize.h"

namespace {

using namespace vocalip;

constexpr double kEvaluationFps = 100;      // the weights are continuous; 100 fps resolves them
constexpr double kClosureToleranceSeconds = 0.04;  // one GRID video frame: timelines come from word timings
constexpr double kRelaxedPauseMargin = 0.1;  // as training: pause frames this far from speech are relaxed
constexpr double kClosedQuantile = 0.9;

struct Measured {
  std::vector<double> times;
  std::vector<LipSample> lips;  // normalised like the model's units
  std::vector<bool> valid;
};

Measured normalise(const LipTrack& track, const SpeakerModel& speaker) {
  Measured out;
  for (const LipFrame& f : track.frames) {
    out.times.push_back(f.time);
    out.lips.push_back({(f.width / f.face_scale - speaker.neutral_width) / speaker.width_scale,
                        (f.inner_height / f.face_scale - speaker.neutral_height) / speaker.height_scale});
    out.valid.push_back(f.valid);
  }
  return out;
}

struct Utterance {
  std::string set;
  TrainingUtterance data;
  Measured measured;
};

// What a method produces for one utterance: the trajectory and the lips its weights show, as functions of time.
struct Estimate {
  std::function<LipSample(double)> trajectory;
  std::function<LipSample(double)> shown;
};

struct Method {
  std::string name;
  std::function<Estimate(const Timeline&)> run;
};

class Pearson {
 public:
  void add(double x, double y) { n_ += 1, sx_ += x, sy_ += y, sxx_ += x * x, syy_ += y * y, sxy_ += x * y, se_ += (x - y) * (x - y); }
  double r() const {
    const double cov = sxy_ - sx_ * sy_ / n_, vx = sxx_ - sx_ * sx_ / n_, vy = syy_ - sy_ * sy_ / n_;
    return vx > 0 && vy > 0 ? cov / std::sqrt(vx * vy) : std::nan("");
  }
  double rmse() const { return std::sqrt(se_ / n_); }

 private:
  double n_ = 0, sx_ = 0, sy_ = 0, sxx_ = 0, syy_ = 0, sxy_ = 0, se_ = 0;
};

struct Scores {
  Pearson height[2], width[2];  // [trajectory, shown]
  size_t bilabials = 0, closed[2] = {0, 0};
};

bool is_bilabial(const Timeline& t, size_t i) { return lip_group(t, i) == "bilabial"; }

void score(const Utterance& u, const Estimate& e, double closed_level, Scores& s) {
  const Timeline& t = u.data.timeline;
  const double begin = t.segments.front().start, end = t.segments.back().end;
  for (size_t k = 0; k < u.measured.times.size(); ++k) {
    const double time = u.measured.times[k];
    if (!u.measured.valid[k] || time < begin || time > end) continue;
    const LipSample truth = u.measured.lips[k];
    const LipSample est[2] = {e.trajectory(time), e.shown(time)};
    for (int m = 0; m < 2; ++m) s.height[m].add(est[m].height, truth.height), s.width[m].add(est[m].width, truth.width);
  }
  for (size_t i = 0; i < t.segments.size(); ++i) {
    if (!is_bilabial(t, i)) continue;
    ++s.bilabials;
    for (int m = 0; m < 2; ++m) {
      double lowest = 1e9;
      for (double time : u.measured.times)
        if (time >= t.segments[i].start - kClosureToleranceSeconds && time <= t.segments[i].end + kClosureToleranceSeconds)
          lowest = std::min(lowest, (m == 0 ? e.trajectory : e.shown)(time).height);
      s.closed[m] += lowest <= closed_level;
    }
  }
}

double measured_closure_rate(const std::vector<Utterance>& set, double closed_level) {
  size_t bilabials = 0, closed = 0;
  for (const Utterance& u : set) {
    const Timeline& t = u.data.timeline;
    for (size_t i = 0; i < t.segments.size(); ++i) {
      if (!is_bilabial(t, i)) continue;
      double lowest = 1e9;
      bool any = false;
      for (size_t k = 0; k < u.measured.times.size(); ++k) {
        const double time = u.measured.times[k];
        if (!u.measured.valid[k] || time < t.segments[i].start - kClosureToleranceSeconds || time > t.segments[i].end + kClosureToleranceSeconds) continue;
        lowest = std::min(lowest, u.measured.lips[k].height), any = true;
      }
      if (!any) continue;
      ++bilabials;
      closed += lowest <= closed_level;
    }
  }
  return bilabials ? static_cast<double>(closed) / static_cast<double>(bilabials) : std::nan("");
}

// The closed level: how closed the measured mouth is in relaxed pauses of the training data.
double closed_level_of(const std::vector<TrainingUtterance>& training, const SpeakerModel& speaker) {
  std::vector<double> heights;
  for (const TrainingUtterance& u : training) {
    const Measured m = normalise(u.lips, speaker);
    const auto& segs = u.timeline.segments;
    for (size_t k = 0; k < m.times.size(); ++k) {
      if (!m.valid[k]) continue;
      for (size_t i = 0; i < segs.size(); ++i) {
        if (segs[i].phone != kPause || m.times[k] < segs[i].start || m.times[k] >= segs[i].end) continue;
        const bool speech_before = i > 0, speech_after = i + 1 < segs.size();
        if ((speech_before && m.times[k] - segs[i].start < kRelaxedPauseMargin) ||
            (speech_after && segs[i].end - m.times[k] < kRelaxedPauseMargin))
          continue;
        heights.push_back(m.lips[k].height);
      }
    }
  }
  std::sort(heights.begin(), heights.end());
  return heights[static_cast<size_t>(kClosedQuantile * static_cast<double>(heights.size() - 1))];
}

// Baseline: each vowel holds its target over its segment, with linear ramps between (as MMDAgent-EX lip keys):
// through consonants from one vowel to the next, to neutral within a pause.
Estimate hold_and_ramp(const Timeline& timeline, const UnitModel& model) {
  std::map<std::string, LipSample> shape;
  for (const TargetShape& t : model.targets) shape[t.name] = {t.shape.width, t.shape.height};
  std::vector<std::pair<double, LipSample>> keys;
  for (const BlendSegment& s : blend_segments(timeline, model)) {
    if (auto it = shape.find(s.group); it != shape.end()) {
      keys.push_back({s.start, it->second}), keys.push_back({s.end, it->second});
    } else if (s.group == kPause) {
      const double ramp = std::min(0.1, (s.end - s.start) / 2);
      keys.push_back({s.start + ramp, {}}), keys.push_back({s.end - ramp, {}});
    }
  }
  auto at = [keys](double t) -> LipSample {
    if (t <= keys.front().first) return keys.front().second;
    if (t >= keys.back().first) return keys.back().second;
    auto next = std::upper_bound(keys.begin(), keys.end(), t, [](double v, const auto& k) { return v < k.first; });
    auto prev = next - 1;
    const double span = next->first - prev->first, u = span > 0 ? (t - prev->first) / span : 1;
    return {prev->second.width + u * (next->second.width - prev->second.width),
            prev->second.height + u * (next->second.height - prev->second.height)};
  };
  return {at, at};
}

// Baseline: Gaussian interpolation of the vowel targets from timing alone (as Yano et al. 2007): one Gaussian
// per vowel segment at its centre, sigma half its length, weights summed and clamped to [0, 1].
Estimate gaussian_interpolation(const Timeline& timeline, const UnitModel& model) {
  std::map<std::string, size_t> index;
  std::vector<LipSample> shapes;
  for (const TargetShape& t : model.targets) index[t.name] = shapes.size(), shapes.push_back({t.shape.width, t.shape.height});
  struct Bump {
    size_t target;
    double centre, sigma;
  };
  std::vector<Bump> bumps;
  for (const BlendSegment& s : blend_segments(timeline, model))
    if (auto it = index.find(s.group); it != index.end())
      bumps.push_back({it->second, (s.start + s.end) / 2, std::max(0.03, (s.end - s.start) / 2)});
  auto at = [bumps, shapes](double t) -> LipSample {
    std::vector<double> w(shapes.size(), 0);
    for (const Bump& b : bumps) w[b.target] += std::exp(-0.5 * std::pow((t - b.centre) / b.sigma, 2));
    LipSample x;
    for (size_t n = 0; n < shapes.size(); ++n) {
      const double v = std::min(w[n], 1.0);
      x.width += v * shapes[n].width, x.height += v * shapes[n].height;
    }
    return x;
  };
  return {at, at};
}

Estimate from_synthesis(const Timeline& timeline, const UnitModel& model, const SynthesisOptions& options) {
  SynthesisResult r = synthesize(timeline, model, options);
  auto trajectory = std::make_shared<LipTrajectory>(std::move(r.motion.trajectory));
  auto shown = std::make_shared<LipTrajectory>(std::move(r.reproduction));
  return {[trajectory](double t) { return trajectory->at(t); }, [shown](double t) { return shown->at(t); }};
}

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path grid = std::filesystem::path(VOCALIP_SHARED_DATA_DEFAULT) / "grid";
  bool development = false;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--grid" && i + 1 < argc) grid = argv[++i];
    else if (arg == "--development") development = true;
    else {
      std::cerr << "usage: synthesis_accuracy [--grid DIR] [--development]\n";
      return 2;
    }
  }
  try {
    const auto clock_start = std::chrono::steady_clock::now();
    std::vector<TrainingUtterance> training, development_set;
    const auto training_ids = grid_utterances(grid, GridSplit::Training);
    for (size_t i = 0; i < training_ids.size(); ++i)
      (development && i % 10 == 4 ? development_set : training).push_back(load_grid_utterance(grid, training_ids[i]));
    const UnitModel model = train_model(training);
    const SpeakerModel& s1 = model.speakers.at(0);
    const double closed_level = closed_level_of(training, s1);

    std::map<std::string, std::vector<Utterance>> sets;
    const std::string s1_set = development ? "s1 development" : "s1 held-out";
    if (development) {
      for (TrainingUtterance& data : development_set) {
        Measured m = normalise(data.lips, s1);
        sets[s1_set].push_back({s1_set, std::move(data), std::move(m)});
      }
    } else {
      for (const GridUtteranceId& id : grid_utterances(grid, GridSplit::ValidationSentences)) {
        TrainingUtterance data = load_grid_utterance(grid, id);
        Measured m = normalise(data.lips, s1);
        sets[s1_set].push_back({s1_set, std::move(data), std::move(m)});
      }
    }
    std::map<std::string, std::vector<TrainingUtterance>> by_speaker;
    if (!development)
      for (const GridUtteranceId& id : grid_utterances(grid, GridSplit::ValidationSpeakers))
        by_speaker[id.speaker].push_back(load_grid_utterance(grid, id));
    for (auto& [speaker, utterances] : by_speaker) {
      // The speaker's own neutral and range, by the same code that normalises training speakers.
      const SpeakerModel own = train_model(utterances).speakers.at(0);
      for (TrainingUtterance& data : utterances) {
        Measured m = normalise(data.lips, own);
        sets[speaker].push_back({speaker, std::move(data), std::move(m)});
      }
    }

    SynthesisOptions ours;
    ours.fps = kEvaluationFps;
    SynthesisOptions first_instance = ours, gradient_descent = ours, no_enforcement = ours;
    first_instance.motion.selection = UnitSelection::FirstInstance;
    gradient_descent.motion.solver = ScaleSolver::GradientDescent;
    no_enforcement.motion.enforce_bilabial_closure = false;
    const std::vector<Method> methods = {
        {"this method", [&](const Timeline& t) { return from_synthesis(t, model, ours); }},
        {"baseline: hold targets, linear ramps", [&](const Timeline& t) { return hold_and_ramp(t, model); }},
        {"baseline: Gaussian interpolation", [&](const Timeline& t) { return gaussian_interpolation(t, model); }},
        {"ablation: no unit selection", [&](const Timeline& t) { return from_synthesis(t, model, first_instance); }},
        {"ablation: gradient descent", [&](const Timeline& t) { return from_synthesis(t, model, gradient_descent); }},
        {"ablation: no closure enforcement", [&](const Timeline& t) { return from_synthesis(t, model, no_enforcement); }},
    };

    std::printf("Synthesis accuracy on the GRID %s (model: %zu training utterances of s1, %zu units; closed level %.3f)\n",
                development ? "development split of the training data" : "validation split", training.size(),
                model.units.size(), closed_level);
    std::printf("traj = estimated lip motion (eq. 1); shown = sum K_n w_n of the weights (eq. 2); baselines have one curve\n\n");
    std::printf("| set | method | r height traj | r height shown | r width traj | r width shown | RMSE height traj | RMSE height shown | RMSE width traj | RMSE width shown | closure traj | closure shown |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const auto& [set_name, set] : sets) {
      for (const Method& method : methods) {
        Scores s;
        for (const Utterance& u : set) score(u, method.run(u.data.timeline), closed_level, s);
        const double rate[2] = {static_cast<double>(s.closed[0]) / s.bilabials, static_cast<double>(s.closed[1]) / s.bilabials};
        std::printf("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s %% | %s %% |\n", set_name.c_str(), method.name.c_str(),
                    fixed(s.height[0].r(), 3).c_str(), fixed(s.height[1].r(), 3).c_str(), fixed(s.width[0].r(), 3).c_str(),
                    fixed(s.width[1].r(), 3).c_str(), fixed(s.height[0].rmse(), 3).c_str(), fixed(s.height[1].rmse(), 3).c_str(),
                    fixed(s.width[0].rmse(), 3).c_str(), fixed(s.width[1].rmse(), 3).c_str(), fixed(100 * rate[0], 1).c_str(),
                    fixed(100 * rate[1], 1).c_str());
      }
      std::printf("| %s | measured lips (reference) | | | | | | | | | %s %% | |\n", set_name.c_str(),
                  fixed(100 * measured_closure_rate(set, closed_level), 1).c_str());
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
    std::printf("\n");
    for (const auto& [name, set] : sets) std::printf("%s: %zu utterances; ", name.c_str(), set.size());
    std::printf("whole run %.1f s\n", seconds);
  } catch (const Error& e) {
    std::cerr << "synthesis_accuracy: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
