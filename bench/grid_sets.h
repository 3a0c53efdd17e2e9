#pragma once
// The utterances the synthesis accuracy benchmark scores: GRID utterances with their measured lips normalised like
// the model's units, their speech frames, their forced-aligned timelines (cached), and captured videos.
#include <filesystem>
#include <string>
#include <vector>

#include "model/unit_model.h"
#include "synth/lip_trajectory.h"
#include "tracks/lip_track.h"
#include "training/grid_corpus.h"
#include "training/train.h"

namespace vocalip::bench {

inline constexpr double kSpeechMarginSeconds = 0.1;  // speech frames: this far around the GRID words

struct Measured {
  std::vector<double> times;
  std::vector<LipSample> lips;  // normalised like the model's units
  std::vector<bool> valid;
};

struct Utterance {
  TrainingUtterance data;  // lips (the reference) and the aligned timeline
  Measured measured;
  double speech_begin = 0, speech_end = 0;  // kSpeechMarginSeconds around the GRID words
  std::filesystem::path audio;              // <speaker>/audio/<id>.flac, else the sound track of <speaker>/video/<id>.mpg
};

// One row group of the table: one speaker's utterances and the model that has not seen them.
struct Set {
  std::string name;
  std::string pool;  // sets of one pool are pooled (z-scored per set) into one row per method
  std::vector<Utterance> utterances;
  const UnitModel* model = nullptr;
};

// The measured lips in the speaker's normalisation.
Measured normalise(const LipTrack& track, const SpeakerModel& speaker);

// A speaker's own neutral and range from their lips and aligned timelines, as the trainer finds them.
SpeakerModel own_normalisation(const std::string& name, const std::vector<TrainingUtterance>& utterances);

// The utterance with its lips normalised and its speech frames from the GRID word timings below grid.
Utterance make_utterance(const std::filesystem::path& grid, TrainingUtterance data, const SpeakerModel& normalisation);

// The utterance with its timeline forced-aligned from its audio by a fresh Aligner (as align_grid_corpus does), or
// read from the cache folder if it holds it (and written there if not).
TrainingUtterance load_aligned(const std::filesystem::path& grid, const GridUtteranceId& id, const std::filesystem::path& cache);

// load_aligned of every id, with progress on stderr.
std::vector<TrainingUtterance> load_all(const std::filesystem::path& grid, const std::vector<GridUtteranceId>& ids,
                                        const std::filesystem::path& cache, const char* what);

// The utterances of one speaker folder that kept their video: lips captured from the video, timeline forced-aligned
// from the video's audio and the words of the GRID alignment (as `vocalip capture`).
std::vector<TrainingUtterance> load_captured_speaker(const std::filesystem::path& speaker_dir);

}  // namespace vocalip::bench
