// Accuracy of speech-animation synthesis on real lips (issues 4 and 11), on what users get: every timeline comes from
// the forced aligner on the utterance's audio (a fresh Aligner per utterance, as training/grid_training.cpp does).
// Prints one table; every row comes from this one run.
//
//   synthesis_accuracy [--grid DIR] [--timeline-cache DIR] [--set NAME=VALUE ...] [--compare-model FILE]
//                      [--grid-adapt DIR] [--grid-eval DIR] [--voice-only [--no-live | --only-live]] [--dump-frames FILE]
//
// --voice-only adds the validation sets' lips from their audio alone: offline by the lip regression on phone
// posteriors (as `vocalip animate AUDIO`; each fold's regression learnt without its left-out speaker), by the expected
// lips under the recogniser's confusions (the method before), the mean of the two, the phones as recognised, and live
// (`vocalip stream` without text: the live regression on the live posteriors, the weights on the phones of the live
// phone loop; --no-live leaves it out; --only-live leaves out every other row but
// "this method", for choosing the live path's parameters).
//
// Validation holds whole speakers out (training/grid_corpus.h): each speaker but s1 is left out in turn and validated
// by a model trained on the rest (s1's training sentences and the other small speakers); s1's held-out sentences are
// validated by the model of the whole training split, which is how data/model/default.vocalip is made (the run says
// whether its model is byte-identical to the embedded one). Every choice of parameters is made here (--set, the names in
// synthesis_choices.h), never on the evaluation set. --set fewer_fold_speakers=K trains each fold's model on K fewer of
// the small speakers: how the figures grow with the speakers the model learns from.
//
// Each validation speaker's measured lips are normalised with their own neutral and range (the trainer's
// speaker_normalisation over their lips and aligned timelines: a rig or a user calibrates to their own face); s1's
// with the model's. Scores: Pearson r of height and width, for the estimated trajectory (eq. 1) and for the lips the
// weights show (sum K_n w_n, eq. 2), on two selections of validly tracked frames: speech frames (from 0.1 s before
// the first GRID word to 0.1 s after the last: a rig rests closed while many people rest with their lips apart) and
// the whole clip (the timeline's span). Pooled rows z-score each speaker's frames (estimate and measurement apart),
// then pool. "closure on a rig": the share of p/b/m whose shown height reaches kRigClosedHeight within a video frame
// of the phone (every vowel weight near 0: the rig's mouth is shut).
//
// Methods: this method, as `vocalip animate AUDIO --text ...` makes it: the units, and kTranscriptRegressionWeight of
// the lips regressed from the phone posteriors of the utterance's audio (synth/lip_regression.h; each fold's regression
// learnt from the training utterances without its left-out speaker, the default model's and the adapted models' from
// all of them; --set transcript_regression_weight=W tries another share, --set transcript_features=1 or 2 a regression
// on the aligned phones instead or as well); the two baselines (timing only: hold targets with
// linear ramps; Gaussian interpolation), with the same model's target shapes; "one-speaker model": this method with a model
// trained on s1's training sentences alone (the recipe before issue 11, with this trainer); --compare-model FILE adds this method
// with any model file (an earlier default: `git show REV:data/model/default.vocalip > old.vocalip`); and ablations, the first of
// them the units alone (the method before the voice's share).
//
// --grid-adapt DIR (../shared/data/grid-adapt) adds the adaptation to one person: each speaker folder's videos are
// captured by vocalip's own capture and aligned (as `vocalip capture`), split in two by position (even, odd); the
// default model is adapted (training/adapt.h) to one half and scored on the other's measured lips (the folder's lips
// CSVs), both ways, against the default model and a model trained on the half alone.
//
// --grid-eval DIR (../shared/data/grid-eval) adds the final measurement on the evaluation set with the default model:
// its utterances that kept their video, lips captured by vocalip, timelines aligned from the video's audio; refused
// with --set (that set never chooses parameters). With --grid-adapt too, a speaker of both is also measured with the
// default model adapted to every one of their --grid-adapt videos.
//
// --dump-frames FILE writes this method's every scored frame of the validation sets (never the evaluation set's) as
// TSV: set, utterance, time, phone, lip group, whether a speech frame, measured width and height, the trajectory's,
// what the weights show; for looking into where the estimate misses (the speaker's normalisation, not z-scored).
//
// --timeline-cache DIR keeps the aligned timelines as JSON labels in DIR and reuses them (for repeated runs; delete
// DIR when the aligner changes).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "align/aligner.h"
#include "align/live_phone_posteriors.h"
#include "align/phone_loop.h"
#include "align/phone_posteriors.h"
#include "audio/audio.h"
#include "capture/video_capture.h"
#include "core/error.h"
#include "grid_sets.h"
#include "labels/labels.h"
#include "lip_scores.h"
#include "model/default_model.h"
#include "model/model_file.h"
#include "model/vocalic_units.h"
#include "phones/phone_set.h"
#include "synth/synthesize.h"
#include "synthesis_choices.h"
#include "synthesis_methods.h"
#include "training/adapt.h"
#include "training/grid_corpus.h"
#include "training/lip_regression_training.h"
#include "training/speaker_normalisation.h"
#include "training/train.h"
#include "voice_only_methods.h"

namespace {

using namespace vocalip;
using namespace vocalip::bench;

constexpr double kEvaluationFps = 100;             // the weights are continuous; 100 fps resolves them
constexpr double kClosureToleranceSeconds = 0.04;  // one GRID video frame (the lips are measured at 25 fps)
// A rig's mouth is closed only where its vowel weights are near 0 (its neutral shape is the closed mouth).
constexpr double kRigClosedHeight = 0.05;

struct Method {
  std::string name;
  std::function<Estimate(const Timeline&, const UnitModel&)> run;  // the set's model
};

struct Scores {
  Samples speech, clip;
  size_t bilabials = 0, rig_closed = 0;
};

bool is_bilabial(const Timeline& t, size_t i) { return lip_group(t, i) == "bilabial"; }

void dump_frames(const std::string& set, const Utterance& u, const Estimate& e, std::FILE* out) {
  const Timeline& t = u.data.timeline;
  size_t segment = 0;
  for (size_t k = 0; k < u.measured.times.size(); ++k) {
    const double time = u.measured.times[k];
    if (!u.measured.valid[k] || time < t.segments.front().start || time > t.segments.back().end) continue;
    while (segment + 1 < t.segments.size() && t.segments[segment].end <= time) ++segment;
    const LipSample m = u.measured.lips[k], traj = e.trajectory(time), shown = e.shown(time);
    std::fprintf(out, "%s\t%s\t%.4f\t%s\t%s\t%d\t%.4f\t%.4f\t%.4f\t%.4f\t%.4f\t%.4f\n", set.c_str(), u.data.id.c_str(), time,
                 t.segments[segment].phone.c_str(), lip_group(t, segment).c_str(),
                 int(time >= u.speech_begin && time <= u.speech_end), m.width, m.height, traj.width, traj.height, shown.width,
                 shown.height);
  }
}

void score(const Utterance& u, const Estimate& e, Scores& s) {
  const Timeline& t = u.data.timeline;
  const double begin = t.segments.front().start, end = t.segments.back().end;
  for (size_t k = 0; k < u.measured.times.size(); ++k) {
    const double time = u.measured.times[k];
    if (!u.measured.valid[k] || time < begin || time > end) continue;
    const LipSample est[2] = {e.trajectory(time), e.shown(time)};
    s.clip.add(est, u.measured.lips[k]);
    if (time >= u.speech_begin && time <= u.speech_end) s.speech.add(est, u.measured.lips[k]);
  }
  for (size_t i = 0; i < t.segments.size(); ++i) {
    if (!is_bilabial(t, i)) continue;
    ++s.bilabials;
    double lowest = 1e9;
    for (double time : u.measured.times)
      if (time >= t.segments[i].start - kClosureToleranceSeconds && time <= t.segments[i].end + kClosureToleranceSeconds)
        lowest = std::min(lowest, e.shown(time).height);
    s.rig_closed += lowest <= kRigClosedHeight;
  }
}

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

// The transcript of a forced-aligned GRID timeline: its words in order.
Transcript transcript_of(const Timeline& timeline) {
  std::string words, last;
  for (const PhoneSegment& s : timeline.segments) {
    if (!s.word.empty() && s.word != last) words += (words.empty() ? "" : " ") + s.word;
    last = s.word;
  }
  return grid_transcript(words);
}

void print_row(const std::string& set, const std::string& method, const Samples& speech, const Samples& clip, double closure) {
  std::printf("| %s | %s", set.c_str(), method.c_str());
  for (const Samples* s : {&speech, &clip})
    std::printf(" | %s | %s | %s | %s", fixed(pearson(s->height[0], s->true_height), 3).c_str(),
                fixed(pearson(s->height[1], s->true_height), 3).c_str(), fixed(pearson(s->width[0], s->true_width), 3).c_str(),
                fixed(pearson(s->width[1], s->true_width), 3).c_str());
  std::printf(" | %s |\n", std::isnan(closure) ? "" : (fixed(100 * closure, 1) + " %").c_str());
}

// Half of a speaker's utterances by position: 0 the even ones, 1 the odd ones.
template <typename T>
std::vector<T> half(const std::vector<T>& all, int which) {
  std::vector<T> out;
  for (size_t i = 0; i < all.size(); ++i)
    if (static_cast<int>(i % 2) == which) out.push_back(all[i]);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path grid = std::filesystem::path(VOCALIP_SHARED_DATA_DEFAULT) / "grid", cache, evaluation, adaptation_dir,
                        compare_model, dump_path;
  std::vector<std::string> settings;
  bool voice_only = false, live = true, only_live = false;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--grid" && i + 1 < argc)
      grid = argv[++i];
    else if (arg == "--timeline-cache" && i + 1 < argc)
      cache = argv[++i];
    else if (arg == "--set" && i + 1 < argc)
      settings.push_back(argv[++i]);
    else if (arg == "--compare-model" && i + 1 < argc)
      compare_model = argv[++i];
    else if (arg == "--grid-adapt" && i + 1 < argc)
      adaptation_dir = argv[++i];
    else if (arg == "--grid-eval" && i + 1 < argc)
      evaluation = argv[++i];
    else if (arg == "--dump-frames" && i + 1 < argc)
      dump_path = argv[++i];
    else if (arg == "--voice-only")
      voice_only = true;
    else if (arg == "--no-live")
      live = false;
    else if (arg == "--only-live")
      voice_only = only_live = true;
    else {
      std::cerr << "usage: synthesis_accuracy [--grid DIR] [--timeline-cache DIR] [--set NAME=VALUE ...] [--compare-model FILE] "
                   "[--grid-adapt DIR] [--grid-eval DIR] [--voice-only [--no-live | --only-live]] [--dump-frames FILE]\n";
      return 2;
    }
  }
  if (!evaluation.empty() && !settings.empty()) {
    std::cerr << "synthesis_accuracy: --grid-eval is the final measurement, not for --set runs (the evaluation set is never used "
                 "to choose parameters)\n";
    return 2;
  }
  try {
    const auto clock_start = std::chrono::steady_clock::now();
    if (!cache.empty()) std::filesystem::create_directories(cache);
    Choices choices;
    choices.synthesis.fps = kEvaluationFps;
    for (const std::string& setting : settings) set_choice(choices, setting);
    choices.adaptation.training = choices.training;
    const SynthesisOptions& ours = choices.synthesis;
    const TrainingOptions& training_options = choices.training;
    const AdaptationOptions& adaptation_options = choices.adaptation;
    const RegressionChoice& regression_choice = choices.regression;

    const auto training_ids = grid_utterances(grid, GridSplit::Training);
    const std::vector<TrainingUtterance> training = load_all(grid, training_ids, cache, "training split");
    // The training split without a validation fold's speaker (and choices.fewer_fold_speakers more of the small ones).
    const std::vector<std::string> fold_speakers = grid_fold_speakers(grid);
    auto without = [&](const std::string& speaker) {
      std::vector<std::string> left_out = {speaker};
      const size_t at =
          static_cast<size_t>(std::find(fold_speakers.begin(), fold_speakers.end(), speaker) - fold_speakers.begin());
      for (int k = 1; k <= choices.fewer_fold_speakers && at < fold_speakers.size(); ++k)
        left_out.push_back(fold_speakers[(at + static_cast<size_t>(k)) % fold_speakers.size()]);
      std::vector<TrainingUtterance> out;
      for (const TrainingUtterance& u : training)
        if (std::find(left_out.begin(), left_out.end(), u.speaker) == left_out.end()) out.push_back(u);
      return out;
    };
    auto only = [&](const std::string& speaker) {
      std::vector<TrainingUtterance> out;
      for (const TrainingUtterance& u : training)
        if (u.speaker == speaker) out.push_back(u);
      return out;
    };
    const auto train_start = std::chrono::steady_clock::now();
    const UnitModel model = train_model(training, training_options);
    const double train_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - train_start).count();
    bool same = false;
    try {
      same = serialize_model(model) == serialize_model(default_model());
    } catch (const Error&) {
    }
    const UnitModel one_speaker = train_model(only(kGridMainSpeaker), training_options);
    std::optional<UnitModel> compared;
    if (!compare_model.empty()) compared = load_model(compare_model);

    std::vector<Set> sets;
    std::map<std::string, std::unique_ptr<UnitModel>> fold_models;
    const SpeakerModel* main_speaker = nullptr;
    for (const SpeakerModel& s : model.speakers)
      if (s.name == kGridMainSpeaker) main_speaker = &s;
    {
      const auto ids = grid_utterances(grid, GridSplit::ValidationSentences);
      Set set{std::string(kGridMainSpeaker) + " held-out sentences", "validation", {}, &model};
      for (TrainingUtterance& u : load_all(grid, ids, cache, "held-out s1 sentences"))
        set.utterances.push_back(make_utterance(grid, std::move(u), *main_speaker));
      sets.push_back(std::move(set));
    }
    for (const std::string& speaker : fold_speakers) {
      fold_models[speaker] = std::make_unique<UnitModel>(train_model(without(speaker), training_options));
      std::vector<TrainingUtterance> own = only(speaker);
      const SpeakerModel normalisation = own_normalisation(speaker, own);
      Set set{speaker + " (left out)", "validation", {}, fold_models[speaker].get()};
      for (TrainingUtterance& u : own) set.utterances.push_back(make_utterance(grid, std::move(u), normalisation));
      sets.push_back(std::move(set));
    }

    // Adaptation: the default model adapted to half of a person's captured videos, scored on the other half.
    std::vector<std::unique_ptr<UnitModel>> adapted_models;
    std::map<std::string, std::unique_ptr<UnitModel>> adapted_on_all;  // speaker -> adapted on every video of theirs
    if (!adaptation_dir.empty()) {
      for (const auto& entry : std::filesystem::directory_iterator(adaptation_dir)) {
        if (!std::filesystem::is_directory(entry.path() / "video")) continue;
        const std::string speaker = entry.path().filename().string();
        const std::vector<TrainingUtterance> captured = load_captured_speaker(entry.path());
        std::vector<TrainingUtterance> reference;  // the folder's own lips, on the captured timelines
        for (const TrainingUtterance& u : captured) {
          TrainingUtterance r = u;
          r.lips = read_lip_track(entry.path() / "lips" / (u.id + ".csv"));
          reference.push_back(std::move(r));
        }
        adapted_on_all[speaker] = std::make_unique<UnitModel>(adapt_model(model, captured, adaptation_options));
        for (int fold = 0; fold < 2; ++fold) {
          const std::vector<TrainingUtterance> adapt_from = half(captured, fold), tested = half(reference, 1 - fold);
          const SpeakerModel normalisation = own_normalisation(speaker, tested);
          const std::string name = speaker + " " + (fold == 0 ? "odd" : "even") + " half, adapted on the other";
          adapted_models.push_back(std::make_unique<UnitModel>(adapt_model(model, adapt_from, adaptation_options)));
          Set set{name + " (adapted model)", "adaptation: adapted", {}, adapted_models.back().get()};
          adapted_models.push_back(std::make_unique<UnitModel>(train_model(adapt_from, training_options)));
          Set alone{name + " (model of that half alone)", "adaptation: model of the half alone", {}, adapted_models.back().get()};
          Set base{name + " (default model)", "adaptation: default model", {}, &model};
          for (const TrainingUtterance& u : tested) {
            set.utterances.push_back(make_utterance(adaptation_dir, u, normalisation));
            alone.utterances.push_back(set.utterances.back());
            base.utterances.push_back(set.utterances.back());
          }
          sets.push_back(std::move(base)), sets.push_back(std::move(set)), sets.push_back(std::move(alone));
        }
      }
    }
    if (!evaluation.empty()) {
      std::vector<std::filesystem::path> speakers;
      for (const auto& entry : std::filesystem::directory_iterator(evaluation))
        if (std::filesystem::is_directory(entry.path() / "video")) speakers.push_back(entry.path());
      std::sort(speakers.begin(), speakers.end());
      for (const std::filesystem::path& dir : speakers) {
        std::vector<TrainingUtterance> utterances = load_captured_speaker(dir);
        const std::string speaker = dir.filename().string();
        const bool seen = speaker == kGridMainSpeaker;
        const SpeakerModel normalisation = seen ? *main_speaker : own_normalisation(speaker, utterances);
        Set set{"grid-eval " + speaker + (seen ? " (held-back sentences)" : " (unseen speaker)"), "grid-eval", {}, &model};
        for (TrainingUtterance& u : utterances) set.utterances.push_back(make_utterance(evaluation, std::move(u), normalisation));
        if (auto adapted = adapted_on_all.find(speaker); adapted != adapted_on_all.end()) {
          Set adapted_set{"grid-eval " + speaker + " (model adapted on all of --grid-adapt)", "grid-eval adapted", set.utterances,
                          adapted->second.get()};
          sets.push_back(std::move(set));
          sets.push_back(std::move(adapted_set));
        } else {
          sets.push_back(std::move(set));
        }
      }
    }

    // The lip regression (learnt from the training utterances' posteriors and lips, normalised with the model's
    // speakers, which are the training speakers): each fold's without its left-out speaker; the default model's, and
    // the models adapted from it, with all of them. Every utterance's posteriors, from its audio or its video's.
    PhonePosteriorScorer scorer;
    const std::map<std::string, LipRegressionSums> sums_of = lip_regression_sums(
        grid, training, model.speakers, [&](const Audio& a) { return scorer.score(a, regression_choice.posterior_scale); },
        [&](const std::vector<std::string>& classes) {
          return lip_regression_layout(classes, regression_choice.reach, regression_choice.step);
        });
    std::map<const UnitModel*, LipRegression> regression_of;
    regression_of[&model] = lip_regression_without(sums_of, "", regression_choice.ridge);
    for (const auto& [speaker, fold_model] : fold_models)
      regression_of[fold_model.get()] = lip_regression_without(sums_of, speaker, regression_choice.ridge);
    auto regression_for = [&](const UnitModel& m) {
      auto found = regression_of.find(&m);
      return found != regression_of.end() ? &found->second : &regression_of.at(&model);
    };
    // --set transcript_features: the regression with a transcript learns from other features.
    std::map<const UnitModel*, LipRegression> transcript_regression_of = regression_of;
    if (regression_choice.transcript_features != 0) {
      std::map<std::string, LipRegressionSums> sums;
      for (const TrainingUtterance& u : training) {
        if (u.timeline.low_confidence) continue;
        const FramePosteriors p = transcript_features(
            u.timeline,
            scorer.score(load_audio(grid / u.speaker / "audio" / (u.id + ".flac")), regression_choice.posterior_scale),
            regression_choice.transcript_features);
        auto speaker = std::find_if(model.speakers.begin(), model.speakers.end(),
                                    [&](const SpeakerModel& m) { return m.name == u.speaker; });
        sums.try_emplace(u.speaker, lip_regression_layout(p.classes, regression_choice.reach, regression_choice.step))
            .first->second.add(u, *speaker, p);
      }
      transcript_regression_of[&model] = lip_regression_without(sums, "", regression_choice.ridge);
      for (const auto& [speaker, fold_model] : fold_models)
        transcript_regression_of[fold_model.get()] = lip_regression_without(sums, speaker, regression_choice.ridge);
    }
    std::map<const Timeline*, FramePosteriors> transcript_features_of;
    std::map<std::filesystem::path, FramePosteriors> posteriors_by_audio;
    std::map<const Timeline*, const FramePosteriors*> posteriors_of;
    for (const Set& set : sets)
      for (const Utterance& u : set.utterances) {
        auto [it, added] = posteriors_by_audio.try_emplace(u.audio);
        if (added)
          it->second = scorer.score(u.audio.extension() == ".mpg" ? extract_audio(u.audio) : load_audio(u.audio),
                                    regression_choice.posterior_scale);
        posteriors_of[&u.data.timeline] = &it->second;
        if (regression_choice.transcript_features != 0)
          transcript_features_of[&u.data.timeline] =
              transcript_features(u.data.timeline, it->second, regression_choice.transcript_features);
      }
    // "this method" is `animate` with the transcript: the units, and a share of the lips regressed from the voice.
    auto with_voice = [&](const Timeline& t, const UnitModel& m, SynthesisOptions options) {
      options.posteriors = posteriors_of.at(&t);
      options.regression = regression_for(m);
      if (regression_choice.transcript_features != 0) {
        options.posteriors = &transcript_features_of.at(&t);
        auto found = transcript_regression_of.find(&m);
        options.regression = &(found != transcript_regression_of.end() ? found->second : transcript_regression_of.at(&model));
      }
      options.transcript_regression_weight = regression_choice.transcript_weight;
      return from_synthesis(t, m, options);
    };

    SynthesisOptions first_instance = ours, least_energy = ours, gradient_descent = ours, no_enforcement = ours,
                     vowels_only = ours, coming_vowel_only = ours;
    least_energy.motion.selection_temperature = 0;
    gradient_descent.motion.solver = ScaleSolver::GradientDescent;
    vowels_only.blend.coarticulate_consonants = false;
    coming_vowel_only.blend.consonant_targets = {};
    first_instance.motion.selection = UnitSelection::FirstInstance;
    no_enforcement.motion.enforce_bilabial_closure = false, no_enforcement.blend.close_bilabials = false;
    std::vector<Method> methods = {
        {"this method", [&](const Timeline& t, const UnitModel& m) { return with_voice(t, m, ours); }},
        {"ablation: the units alone (no lips from the voice)",
         [&](const Timeline& t, const UnitModel& m) { return from_synthesis(t, m, ours); }},
        {"one-speaker model (s1)", [&](const Timeline& t, const UnitModel&) { return from_synthesis(t, one_speaker, ours); }},
        {"baseline: hold targets, linear ramps", [&](const Timeline& t, const UnitModel& m) { return hold_and_ramp(t, m); }},
        {"baseline: Gaussian interpolation", [&](const Timeline& t, const UnitModel& m) { return gaussian_interpolation(t, m); }},
        {"ablation: no unit selection", [&](const Timeline& t, const UnitModel& m) { return with_voice(t, m, first_instance); }},
        {"ablation: least-E instances alone (no selection temperature)",
         [&](const Timeline& t, const UnitModel& m) { return with_voice(t, m, least_energy); }},
        {"ablation: gradient descent", [&](const Timeline& t, const UnitModel& m) { return with_voice(t, m, gradient_descent); }},
        {"ablation: no closure enforcement",
         [&](const Timeline& t, const UnitModel& m) { return with_voice(t, m, no_enforcement); }},
        {"ablation: Gaussians in vowels only",
         [&](const Timeline& t, const UnitModel& m) { return with_voice(t, m, vowels_only); }},
        {"ablation: consonants show the coming vowel alone (not i and u too)",
         [&](const Timeline& t, const UnitModel& m) { return with_voice(t, m, coming_vowel_only); }},
    };
    // --voice-only: the same utterances from their audio alone (GRID's <speaker>/audio/<id>.flac; the grid-eval and
    // adaptation sets keep theirs in their videos and are left out). Closure is still at the transcript's p/b/m.
    std::map<const Timeline*, std::filesystem::path> audio_of;
    std::map<const Timeline*, Timeline> recognised;
    std::map<const UnitModel*, PhoneConfusion> confusion_of;       // a fold's confusions, counted without its left-out speaker
    std::map<const UnitModel*, LipRegression> live_regression_of;  // likewise the live regression
    SynthesisOptions as_recognised = ours;
    as_recognised.recognition_samples = 0;
    if (voice_only) {
      std::vector<Timeline> training_recognised;
      for (const TrainingUtterance& u : training)
        training_recognised.push_back(
            recognised_timeline(grid / u.speaker / "audio" / (u.id + ".flac"),
                                cache.empty() ? cache : cache / ("recognised_" + u.speaker + "_" + u.id + ".json")));
      confusion_of[&model] = confusion_without(training, training_recognised, "");
      for (const auto& [speaker, fold_model] : fold_models)
        confusion_of[fold_model.get()] = confusion_without(training, training_recognised, speaker);
      for (const Set& set : sets) {
        if (set.pool != "validation") continue;
        for (const Utterance& u : set.utterances) {
          const std::filesystem::path audio = grid / u.data.speaker / "audio" / (u.data.id + ".flac");
          audio_of[&u.data.timeline] = audio;
          recognised[&u.data.timeline] = recognised_timeline(
              audio, cache.empty() ? cache : cache / ("recognised_" + u.data.speaker + "_" + u.data.id + ".json"));
        }
      }
      // The live regression likewise, on the posteriors as a live stream scores them (align/live_phone_posteriors.h).
      if (live) {
        LivePhonePosteriors live_scorer;
        const std::map<std::string, LipRegressionSums> live_sums = lip_regression_sums(
            grid, training, model.speakers, [&](const Audio& a) { return live_scorer.score(a); },
            [&](const std::vector<std::string>& classes) {
              return lip_regression_layout(classes, regression_choice.reach, regression_choice.step,
                                           regression_choice.live_ahead);
            });
        live_regression_of[&model] = lip_regression_without(live_sums, "", regression_choice.live_ridge);
        for (const auto& [speaker, fold_model] : fold_models)
          live_regression_of[fold_model.get()] = lip_regression_without(live_sums, speaker, regression_choice.live_ridge);
      }
      auto regressed = [&](double weight) {
        return [&, weight](const Timeline& t, const UnitModel& m) {
          SynthesisOptions options = ours;
          options.confusion = &confusion_of.at(&m);
          options.posteriors = posteriors_of.at(&t);
          options.regression = regression_for(m);
          options.regression_weight = weight;
          return from_synthesis(recognised.at(&t), m, options);
        };
      };
      // Inserted after "this method", offline first.
      std::vector<Method> voice = {
          Method{"voice only, offline (expected lips)",
                 [&](const Timeline& t, const UnitModel& m) {
                   SynthesisOptions options = ours;
                   options.confusion = &confusion_of.at(&m);
                   return from_synthesis(recognised.at(&t), m, options);
                 }},
          Method{"voice only, offline (lip regression, PocketSphinx's phones)", regressed(1)},
          Method{"voice only, offline (regression and expected lips mixed)", regressed(regression_choice.weight)},
          Method{"voice only, offline (lip regression, phones of a loop over the posteriors: animate)",
                 [&](const Timeline& t, const UnitModel& m) {
                   SynthesisOptions options = ours;
                   options.posteriors = posteriors_of.at(&t);
                   options.regression = regression_for(m);
                   const Timeline loop = phone_loop_timeline(*posteriors_of.at(&t), recognised.at(&t).segments.back().end,
                                                             regression_choice.loop_entry_cost);
                   return from_synthesis(loop, m, options);
                 }},
          Method{"voice only, offline (phones as recognised)",
                 [&](const Timeline& t, const UnitModel& m) { return from_synthesis(recognised.at(&t), m, as_recognised); }}};
      auto live_stream = [&](const Timeline& t, const UnitModel& m) {
        StreamOptions stream;
        stream.live_regression = &live_regression_of.at(&m);
        stream.live_recognition_history = regression_choice.live_history;
        stream.live_seam_seconds = regression_choice.live_seam;
        stream.live_closure_threshold = regression_choice.live_closure_threshold;
        return from_live_stream(audio_of.at(&t), m, ours, 0.15, stream);
      };
      // `vocalip stream` with the transcript: the units and the live regression's share (weight 0: the units alone).
      auto live_with_transcript = [&](double weight) {
        return [&, weight](const Timeline& t, const UnitModel& m) {
          StreamOptions stream;
          stream.live_regression = &live_regression_of.at(&m);
          SynthesisOptions options = ours;
          options.transcript_regression_weight = weight;
          const Transcript transcript = transcript_of(t);
          return from_live_stream(audio_of.at(&t), m, options, 0.15, stream, &transcript);
        };
      };
      if (live) {
        voice.push_back(Method{"with the transcript, live (150 ms look-ahead; units and live regression: stream)",
                               live_with_transcript(regression_choice.transcript_weight)});
        voice.push_back(Method{"with the transcript, live (150 ms look-ahead; units alone: stream before)", live_with_transcript(0)});
        voice.push_back(Method{"voice only, live (150 ms look-ahead; live regression, phone loop: stream)", live_stream});
      }
      methods.insert(methods.begin() + 1, voice.begin(), voice.end());
      if (only_live)
        std::erase_if(methods,
                      [](const Method& m) { return m.name != "this method" && m.name.find(", live (") == std::string::npos; });
    }
    if (compared)
      methods.insert(methods.begin() + 2,
                     Method{"model " + compare_model.filename().string(),
                            [&](const Timeline& t, const UnitModel&) { return from_synthesis(t, *compared, ours); }});

    std::printf(
        "Synthesis accuracy on GRID, forced-aligned timelines; validation leaves each speaker but s1 out in turn (model of the "
        "whole training split: %zu utterances of %zu speakers, %zu units, %zu bytes, trained in %.1f s, %s)\n",
        training.size(), model.speakers.size(), model.units.size(), serialize_model(model).size(), train_seconds,
        same             ? "byte-identical to the embedded default model"
        : !cache.empty() ? "differs from the embedded default model: the cached timelines are rounded to microseconds or older"
                         : "differs from the embedded default model (retrain it?)");
    if (voice_only)
      std::printf(
          "voice only: recognised phones (PocketSphinx's, align/phone_recognition.h, or a loop over the posteriors); the lip "
          "regression on phone posteriors learnt on each fold's training speakers (synth/lip_regression.h); expected lips "
          "under PocketSphinx's phones' confusions, counted on each fold's training speakers (the embedded "
          "data/recognition/en_confusion.tsv is counted on the loop's phones, as `align` gives them)\n");
    std::printf(
        "traj = estimated lip motion (eq. 1); shown = sum K_n w_n of the weights (eq. 2); baselines have one curve; pooled rows "
        "z-score each speaker, then pool\n\n");
    std::printf(
        "| set | method | speech: r height traj | r height shown | r width traj | r width shown | whole clip: r height traj | r "
        "height shown | r width traj | r width shown | closure on a rig |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    std::map<std::string, std::map<std::string, std::vector<const Samples*>>> pools;  // pool -> method -> parts
    std::vector<std::string> pool_order;
    std::vector<std::unique_ptr<Scores>> kept;
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> dump(nullptr, std::fclose);
    if (!dump_path.empty()) {
      dump.reset(std::fopen(dump_path.c_str(), "w"));
      if (!dump) throw Error("cannot write " + dump_path.string());
      std::fprintf(dump.get(), "set\tutterance\ttime\tphone\tgroup\tspeech\twidth\theight\ttraj_width\ttraj_height\tshown_width\tshown_height\n");
    }
    for (const Set& set : sets) {
      if (!pools.count(set.pool)) pool_order.push_back(set.pool);
      for (const Method& method : methods) {
        // Adapted models are this method's alone; the other methods' rows are those of the unadapted sets.
        const bool adapted = set.pool.find("adapt") != std::string::npos;
        if (adapted && method.name != "this method") continue;
        if ((method.name.rfind("voice only", 0) == 0 || method.name.find(", live (") != std::string::npos) &&
            (set.utterances.empty() || !recognised.count(&set.utterances.front().data.timeline)))
          continue;
        auto s = std::make_unique<Scores>();
        try {
          for (const Utterance& u : set.utterances) {
            const Estimate e = method.run(u.data.timeline, *set.model);
            score(u, e, *s);
            if (dump && set.pool == "validation" && method.name == "this method") dump_frames(set.name, u, e, dump.get());
          }
        } catch (const Error& e) {  // a model of little data may lack a vowel: a
                                    // row of its own, not the end of the run
          std::printf("| %s | %s | cannot synthesise: %s |\n", set.name.c_str(), method.name.c_str(), e.what());
          continue;
        }
        print_row(set.name, method.name, s->speech, s->clip,
                  static_cast<double>(s->rig_closed) / static_cast<double>(s->bilabials));
        pools[set.pool][method.name].push_back(&s->speech);
        pools[set.pool][method.name + " clip"].push_back(&s->clip);
        kept.push_back(std::move(s));
      }
    }
    for (const std::string& pool : pool_order)
      for (const Method& method : methods) {
        if (!pools[pool].count(method.name)) continue;
        print_row("pooled: " + pool, method.name, pooled(pools[pool][method.name]), pooled(pools[pool][method.name + " clip"]),
                  std::nan(""));
      }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
    std::printf("\n");
    for (const Set& set : sets) std::printf("%s: %zu utterances; ", set.name.c_str(), set.utterances.size());
    std::printf("whole run %.1f s\n", seconds);
  } catch (const Error& e) {
    std::cerr << "synthesis_accuracy: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
