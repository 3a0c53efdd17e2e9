#include "align/viterbi_search.h"

#include <algorithm>
#include <limits>

namespace vocalip::align {

ViterbiSearch::ViterbiSearch(const AlignmentGraph& graph, const SearchOptions& options)
    : graph_(graph),
      options_(options),
      previous_(graph.nodes.size() * 3, kInactive),
      current_(graph.nodes.size() * 3, kInactive),
      previous_excess_(graph.nodes.size() * 3, 0),
      current_excess_(graph.nodes.size() * 3, 0) {}

// The nodes the next frame may reach: the start nodes at first, then those alive and their successors.
ViterbiSearch::FrameBand ViterbiSearch::next_band() const {
  if (frames() == 0) {
    const auto [first, last] = std::minmax_element(graph_.start_nodes.begin(), graph_.start_nodes.end());
    return {*first, *last, 0};
  }
  const size_t offset = kept_offset_ + backpointers_.size();
  if (last_active_ < first_active_) return {0, -1, offset};  // every path has died
  int last = last_active_;
  for (int n = first_active_; n <= last_active_; ++n) last = std::max(last, graph_.furthest_successor[size_t(n)]);
  return {first_active_, last, offset};
}

const std::vector<int>& ViterbiSearch::wanted_senones() {
  const FrameBand band = next_band();
  wanted_.clear();
  for (int n = band.first_node; n <= band.last_node; ++n)
    for (int senone : graph_.nodes[size_t(n)].hmm.senones) wanted_.push_back(senone);
  return wanted_;
}

void ViterbiSearch::step(const std::int16_t* senone_costs, std::optional<float> reference) {
  if (reference) ++reference_frames_;
  if (frames() == 0)
    start_frame(senone_costs, reference);
  else
    continue_frame(senone_costs, reference);
}

void ViterbiSearch::start_frame(const std::int16_t* senone_costs, std::optional<float> reference) {
  const FrameBand band = next_band();
  bands_.push_back(band);
  backpointers_.assign(size_t(band.last_node - band.first_node + 1) * 3, kStart);
  for (int node : graph_.start_nodes) {
    const float emission = senone_costs[graph_.nodes[size_t(node)].hmm.senones[0]];
    current_[size_t(node) * 3] = emission;
    current_excess_[size_t(node) * 3] = reference ? emission - *reference : 0;
  }
  prune();
  std::swap(previous_, current_);
  std::swap(previous_excess_, current_excess_);
}

// The cheapest way into node's first state from the last state of a predecessor, or kInactive.
float ViterbiSearch::entry_cost(int node, std::uint8_t& from) const {
  const GraphNode& target = graph_.nodes[size_t(node)];
  float best = kInactive;
  for (size_t i = 0; i < target.predecessors.size(); ++i) {
    const int p = target.predecessors[i];
    const float cost = previous_[size_t(p) * 3 + 2];
    if (cost >= kInactive) continue;
    const float total = cost + graph_.nodes[size_t(p)].hmm.advance_cost[2];
    if (total < best) best = total, from = std::uint8_t(i + 1);
  }
  if (best < kInactive && target.between_words) best += options_.pause_cost;
  return best;
}

void ViterbiSearch::continue_frame(const std::int16_t* senone_costs, std::optional<float> reference) {
  const FrameBand previous_band = bands_.back();
  const FrameBand band = next_band();
  if (band.last_node < band.first_node) {  // every path has died: nothing left to extend
    bands_.push_back(band);
    return;
  }
  backpointers_.resize(band.offset - kept_offset_ + size_t(band.last_node - band.first_node + 1) * 3);

  for (int n = band.first_node; n <= band.last_node; ++n) {
    const GraphNode& node = graph_.nodes[size_t(n)];
    const size_t s = size_t(n) * 3;
    std::uint8_t* back = &backpointers_[band.offset - kept_offset_ + size_t(n - band.first_node) * 3];
    // State 0: stay, or enter from a predecessor.
    std::uint8_t from = kStay;
    float cost = previous_[s] < kInactive ? previous_[s] + node.hmm.stay_cost[0] : kInactive;
    float excess = previous_excess_[s];
    std::uint8_t entered_from = kStay;
    const float entry = entry_cost(n, entered_from);
    if (entry < cost) {
      cost = entry, from = entered_from;
      excess = previous_excess_[size_t(node.predecessors[size_t(entered_from - 1)]) * 3 + 2];
    }
    back[0] = from;
    // States 1 and 2: stay, or advance from the state before.
    std::array<float, 3> costs{cost, 0, 0};
    std::array<float, 3> excesses{excess, 0, 0};
    for (size_t k = 1; k < 3; ++k) {
      const float stay = previous_[s + k] < kInactive ? previous_[s + k] + node.hmm.stay_cost[k] : kInactive;
      const float advance =
          previous_[s + k - 1] < kInactive ? previous_[s + k - 1] + node.hmm.advance_cost[k - 1] : kInactive;
      const bool advanced = advance < stay;
      back[k] = advanced ? kAdvance : kStay;
      costs[k] = advanced ? advance : stay;
      excesses[k] = previous_excess_[s + k - (advanced ? 1 : 0)];
    }
    for (size_t k = 0; k < 3; ++k) {
      if (costs[k] >= kInactive) {
        current_[s + k] = kInactive;
        continue;
      }
      const float emission = senone_costs[node.hmm.senones[k]];
      current_[s + k] = costs[k] + emission;
      current_excess_[s + k] = excesses[k] + (reference ? emission - *reference : 0);
    }
  }
  bands_.push_back(band);
  prune();
  for (int n = previous_band.first_node; n <= previous_band.last_node; ++n)
    std::fill_n(previous_.begin() + n * 3, 3, kInactive);
  std::swap(previous_, current_);
  std::swap(previous_excess_, current_excess_);
}

// Drops states outside the beam (and, if the band grew too wide, the worst nodes beyond the cap), and
// records which nodes are left.
void ViterbiSearch::prune() {
  const FrameBand& band = bands_.back();
  const auto begin = current_.begin() + band.first_node * 3, end = current_.begin() + (band.last_node + 1) * 3;
  float threshold = *std::min_element(begin, end) + options_.beam;
  const int width = band.last_node - band.first_node + 1;
  if (options_.max_active_nodes > 0 && width > options_.max_active_nodes) {
    std::vector<float> node_best(static_cast<size_t>(width));
    for (int i = 0; i < width; ++i) node_best[size_t(i)] = *std::min_element(begin + i * 3, begin + i * 3 + 3);
    std::nth_element(node_best.begin(), node_best.begin() + options_.max_active_nodes - 1, node_best.end());
    threshold = std::min(threshold, node_best[size_t(options_.max_active_nodes - 1)]);
  }
  first_active_ = 0, last_active_ = -1;
  for (int n = band.first_node; n <= band.last_node; ++n) {
    bool alive = false;
    for (size_t k = 0; k < 3; ++k) {
      float& cost = current_[size_t(n) * 3 + k];
      if (cost > threshold) cost = kInactive;
      alive = alive || cost < kInactive;
    }
    if (!alive) continue;
    if (last_active_ < first_active_) first_active_ = n;
    last_active_ = n;
  }
}

std::uint8_t ViterbiSearch::backpointer(int frame, int node, int state) const {
  const FrameBand& band = bands_[size_t(frame - first_kept_frame_)];
  return backpointers_[band.offset - kept_offset_ + size_t(node - band.first_node) * 3 + size_t(state)];
}

bool ViterbiSearch::trace_back(int node, int state, int first_frame, std::vector<int>& node_of_frame) const {
  const int last = frames() - 1;
  node_of_frame.assign(size_t(last - first_frame + 1), 0);
  for (int frame = last; frame >= first_frame; --frame) {
    node_of_frame[size_t(frame - first_frame)] = node;
    const std::uint8_t back = backpointer(frame, node, state);
    if (state > 0) {
      if (back == kAdvance) --state;
    } else if (back == kStart) {
      if (frame != 0) return false;  // cannot happen: starts are only recorded in the first frame
    } else if (back != kStay) {
      node = graph_.nodes[size_t(node)].predecessors[size_t(back - 1)];
      state = 2;
    }
  }
  return true;
}

SearchResult ViterbiSearch::best_path() const {
  SearchResult result;
  if (frames() == 0) return result;
  int best_node = -1;
  float best_cost = kInactive;
  for (int node : graph_.final_nodes) {
    const float cost = previous_[size_t(node) * 3 + 2];
    if (cost >= kInactive) continue;
    const float total = cost + graph_.nodes[size_t(node)].hmm.advance_cost[2];
    if (total < best_cost) best_cost = total, best_node = node;
  }
  if (best_node < 0) return result;

  std::vector<int> node_of_frame;
  if (!trace_back(best_node, 2, first_kept_frame_, node_of_frame)) return result;
  for (size_t i = 0; i < node_of_frame.size(); ++i) {
    const int frame = first_kept_frame_ + int(i);
    if (result.path.empty() || result.path.back().node != node_of_frame[i])
      result.path.push_back({node_of_frame[i], frame, frame + 1});
    else
      result.path.back().end_frame = frame + 1;
  }
  result.excess_cost = previous_excess_[size_t(best_node) * 3 + 2];
  result.reference_frames = reference_frames_;
  result.frames = frames();
  return result;
}

std::vector<int> ViterbiSearch::best_partial_nodes(int first_frame) const {
  std::vector<int> node_of_frame;
  if (frames() == 0 || last_active_ < first_active_ || first_frame >= frames()) return node_of_frame;
  int best_node = -1, best_state = 0;
  float best_cost = kInactive;
  for (int n = first_active_; n <= last_active_; ++n)
    for (int k = 0; k < 3; ++k)
      if (previous_[size_t(n) * 3 + size_t(k)] < best_cost) best_cost = previous_[size_t(n) * 3 + size_t(k)], best_node = n, best_state = k;
  if (best_node < 0 || !trace_back(best_node, best_state, std::max(first_frame, first_kept_frame_), node_of_frame))
    node_of_frame.clear();
  return node_of_frame;
}

float ViterbiSearch::cost_behind_best(int node) const {
  if (frames() == 0 || node < first_active_ || node > last_active_) return std::numeric_limits<float>::infinity();
  const auto state_cost = [&](int n) { return *std::min_element(previous_.begin() + n * 3, previous_.begin() + n * 3 + 3); };
  float best = kInactive;
  for (int n = first_active_; n <= last_active_; ++n) best = std::min(best, state_cost(n));
  const float cost = state_cost(node);
  return cost < kInactive ? cost - best : std::numeric_limits<float>::infinity();
}

void ViterbiSearch::forget_before(int frame) {
  constexpr int kForgetInBatchesOf = 1000;  // frames
  const int drop = std::min(frame, frames() - 1) - first_kept_frame_;
  if (drop < kForgetInBatchesOf) return;
  const size_t new_offset = bands_[size_t(drop)].offset;
  backpointers_.erase(backpointers_.begin(), backpointers_.begin() + long(new_offset - kept_offset_));
  bands_.erase(bands_.begin(), bands_.begin() + drop);
  kept_offset_ = new_offset;
  first_kept_frame_ += drop;
}

}  // namespace vocalip::align
