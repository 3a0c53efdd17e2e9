#pragma once
// The GRID corpus of ../shared/data/grid (see its README): which utterances train the default model and which
// validate it, and reading one utterance into training data.
//
// The split, in one place: speaker s1 trains, except every kGridHeldOutEvery-th of its ids in sorted order
// (positions 9, 19, 29, ...), which are validation sentences; speakers s26 and s31 are validation speakers that
// training never sees. (data/grid-eval is reserved for final measurement and is never read here.)
#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "model/train.h"
#include "model/word_timeline.h"

namespace vocalip {

inline constexpr size_t kGridHeldOutEvery = 10;
inline constexpr const char* kGridTrainingSpeaker = "s1";
inline constexpr std::array<const char*, 2> kGridValidationSpeakers = {"s26", "s31"};

enum class GridSplit { Training, ValidationSentences, ValidationSpeakers };

struct GridUtteranceId {
  std::string speaker;
  std::string id;
  std::string transcript;
};

// From grid_dir/manifest.tsv; sorted by speaker, then id. Throws Error if the manifest is missing or malformed.
std::vector<GridUtteranceId> grid_utterances(const std::filesystem::path& grid_dir, GridSplit split);

// A GRID word alignment (`start end word` in 1/25000 s; sil and sp are pauses) with each word's phones from
// the English front end (text/english.h). Throws Error with the line for malformed input.
std::vector<TimedWord> parse_grid_alignment(std::string_view text, std::string_view source_name);

// Lips (gaps bridged) and a phone timeline from the word alignment (timeline_from_word_alignment: the
// fallback until forced phone alignment of the GRID audio replaces it).
TrainingUtterance load_grid_utterance(const std::filesystem::path& grid_dir, const GridUtteranceId& utterance);

}  // namespace vocalip
