#pragma once
// Private to align/: the graph the aligner searches. Each node is one context-dependent acoustic phone (a
// 3-state HMM) of the transcript, or a pause. Between two words the path either goes straight on (the
// phones see each other as context) or through an optional pause (the phones see silence); so the last
// phone of a word has one node per right context, the first phone one per left context. Nodes are in
// topological order: every edge goes from a lower to a higher index.
#include <vector>

#include "align/acoustic_model.h"
#include "text/transcript.h"

namespace vocalip::align {

struct GraphNode {
  PhoneHmm hmm;
  int word = -1;   // index into Transcript::words; -1 for a pause
  int phone = -1;  // index of the transcript phone within the word (several acoustic phones may share one)
  bool between_words = false;  // an optional pause between two words (not the leading or trailing one)
  std::vector<int> predecessors;
};

struct AlignmentGraph {
  std::vector<GraphNode> nodes;
  std::vector<int> start_nodes;  // nodes a path may begin in
  std::vector<int> final_nodes;  // nodes a path may end in
  std::vector<int> furthest_successor;  // per node: the highest node index it leads to (itself if none)
  int acoustic_phones = 0;  // on every path; each takes at least 3 frames
};

// Throws Error if the transcript has no phones or a phone without acoustic phones in the model.
AlignmentGraph build_alignment_graph(const Transcript& transcript, const AcousticModel& model);

}  // namespace vocalip::align
