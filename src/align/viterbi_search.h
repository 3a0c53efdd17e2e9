#pragma once
// Private to align/: frame-synchronous Viterbi search over an AlignmentGraph with beam pruning. Only the
// band of nodes inside the beam is touched and remembered per frame, so time and memory grow with the
// length of the audio times the width of that band, not with audio length times transcript length.
#include <cstdint>
#include <optional>
#include <vector>

#include "align/alignment_graph.h"

namespace vocalip::align {

struct SearchOptions {
  float beam = 0;            // score units: states worse than the frame's best by more are dropped
  int max_active_nodes = 0;  // a cap on the band, so that one frame's work is bounded whatever the audio
  float pause_cost = 0;      // added when a path enters an optional pause between words
};

struct NodeSpan {
  int node;
  int first_frame;
  int end_frame;  // one past the last frame
};

struct SearchResult {
  std::vector<NodeSpan> path;
  // Over the frames that had a reference cost: the path's acoustic cost above the best senone's, summed
  // (0 means every such frame sat in the most likely state there is), and the number of such frames.
  double excess_cost = 0;
  int reference_frames = 0;
  int frames = 0;
};

class ViterbiSearch {
 public:
  ViterbiSearch(const AlignmentGraph& graph, const SearchOptions& options);

  // The senones whose costs the next step() reads.
  const std::vector<int>& wanted_senones();

  // Consumes one frame of senone costs (AcousticModel::score). reference: on frames where the caller knows
  // the cost of the best senone of all (not only of the wanted ones), that cost; the path's acoustic cost
  // above it is summed on those frames (SearchResult::excess_cost).
  void step(const std::int16_t* senone_costs, std::optional<float> reference = std::nullopt);

  // The best path that ends in a final node at the last frame; nullopt-like empty path if none survived
  // (the audio is too short for the transcript, or the beam lost every path that could finish).
  SearchResult best_path() const;

 private:
  static constexpr float kInactive = 3.0e38f;
  static constexpr std::uint8_t kStay = 0, kAdvance = 1, kStart = 255;

  struct FrameBand {
    int first_node;
    int last_node;
    size_t offset;  // into backpointers_
  };

  FrameBand next_band() const;
  void start_frame(const std::int16_t* senone_costs, std::optional<float> reference);
  void continue_frame(const std::int16_t* senone_costs, std::optional<float> reference);
  void prune();
  float entry_cost(int node, std::uint8_t& from) const;
  std::uint8_t backpointer(int frame, int node, int state) const;

  const AlignmentGraph& graph_;
  SearchOptions options_;
  std::vector<float> previous_, current_;                     // path cost per state (3 per node)
  std::vector<float> previous_excess_, current_excess_;      // summed acoustic cost above the references
  int first_active_ = 0, last_active_ = -1;                  // nodes alive after the last frame
  std::vector<FrameBand> bands_;
  std::vector<std::uint8_t> backpointers_;
  std::vector<int> wanted_;
  int reference_frames_ = 0;
};

}  // namespace vocalip::align
