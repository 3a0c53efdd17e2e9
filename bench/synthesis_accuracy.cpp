// Accuracy of speech-animation synthesis on real lips (issue 4), on what users get: every timeline comes from
// the forced aligner on the utterance's audio (a fresh Aligner per utterance, as model/grid_training.cpp
// does), and the model is trained on the aligned GRID training split (train_model over align_grid_corpus,
// which is how data/model/default.vocalip is made; the run says whether its model is byte-identical to the
// embedded default). Every validation utterance is synthesised from its aligned timeline and compared with
// the measured lips, normalised the same way as the model's units. Prints one table; every row comes from
// this one run.
//
//   synthesis_accuracy [--grid DIR] [--development] [--no-word-timings] [--timeline-cache DIR] [--set NAME=VALUE ...]
//                      [--grid-eval DIR]
//
// --development is for choosing parameters without looking at the validation split: it trains on the
// training split minus every 10th utterance (positions 4, 14, ...) and evaluates on those only. --set changes
// a synthesis option (LipMotionOptions, BlendOptions by name) and is refused without --development.
// The sets marked "(GRID word timings)" evaluate the same model on timelines built from GRID's own word
// alignment (timeline_from_word_alignment), for comparison with the earlier benchmark; --no-word-timings
// leaves them out. --timeline-cache DIR keeps the aligned timelines as JSON labels in DIR and reuses them
// (for repeated development runs; delete DIR when the aligner changes).
//
// Sets: held-out s1 sentences (normalised with the model's s1 neutral and range), and the held-out speakers
// s26 and s31, each normalised with its own neutral and range (computed by the model's training code from
// that speaker's lips and aligned timelines alone: a rig or a user calibrates to their own face; no unit of
// theirs is used). Utterances the aligner flags as low-confidence stay in (users get them too).
// Metrics over every validly tracked frame inside the timeline: pooled Pearson correlation and RMSE of
// height and of width, for the estimated trajectory (eq. 1) and for the one the weights show (sum K_n w_n,
// eq. 2); closure rate: the share of p/b/m segments whose height, within one video frame of the segment,
// reaches the closed level (the 90th percentile of the measured heights in relaxed pauses of the training
// split: as closed as the mouth is in silence); closure on a rig: the share whose height the weights show
// reaches kRigClosedHeight (all vowel weights near 0, the rig's closed mouth).
//
// --grid-eval DIR (../shared/data/grid-eval) adds the final measurement on the evaluation set, which is
// reserved for that: never for training or for choosing parameters (refused with --development and --set).
// Its utterances that kept their video (unseen speakers s4 and s30, held-back s1 sentences) are captured by
// vocalip's own lip capture (capture/video_capture.h: the quantity the GRID lip CSVs hold) and forced-aligned
// from the video's audio and the GRID transcript; each unseen speaker is normalised with its own neutral and range, s1
// with the model's. Otherwise data/grid-eval is never read.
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

#include "align/aligner.h"
#include "capture/video_capture.h"
#include "core/error.h"
#include "labels/labels.h"
#include "model/default_model.h"
#include "model/grid_corpus.h"
#include "model/model_file.h"
#include "model/train.h"
#include "model/vocalic_units.h"
#include "phones/phone_set.h"
#include "synth/synthesize.h"

namespace {

using namespace vocalip;

constexpr double kEvaluationFps = 100;      // the weights are continuous; 100 fps resolves them
constexpr double kClosureToleranceSeconds = 0.04;  // one GRID video frame (the lips are measured at 25 fps)
constexpr double kRelaxedPauseMargin = 0.1;  // as training: pause frames this far from speech are relaxed
constexpr double kClosedQuantile = 0.9;
// A rig's mouth is closed only where its vowel weights are near 0 (its neutral shape is the closed mouth):
// measured lips never read that closed (dlib's inner-lip points stay apart), so the closed level above is
// what measured closure is judged by, and this what the weights are judged by on a rig.
constexpr double kRigClosedHeight = 0.05;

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
  size_t bilabials = 0, closed[2] = {0, 0}, rig_closed = 0;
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
      if (m == 1) s.rig_closed += lowest <= kRigClosedHeight;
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

// How noisy the measured heights of a set are next to how far they move: the median over utterances of
// (median |second difference| between consecutive frames) / (5th to 95th percentile range). Unit-free; high
// where the tracker jitters on a small mouth (GRID README: s26 is flagged low-confidence).
double jitter_to_range(const std::vector<Utterance>& set) {
  std::vector<double> ratios;
  for (const Utterance& u : set) {
    std::vector<double> heights, jumps;
    for (size_t k = 0; k < u.measured.lips.size(); ++k) {
      if (!u.measured.valid[k]) continue;
      heights.push_back(u.measured.lips[k].height);
      if (k >= 2 && u.measured.valid[k - 1] && u.measured.valid[k - 2])
        jumps.push_back(std::abs(u.measured.lips[k].height - 2 * u.measured.lips[k - 1].height + u.measured.lips[k - 2].height));
    }
    if (heights.size() < 10 || jumps.empty()) continue;
    std::sort(heights.begin(), heights.end()), std::sort(jumps.begin(), jumps.end());
    const double range = heights[heights.size() * 95 / 100] - heights[heights.size() * 5 / 100];
    if (range > 0) ratios.push_back(jumps[jumps.size() / 2] / range);
  }
  std::sort(ratios.begin(), ratios.end());
  return ratios.empty() ? std::nan("") : ratios[ratios.size() / 2];
}

// The closed level: how closed the measured mouth is in relaxed pauses of the training data.
double closed_level_of(const std::vector<TrainingUtterance>& training, const SpeakerModel& speaker) {
  std::vector<double> heights;
  for (const TrainingUtterance& u : training) {
    if (u.timeline.low_confidence) continue;  // train_model does not use these either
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

// The utterance with its timeline forced-aligned from its audio by a fresh Aligner (as align_grid_corpus does),
// or read from the cache folder if it holds it (and written there if not).
TrainingUtterance load_aligned(const std::filesystem::path& grid, const GridUtteranceId& id, const std::filesystem::path& cache) {
  const std::filesystem::path cached = cache.empty() ? cache : cache / (id.speaker + "_" + id.id + ".json");
  if (!cache.empty() && std::filesystem::exists(cached)) {
    TrainingUtterance u = load_grid_utterance(grid, id);  // lips (and word timings, replaced here)
    u.timeline = read_labels(cached);
    return u;
  }
  Aligner aligner;
  TrainingUtterance u = load_grid_utterance(grid, id, &aligner);
  if (!cache.empty()) write_labels(u.timeline, cached);
  return u;
}

std::vector<TrainingUtterance> load_all(const std::filesystem::path& grid, const std::vector<GridUtteranceId>& ids,
                                        const std::filesystem::path& cache, const char* what) {
  std::vector<TrainingUtterance> out;
  for (size_t i = 0; i < ids.size(); ++i) {
    out.push_back(load_aligned(grid, ids[i], cache));
    if ((i + 1) % 100 == 0 || i + 1 == ids.size()) std::fprintf(stderr, "\raligning %s: %zu/%zu", what, i + 1, ids.size());
  }
  std::fprintf(stderr, "\n");
  return out;
}

// The utterances of one speaker of the evaluation set that kept their video: lips captured from the video,
// timeline forced-aligned from the video's audio and the words of the GRID alignment (as `vocalip capture`).
std::vector<TrainingUtterance> load_evaluation_speaker(const std::filesystem::path& speaker_dir) {
  std::vector<std::filesystem::path> videos;
  for (const auto& entry : std::filesystem::directory_iterator(speaker_dir / "video"))
    if (entry.path().extension() == ".mpg") videos.push_back(entry.path());
  std::sort(videos.begin(), videos.end());
  std::vector<TrainingUtterance> out;
  for (const std::filesystem::path& video : videos) {
    const std::string id = video.stem().string();
    std::string words;
    for (const TimedWord& w : read_grid_alignment(speaker_dir.parent_path(), {speaker_dir.filename().string(), id, ""}))
      if (!w.phones.empty()) words += (words.empty() ? "" : " ") + w.text;
    TrainingUtterance u;
    u.speaker = speaker_dir.filename().string();
    u.id = id;
    u.lips = capture_lips(video);
    Aligner aligner;
    u.timeline = aligner.align(extract_audio(video), grid_transcript(words));  // on the clock of the capture
    std::fprintf(stderr, "\rcapturing and aligning grid-eval %s: %zu/%zu", u.speaker.c_str(), out.size() + 1, videos.size());
    out.push_back(std::move(u));
  }
  std::fprintf(stderr, "\n");
  return out;
}

size_t flagged(const std::vector<TrainingUtterance>& utterances) {
  return static_cast<size_t>(std::count_if(utterances.begin(), utterances.end(), [](const auto& u) { return u.timeline.low_confidence; }));
}

// --set NAME=VALUE (development runs only): one option of "this method" and its ablations.
void set_option(SynthesisOptions& o, const std::string& assignment) {
  const size_t equals = assignment.find('=');
  if (equals == std::string::npos) throw Error("--set wants NAME=VALUE, not '" + assignment + "'");
  const std::string name = assignment.substr(0, equals);
  const double value = std::stod(assignment.substr(equals + 1));
  const std::map<std::string, double*> options = {
      {"scale_prior", &o.motion.scale_prior},
      {"gradient_time_scale", &o.motion.gradient_time_scale},
      {"max_stretch", &o.motion.max_stretch},
      {"phone_mismatch_cost", &o.motion.phone_mismatch_cost},
      {"duration_mismatch_cost", &o.motion.duration_mismatch_cost},
      {"min_overlap", &o.motion.min_overlap},
      {"relax_seconds", &o.motion.relax_seconds},
      {"closed_height", &o.motion.closed_height},
      {"max_speed", &o.motion.max_speed},
      {"loss_scale", &o.blend.loss_scale},
      {"min_sigma", &o.blend.min_sigma},
      {"max_sigma", &o.blend.max_sigma},
      {"gaussian_spacing", &o.blend.gaussian_spacing},
      {"width_weight", &o.blend.width_weight},
  };
  if (auto it = options.find(name); it != options.end()) *it->second = value;
  else if (name == "enforce_bilabial_closure") o.motion.enforce_bilabial_closure = value != 0;
  else if (name == "close_bilabials") o.blend.close_bilabials = value != 0;
  else if (name == "coarticulate_consonants") o.blend.coarticulate_consonants = value != 0;
  else if (name == "max_iterations") o.blend.max_iterations = static_cast<int>(value);
  else throw Error("--set: unknown option '" + name + "'");
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path grid = std::filesystem::path(VOCALIP_SHARED_DATA_DEFAULT) / "grid", cache, evaluation;
  bool development = false, word_timings = true;
  std::vector<std::string> settings;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--grid" && i + 1 < argc) grid = argv[++i];
    else if (arg == "--development") development = true;
    else if (arg == "--no-word-timings") word_timings = false;
    else if (arg == "--timeline-cache" && i + 1 < argc) cache = argv[++i];
    else if (arg == "--set" && i + 1 < argc) settings.push_back(argv[++i]);
    else if (arg == "--grid-eval" && i + 1 < argc) evaluation = argv[++i];
    else {
      std::cerr << "usage: synthesis_accuracy [--grid DIR] [--development] [--no-word-timings] [--timeline-cache DIR] [--set NAME=VALUE ...] [--grid-eval DIR]\n";
      return 2;
    }
  }
  if (!evaluation.empty() && (development || !settings.empty())) {
    std::cerr << "synthesis_accuracy: --grid-eval is the final measurement, not for --development or --set runs (the evaluation set is never used to choose parameters)\n";
    return 2;
  }
  if (!settings.empty() && !development) {
    std::cerr << "synthesis_accuracy: --set is for --development runs only (parameters are never tuned on the validation split)\n";
    return 2;
  }
  try {
    const auto clock_start = std::chrono::steady_clock::now();
    if (!cache.empty()) std::filesystem::create_directories(cache);
    // The training split, aligned; in development mode every 10th of it (positions 4, 14, ...) is set apart.
    const auto training_ids = grid_utterances(grid, GridSplit::Training);
    std::vector<TrainingUtterance> all_training = load_all(grid, training_ids, cache, "training split");
    std::vector<TrainingUtterance> training, development_set;
    std::vector<GridUtteranceId> development_ids;
    for (size_t i = 0; i < all_training.size(); ++i) {
      const bool held = development && i % 10 == 4;
      (held ? development_set : training).push_back(std::move(all_training[i]));
      if (held) development_ids.push_back(training_ids[i]);
    }
    const UnitModel model = train_model(training);
    std::string model_note;
    if (!development) {
      // train_grid_model is train_model over the aligned training split: this model, if the aligner and the
      // trainer are those the embedded default was made with.
      bool same = false;
      try {
        same = serialize_model(model) == serialize_model(default_model());
      } catch (const Error&) {
      }
      model_note = same ? "byte-identical to the embedded default model" : "differs from the embedded default model (retrain it?)";
    } else {
      model_note = "development model";
    }
    const SpeakerModel& s1 = model.speakers.at(0);
    const double closed_level = closed_level_of(training, s1);

    // Each set twice where word timings are wanted: the aligned timelines (what users get) and GRID's own
    // word alignment. The measured lips and their normalisation are the same in both.
    std::map<std::string, std::vector<Utterance>> sets;
    std::vector<std::string> set_order;
    auto add_set = [&](const std::string& name, std::vector<TrainingUtterance> aligned, const std::vector<GridUtteranceId>& ids,
                       const SpeakerModel& normalisation) {
      std::vector<Utterance>& out = sets[name];
      set_order.push_back(name);
      std::vector<Utterance>* words = nullptr;
      if (word_timings) {
        words = &sets[name + " (GRID word timings)"];
        set_order.push_back(name + " (GRID word timings)");
      }
      for (size_t i = 0; i < aligned.size(); ++i) {
        Measured m = normalise(aligned[i].lips, normalisation);
        if (words) words->push_back({name + " (GRID word timings)", load_grid_utterance(grid, ids[i]), m});
        out.push_back({name, std::move(aligned[i]), std::move(m)});
      }
    };
    size_t validation_flagged = 0;
    if (development) {
      add_set("s1 development", std::move(development_set), development_ids, s1);
    } else {
      const auto sentence_ids = grid_utterances(grid, GridSplit::ValidationSentences);
      std::vector<TrainingUtterance> sentences = load_all(grid, sentence_ids, cache, "held-out s1 sentences");
      validation_flagged += flagged(sentences);
      add_set("s1 held-out", std::move(sentences), sentence_ids, s1);
      std::map<std::string, std::vector<GridUtteranceId>> speaker_ids;
      for (const GridUtteranceId& id : grid_utterances(grid, GridSplit::ValidationSpeakers)) speaker_ids[id.speaker].push_back(id);
      for (auto& [speaker, ids] : speaker_ids) {
        std::vector<TrainingUtterance> utterances = load_all(grid, ids, cache, speaker.c_str());
        validation_flagged += flagged(utterances);
        // The speaker's own neutral and range, by the same code that normalises training speakers.
        const SpeakerModel own = train_model(utterances).speakers.at(0);
        add_set(speaker, std::move(utterances), ids, own);
      }
    }
    if (!evaluation.empty()) {
      std::vector<std::filesystem::path> speakers;
      for (const auto& entry : std::filesystem::directory_iterator(evaluation))
        if (std::filesystem::is_directory(entry.path() / "video")) speakers.push_back(entry.path());
      std::sort(speakers.begin(), speakers.end());
      for (const std::filesystem::path& dir : speakers) {
        std::vector<TrainingUtterance> utterances = load_evaluation_speaker(dir);
        validation_flagged += flagged(utterances);
        const std::string speaker = dir.filename().string();
        const bool seen = speaker == kGridTrainingSpeaker;
        const SpeakerModel normalisation = seen ? s1 : train_model(utterances).speakers.at(0);
        const std::string name = "grid-eval " + speaker + (seen ? " (held-back sentences)" : " (unseen speaker)");
        std::vector<Utterance>& out = sets[name];
        set_order.push_back(name);
        for (TrainingUtterance& u : utterances) {
          Measured m = normalise(u.lips, normalisation);
          out.push_back({name, std::move(u), std::move(m)});
        }
      }
    }

    SynthesisOptions ours;
    ours.fps = kEvaluationFps;
    for (const std::string& setting : settings) set_option(ours, setting);
    SynthesisOptions first_instance = ours, gradient_descent = ours, no_enforcement = ours, vowels_only = ours;
    vowels_only.blend.coarticulate_consonants = false;
    first_instance.motion.selection = UnitSelection::FirstInstance;
    gradient_descent.motion.solver = ScaleSolver::GradientDescent;
    no_enforcement.motion.enforce_bilabial_closure = false, no_enforcement.blend.close_bilabials = false;
    const std::vector<Method> methods = {
        {"this method", [&](const Timeline& t) { return from_synthesis(t, model, ours); }},
        {"baseline: hold targets, linear ramps", [&](const Timeline& t) { return hold_and_ramp(t, model); }},
        {"baseline: Gaussian interpolation", [&](const Timeline& t) { return gaussian_interpolation(t, model); }},
        {"ablation: no unit selection", [&](const Timeline& t) { return from_synthesis(t, model, first_instance); }},
        {"ablation: gradient descent", [&](const Timeline& t) { return from_synthesis(t, model, gradient_descent); }},
        {"ablation: no closure enforcement", [&](const Timeline& t) { return from_synthesis(t, model, no_enforcement); }},
        {"ablation: Gaussians in vowels only", [&](const Timeline& t) { return from_synthesis(t, model, vowels_only); }},
    };

    std::printf("Synthesis accuracy on the GRID %s, forced-aligned timelines (model: %zu aligned training utterances of s1, "
                "%zu flagged low-confidence and unused, %zu units, %s; closed level %.3f)\n",
                development ? "development split of the training data" : "validation split", training.size(), flagged(training),
                model.units.size(), model_note.c_str(), closed_level);
    std::printf("traj = estimated lip motion (eq. 1); shown = sum K_n w_n of the weights (eq. 2); baselines have one curve\n\n");
    std::printf("| set | method | r height traj | r height shown | r width traj | r width shown | RMSE height traj | RMSE height shown | RMSE width traj | RMSE width shown | closure traj | closure shown | closure on a rig |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (const std::string& set_name : set_order) {
      const std::vector<Utterance>& set = sets.at(set_name);
      for (const Method& method : methods) {
        Scores s;
        for (const Utterance& u : set) score(u, method.run(u.data.timeline), closed_level, s);
        const double rate[2] = {static_cast<double>(s.closed[0]) / s.bilabials, static_cast<double>(s.closed[1]) / s.bilabials};
        std::printf("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s %% | %s %% | %s %% |\n", set_name.c_str(), method.name.c_str(),
                    fixed(s.height[0].r(), 3).c_str(), fixed(s.height[1].r(), 3).c_str(), fixed(s.width[0].r(), 3).c_str(),
                    fixed(s.width[1].r(), 3).c_str(), fixed(s.height[0].rmse(), 3).c_str(), fixed(s.height[1].rmse(), 3).c_str(),
                    fixed(s.width[0].rmse(), 3).c_str(), fixed(s.width[1].rmse(), 3).c_str(), fixed(100 * rate[0], 1).c_str(),
                    fixed(100 * rate[1], 1).c_str(), fixed(100.0 * static_cast<double>(s.rig_closed) / static_cast<double>(s.bilabials), 1).c_str());
      }
      std::printf("| %s | measured lips (reference) | | | | | | | | | %s %% | | |\n", set_name.c_str(),
                  fixed(100 * measured_closure_rate(set, closed_level), 1).c_str());
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
    std::printf("\n");
    for (const std::string& name : set_order)
      if (name.find("(GRID") == std::string::npos) std::printf("%s: %zu utterances; ", name.c_str(), sets.at(name).size());
    std::printf("%zu validation utterances flagged low-confidence by the aligner (kept); whole run %.1f s\n", validation_flagged, seconds);
    std::printf("measured-lip jitter / range (median per utterance; lower = cleaner tracking):");
    for (const std::string& name : set_order)
      if (name.find("(GRID") == std::string::npos) std::printf(" %s %.2f;", name.c_str(), jitter_to_range(sets.at(name)));
    std::printf("\n");
  } catch (const Error& e) {
    std::cerr << "synthesis_accuracy: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
