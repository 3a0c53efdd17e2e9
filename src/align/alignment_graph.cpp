#include "align/alignment_graph.h"

#include <algorithm>
#include <array>

#include "core/error.h"
#include "phones/phone_set.h"

namespace vocalip::align {
namespace {

struct AcousticPhone {
  int id;
  int phone;  // index of the transcript phone within its word
};

struct AcousticWord {
  int index;  // into Transcript::words
  std::vector<AcousticPhone> phones;
};

// How a word meets its neighbour: straight on, or through a pause (then its context is silence).
enum Join { Joined = 0, Paused = 1 };

// The transcript as acoustic phones, word by word; words without phones are left out. Pause phones in a
// transcript are left out too: pauses are detected, not assumed.
std::vector<AcousticWord> acoustic_words(const Transcript& transcript, const AcousticModel& model) {
  const PhoneSet& phones = phone_set(transcript.language);
  std::vector<AcousticWord> words;
  for (size_t w = 0; w < transcript.words.size(); ++w) {
    AcousticWord word{int(w), {}};
    const auto& written = transcript.words[w];
    for (size_t p = 0; p < written.phones.size(); ++p) {
      if (written.phones[p] == kPause) continue;
      for (const auto& name : phones.at(written.phones[p]).acoustic) {
        const int id = model.phone_id(name);
        if (id < 0)
          throw Error("phone '" + written.phones[p] + "' of word '" + written.text + "' uses acoustic phone '" +
                      name + "', which the acoustic model does not have");
        word.phones.push_back({id, int(p)});
      }
    }
    if (!word.phones.empty()) words.push_back(std::move(word));
  }
  if (words.empty()) throw Error("the transcript has no phones to align");
  return words;
}

class GraphBuilder {
 public:
  explicit GraphBuilder(const AcousticModel& model) : model_(model), silence_(model.silence_id()) {}

  AlignmentGraph build(const std::vector<AcousticWord>& words) {
    const int leading = add_pause(false, {});
    graph_.start_nodes.push_back(leading);
    std::vector<int> into_joined, into_paused{leading};
    for (size_t w = 0; w < words.size(); ++w) {
      graph_.acoustic_phones += int(words[w].phones.size());
      const int left = w > 0 ? words[w - 1].phones.back().id : -1;
      const int right = w + 1 < words.size() ? words[w + 1].phones.front().id : -1;
      const auto [entries, exits] = add_word(words[w], left, right);
      for (int node : entries[Joined]) graph_.nodes[node].predecessors = into_joined;
      for (int node : entries[Paused]) graph_.nodes[node].predecessors = into_paused;
      if (w == 0) graph_.start_nodes.insert(graph_.start_nodes.end(), entries[Paused].begin(), entries[Paused].end());
      const bool last = w + 1 == words.size();
      into_joined = exits[Joined];
      into_paused = {add_pause(!last, exits[Paused])};
      if (last) {
        graph_.final_nodes = exits[Paused];
        graph_.final_nodes.push_back(into_paused.front());
      }
    }
    graph_.furthest_successor.resize(graph_.nodes.size());
    for (size_t n = 0; n < graph_.nodes.size(); ++n) {
      graph_.furthest_successor[n] = int(n);
      for (int p : graph_.nodes[n].predecessors) graph_.furthest_successor[size_t(p)] = int(n);
    }
    return std::move(graph_);
  }

 private:
  using NodeSets = std::array<std::vector<int>, 2>;  // by Join

  int add_node(PhoneHmm hmm, int word, int phone, std::vector<int> predecessors) {
    graph_.nodes.push_back({hmm, word, phone, false, std::move(predecessors)});
    return int(graph_.nodes.size()) - 1;
  }

  int add_pause(bool between_words, std::vector<int> predecessors) {
    const int node = add_node(model_.hmm(silence_, silence_, silence_, WordPosition::Single), -1, -1,
                              std::move(predecessors));
    graph_.nodes[size_t(node)].between_words = between_words;
    return node;
  }

  // Adds the nodes of one word; returns its entry nodes (by how the word is entered) and exit nodes (by how
  // it is left). left/right: the neighbouring words' edge phones, -1 at the ends of the utterance.
  std::pair<NodeSets, NodeSets> add_word(const AcousticWord& word, int left, int right) {
    const auto& phones = word.phones;
    const size_t n = phones.size();
    const std::array<int, 2> left_context{left, silence_}, right_context{right, silence_};
    auto joins = [](int neighbour) { return neighbour < 0 ? std::vector<Join>{Paused} : std::vector<Join>{Joined, Paused}; };
    auto node_for = [&](size_t i, int lc, int rc, std::vector<int> predecessors) {
      const WordPosition position = n == 1 ? WordPosition::Single
                                    : i == 0 ? WordPosition::Begin
                                    : i + 1 == n ? WordPosition::End
                                                 : WordPosition::Internal;
      return add_node(model_.hmm(phones[i].id, lc, rc, position), word.index, phones[i].phone, std::move(predecessors));
    };
    NodeSets entries, exits;
    if (n == 1) {
      for (Join in : joins(left))
        for (Join out : joins(right)) {
          const int node = node_for(0, left_context[in], right_context[out], {});
          entries[in].push_back(node);
          exits[out].push_back(node);
        }
      return {entries, exits};
    }
    std::vector<int> previous;
    for (Join in : joins(left)) {
      entries[in].push_back(node_for(0, left_context[in], phones[1].id, {}));
      previous.push_back(entries[in].back());
    }
    for (size_t i = 1; i + 1 < n; ++i) previous = {node_for(i, phones[i - 1].id, phones[i + 1].id, previous)};
    for (Join out : joins(right)) exits[out].push_back(node_for(n - 1, phones[n - 2].id, right_context[out], previous));
    return {entries, exits};
  }

  const AcousticModel& model_;
  const int silence_;
  AlignmentGraph graph_;
};

}  // namespace

AlignmentGraph build_alignment_graph(const Transcript& transcript, const AcousticModel& model) {
  return GraphBuilder(model).build(acoustic_words(transcript, model));
}

}  // namespace vocalip::align
