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

// The aligners' settings, in senone score units (kScoreUnitNats each).
inline constexpr SearchOptions kAlignmentSearch{
    .beam = 2000,              // about e^-200: wide enough that the aligned path is never lost on real speech
    .max_active_nodes = 2000,  // bounds one frame's work (about 650 phones in flight) whatever the input
    .pause_cost = 0,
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

  // Frames stepped so far.
  int frames() const { return first_kept_frame_ + int(bands_.size()); }

  // For a fixed-lag decision on a live stream: the node of each frame from first_frame to the last one, on the
  // best path to any state of the last frame (not only final ones). Empty if every path has died.
  std::vector<int> best_partial_nodes(int first_frame) const;

  // How much costlier than the best path to the last frame the best one ending in `node` there is (score units;
  // 0 if it is the best, infinity if none survives): whether a live stream's alternative is still in the running.
  float cost_behind_best(int node) const;
  // A live stream's search will never trace back before `frame`: drops what it kept for the frames before it
  // (in batches, so the cost is constant per frame), keeping memory bounded however long the stream runs.
  // best_path() and best_partial_nodes() then reach back only to frames from there on.
  void forget_before(int frame);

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
  // The node of each frame from first_frame to the last, tracing back from (node, state) at the last frame;
  // false if the trace breaks (cannot happen with consistent backpointers).
  bool trace_back(int node, int state, int first_frame, std::vector<int>& node_of_frame) const;

  const AlignmentGraph& graph_;
  SearchOptions options_;
  std::vector<float> previous_, current_;                     // path cost per state (3 per node)
  std::vector<float> previous_excess_, current_excess_;      // summed acoustic cost above the references
  int first_active_ = 0, last_active_ = -1;                  // nodes alive after the last frame
  std::vector<FrameBand> bands_;              // of the frames from first_kept_frame_ on
  std::vector<std::uint8_t> backpointers_;   // from FrameBand::offset kept_offset_ on
  int first_kept_frame_ = 0;
  size_t kept_offset_ = 0;
  std::vector<int> wanted_;
  int reference_frames_ = 0;
};

}  // namespace vocalip::align
