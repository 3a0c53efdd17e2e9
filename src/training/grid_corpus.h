#pragma once
// The GRID corpus of ../shared/data/grid (see its README): which utterances train the default model and which
// validate it, and reading one utterance into training data.
//
// The split, in one place: every speaker of the manifest trains the default model, except every kGridHeldOutEvery-th
// of s1's ids in sorted order (positions 9, 19, 29, ...), which are validation sentences. Choices are validated on
// speakers no model has seen: each speaker but s1 (grid_fold_speakers) is held out in turn, validated by a model
// trained on the rest (grid_training_without). (data/grid-eval is reserved for final measurement and is never
// read here.)
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "align/aligner.h"
#include "text/transcript.h"
#include "training/train.h"
#include "training/word_timeline.h"

namespace vocalip {

inline constexpr size_t kGridHeldOutEvery = 10;
// The speaker with most utterances: its held-out sentences validate the default model itself.
inline constexpr const char* kGridMainSpeaker = "s1";

enum class GridSplit { Training, ValidationSentences };

struct GridUtteranceId {
  std::string speaker;
  std::string id;
  std::string transcript;
};

// From grid_dir/manifest.tsv; sorted by speaker, then id. Throws Error if the manifest is missing or malformed.
std::vector<GridUtteranceId> grid_utterances(const std::filesystem::path& grid_dir, GridSplit split);

// The speakers that the leave-one-speaker-out validation holds out in turn: every speaker of the manifest but
// kGridMainSpeaker, sorted.
std::vector<std::string> grid_fold_speakers(const std::filesystem::path& grid_dir);

// One fold: the training split without `speaker`, and every utterance of `speaker` (sorted by id).
std::vector<GridUtteranceId> grid_training_without(const std::filesystem::path& grid_dir, const std::string& speaker);
std::vector<GridUtteranceId> grid_speaker_utterances(const std::filesystem::path& grid_dir, const std::string& speaker);

// A GRID word alignment (`start end word` in 1/25000 s; sil and sp are pauses) with each word's phones from the
// English front end (text/english.h). Throws Error with the line for malformed input.
std::vector<TimedWord> parse_grid_alignment(std::string_view text, std::string_view source_name);

// GRID's own word alignment of an utterance (<speaker>/align/<id>.align), parsed as above.
std::vector<TimedWord> read_grid_alignment(const std::filesystem::path& grid_dir, const GridUtteranceId& utterance);

// A GRID transcript for the aligner: each word with the pronunciation parse_grid_alignment gives it (so "a" is the
// letter, EY). Throws Error for a word that does not read as one English word.
Transcript grid_transcript(std::string_view text);

// Lips (gaps bridged) and a phone timeline. With an aligner, the timeline is forced-aligned from the utterance's
// audio (<speaker>/audio/<id>.flac) and its transcript; Timeline::low_confidence is the aligner's verdict
// (train_model drops such utterances and counts their units). Without one, it comes from GRID's word alignment
// (timeline_from_word_alignment: the fallback for word timings without audio). Throws Error naming the utterance.
TrainingUtterance load_grid_utterance(const std::filesystem::path& grid_dir, const GridUtteranceId& utterance,
                                      Aligner* aligner = nullptr);

// For each word of `reference` (pauses aside), in order: the aligned start minus the reference start, then the
// aligned end minus the reference end, in seconds. The timeline's non-pause phones must be the reference words'
// phones in order; throws Error otherwise.
std::vector<double> word_boundary_differences(const Timeline& aligned, const std::vector<TimedWord>& reference);

}  // namespace vocalip
