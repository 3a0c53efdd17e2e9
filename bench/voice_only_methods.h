#pragma once
// Voice-only estimates for the synthesis accuracy benchmark (--voice-only): the lips vocalip gives from an
// utterance's audio alone, offline (recognised phones, then synthesis, as `vocalip animate AUDIO` without text)
// and live (`vocalip stream` without text: 100 ms pieces, the stream's look-ahead).
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "align/phone_posteriors.h"
#include "audio/audio.h"
#include "core/timeline.h"
#include "model/unit_model.h"
#include "stream/streaming_lip_sync.h"
#include "synth/lip_regression.h"
#include "synth/phone_confusion.h"
#include "synth/synthesize.h"
#include "synthesis_methods.h"
#include "training/lip_regression_training.h"
#include "training/train.h"

namespace vocalip::bench {

// The phones recognised from the audio file, kept as JSON labels in cache_file if it is not empty (and read from
// it when it exists).
Timeline recognised_timeline(const std::filesystem::path& audio_file, const std::filesystem::path& cache_file);

// The recogniser's confusions counted as tools/train_phone_confusion counts them, over the utterances of every
// speaker but left_out (empty: all) whose alignment is confident; recognised[i] is training[i]'s.
PhoneConfusion confusion_without(const std::vector<TrainingUtterance>& training, const std::vector<Timeline>& recognised,
                                 const std::string& left_out);

// Each training speaker's lip regression sums over their confidently aligned utterances (their audio's posteriors as
// score gives them; lips normalised with their entry of speakers, the model's), with the taps layout gives for the
// posteriors' classes.
std::map<std::string, LipRegressionSums> lip_regression_sums(
    const std::filesystem::path& grid, const std::vector<TrainingUtterance>& training, const std::vector<SpeakerModel>& speakers,
    const std::function<FramePosteriors(const Audio&)>& score,
    const std::function<LipRegression(const std::vector<std::string>&)>& layout);

// The regression learnt from every speaker's sums but left_out's.
LipRegression lip_regression_without(const std::map<std::string, LipRegressionSums>& sums, const std::string& left_out,
                                     double ridge);

// The live stream's frames (without text, or with transcript): trajectory = the frames' lip estimate, shown = sum K_n
// w_n of their weights. stream: its options but the synthesis ones (options) and the look-ahead.
Estimate from_live_stream(const std::filesystem::path& audio_file, const UnitModel& model, const SynthesisOptions& options,
                          double lookahead, StreamOptions stream = {}, const Transcript* transcript = nullptr);

}  // namespace vocalip::bench
