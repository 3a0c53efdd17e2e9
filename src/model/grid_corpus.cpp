#include "model/grid_corpus.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/tsv.h"
#include "text/english.h"

namespace vocalip {
namespace {

std::string read_text(const std::filesystem::path& path, std::string_view what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + std::string(what) + " '" + path.string() + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// GRID's only "a" is the letter (the grammar has no article); the dictionary's first reading is the article.
const std::map<std::string, std::vector<std::string>, std::less<>> kGridPronunciations = {{"a", {"EY"}}};

std::vector<std::string> pronounce(const std::string& word) {
  if (auto it = kGridPronunciations.find(word); it != kGridPronunciations.end()) return it->second;
  static const EnglishFrontEnd front_end;
  Transcript transcript = front_end.read(word);
  if (transcript.words.size() != 1) return {};
  return transcript.words.front().phones;
}

}  // namespace

std::vector<GridUtteranceId> grid_utterances(const std::filesystem::path& grid_dir, GridSplit split) {
  const std::filesystem::path manifest = grid_dir / "manifest.tsv";
  std::map<std::string, std::vector<GridUtteranceId>> by_speaker;
  for (const TsvRow& row : parse_tsv(read_text(manifest, "GRID manifest"))) {
    if (row.fields.size() < 3) throw Error(manifest.string() + " line " + std::to_string(row.line) + ": expected speaker, id, transcript");
    if (row.fields[0] == "speaker") continue;  // header
    by_speaker[row.fields[0]].push_back({row.fields[0], row.fields[1], row.fields[2]});
  }
  std::vector<GridUtteranceId> out;
  if (split == GridSplit::ValidationSpeakers) {
    for (const char* speaker : kGridValidationSpeakers) {
      auto& ids = by_speaker[speaker];
      std::sort(ids.begin(), ids.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
      out.insert(out.end(), ids.begin(), ids.end());
    }
    return out;
  }
  auto ids = by_speaker[kGridTrainingSpeaker];
  std::sort(ids.begin(), ids.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  for (size_t i = 0; i < ids.size(); ++i) {
    bool held_out = i % kGridHeldOutEvery == kGridHeldOutEvery - 1;
    if (held_out == (split == GridSplit::ValidationSentences)) out.push_back(ids[i]);
  }
  return out;
}

std::vector<TimedWord> parse_grid_alignment(std::string_view text, std::string_view source_name) {
  constexpr double kUnitsPerSecond = 25000;
  std::vector<TimedWord> words;
  std::istringstream in{std::string(text)};
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    auto fields = split_words(line);
    if (fields.empty()) continue;
    auto fail = [&](const std::string& what) {
      throw Error(std::string(source_name) + " line " + std::to_string(line_number) + ": " + what);
    };
    if (fields.size() != 3) fail("expected 'start end word'");
    TimedWord word;
    try {
      size_t used_start = 0, used_end = 0;
      word.start = std::stod(fields[0], &used_start) / kUnitsPerSecond;
      word.end = std::stod(fields[1], &used_end) / kUnitsPerSecond;
      if (used_start != fields[0].size() || used_end != fields[1].size()) fail("times must be numbers");
    } catch (const std::logic_error&) {
      fail("times must be numbers");
    }
    word.text = fields[2];
    if (word.text != "sil" && word.text != "sp") {
      word.phones = pronounce(word.text);
      if (word.phones.empty()) fail("word '" + word.text + "' does not read as one English word");
    }
    words.push_back(std::move(word));
  }
  if (words.empty()) throw Error(std::string(source_name) + ": no words");
  return words;
}

TrainingUtterance load_grid_utterance(const std::filesystem::path& grid_dir, const GridUtteranceId& utterance) {
  const std::filesystem::path speaker_dir = grid_dir / utterance.speaker;
  const std::filesystem::path align_path = speaker_dir / "align" / (utterance.id + ".align");
  TrainingUtterance out;
  out.speaker = utterance.speaker;
  out.id = utterance.id;
  out.lips = read_lip_track(speaker_dir / "lips" / (utterance.id + ".csv"));
  out.timeline = timeline_from_word_alignment(parse_grid_alignment(read_text(align_path, "GRID alignment"), align_path.string()));
  return out;
}

}  // namespace vocalip
