#include "training/grid_corpus.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "audio/audio.h"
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

// Every manifest row by speaker, each speaker's ids sorted.
std::map<std::string, std::vector<GridUtteranceId>> manifest_by_speaker(const std::filesystem::path& grid_dir) {
  const std::filesystem::path manifest = grid_dir / "manifest.tsv";
  std::map<std::string, std::vector<GridUtteranceId>> by_speaker;
  for (const TsvRow& row : parse_tsv(read_text(manifest, "GRID manifest"))) {
    if (row.fields.size() < 3)
      throw Error(manifest.string() + " line " + std::to_string(row.line) + ": expected speaker, id, transcript");
    if (row.fields[0] == "speaker") continue;  // header
    by_speaker[row.fields[0]].push_back({row.fields[0], row.fields[1], row.fields[2]});
  }
  for (auto& [speaker, ids] : by_speaker)
    std::sort(ids.begin(), ids.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return by_speaker;
}

}  // namespace

std::vector<GridUtteranceId> grid_utterances(const std::filesystem::path& grid_dir, GridSplit split) {
  std::vector<GridUtteranceId> out;
  for (const auto& [speaker, ids] : manifest_by_speaker(grid_dir))
    for (size_t i = 0; i < ids.size(); ++i) {
      const bool held_out = speaker == kGridMainSpeaker && i % kGridHeldOutEvery == kGridHeldOutEvery - 1;
      if (held_out == (split == GridSplit::ValidationSentences)) out.push_back(ids[i]);
    }
  return out;
}

std::vector<std::string> grid_fold_speakers(const std::filesystem::path& grid_dir) {
  std::vector<std::string> out;
  for (const auto& [speaker, ids] : manifest_by_speaker(grid_dir))
    if (speaker != kGridMainSpeaker) out.push_back(speaker);
  return out;
}

std::vector<GridUtteranceId> grid_training_without(const std::filesystem::path& grid_dir, const std::string& speaker) {
  std::vector<GridUtteranceId> out = grid_utterances(grid_dir, GridSplit::Training);
  std::erase_if(out, [&](const GridUtteranceId& u) { return u.speaker == speaker; });
  return out;
}

std::vector<GridUtteranceId> grid_speaker_utterances(const std::filesystem::path& grid_dir, const std::string& speaker) {
  auto by_speaker = manifest_by_speaker(grid_dir);
  auto it = by_speaker.find(speaker);
  if (it == by_speaker.end()) throw Error("GRID manifest: no speaker '" + speaker + "'");
  return it->second;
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

std::vector<TimedWord> read_grid_alignment(const std::filesystem::path& grid_dir, const GridUtteranceId& utterance) {
  const std::filesystem::path path = grid_dir / utterance.speaker / "align" / (utterance.id + ".align");
  return parse_grid_alignment(read_text(path, "GRID alignment"), path.string());
}

Transcript grid_transcript(std::string_view text) {
  Transcript transcript;
  transcript.language = Language::English;
  for (const std::string& word : split_words(text)) {
    std::vector<std::string> phones = pronounce(word);
    if (phones.empty())
      throw Error("GRID transcript '" + std::string(text) + "': word '" + word + "' does not read as one English word");
    transcript.words.push_back({word, std::move(phones)});
  }
  if (transcript.words.empty()) throw Error("empty GRID transcript");
  return transcript;
}

TrainingUtterance load_grid_utterance(const std::filesystem::path& grid_dir, const GridUtteranceId& utterance, Aligner* aligner) {
  const std::filesystem::path speaker_dir = grid_dir / utterance.speaker;
  TrainingUtterance out;
  out.speaker = utterance.speaker;
  out.id = utterance.id;
  out.lips = read_lip_track(speaker_dir / "lips" / (utterance.id + ".csv"));
  if (!aligner) {
    out.timeline = timeline_from_word_alignment(read_grid_alignment(grid_dir, utterance));
    return out;
  }
  try {
    out.timeline =
        aligner->align(load_audio(speaker_dir / "audio" / (utterance.id + ".flac")), grid_transcript(utterance.transcript));
  } catch (const Error& e) {
    throw Error("GRID " + utterance.speaker + "/" + utterance.id + ": " + e.what());
  }
  return out;
}

std::vector<double> word_boundary_differences(const Timeline& aligned, const std::vector<TimedWord>& reference) {
  std::vector<const PhoneSegment*> phones;
  for (const PhoneSegment& s : aligned.segments)
    if (s.phone != kPause) phones.push_back(&s);
  std::vector<double> differences;
  size_t next = 0;
  for (const TimedWord& word : reference) {
    if (word.phones.empty()) continue;
    // Words are matched by their phones, not by name, so a word said twice in a row stays two words.
    for (size_t k = 0; k < word.phones.size(); ++k)
      if (next + k >= phones.size() || phones[next + k]->phone != word.phones[k])
        throw Error("the aligned timeline does not hold the phones of the word '" + word.text + "' where the reference has them");
    differences.push_back(phones[next]->start - word.start);
    differences.push_back(phones[next + word.phones.size() - 1]->end - word.end);
    next += word.phones.size();
  }
  if (next != phones.size()) throw Error("the aligned timeline has phones beyond the reference's words");
  return differences;
}

}  // namespace vocalip
