#include "align/streaming_aligner.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "align/acoustic_model.h"
#include "align/alignment_graph.h"
#include "align/viterbi_search.h"
#include "core/error.h"

namespace vocalip {
namespace {

using align::kFrameSeconds;

// Leaving a pause is committed (StreamingAligner::commit) once staying in it costs this much more than the best
// path (score units: 100 nats), or this many frames (10 ms) after the best path left it. While a GRID speaker is
// still silent, staying in the leading pause is 40-190 units behind a path that put the first word into it; once
// the voice begins, it soon falls 700 or more behind. On the 64 utterances of the speakers other than s1 that begin
// with a bilabial 0.4 s or more in, the stream's first vowel started up to 0.53 s early on 19 without this hold,
// on 7 with 300 units, on 1 (0.17 s) with 600, and within 0.02 s on all with 1000 and with 2000.
constexpr float kPauseStillLikelyCost = 1000;
constexpr int kLongestPauseExitHold = 100;

// A place in the transcript: the g-th phone (over all words) is 2g + 1, the pause before it 2g, the pause
// after the last phone 2 * phones. Paths through the graph only ever move forward in this order.
struct Place {
  int word = -1;  // -1: a pause
  int phone = -1;
};

}  // namespace

struct StreamingAligner::Impl {
  Transcript transcript;
  align::AcousticModel model;
  align::AlignmentGraph graph;
  align::ViterbiSearch search;
  std::vector<int> position_of_node;
  std::vector<int> pause_node_of_position;  // -1 at phones
  std::vector<Place> place_of_position;
  struct Entry {
    int position;
    double start;
  };
  std::vector<Entry> committed;  // in order; each runs to the next one's start, the last to committed_until
  int committed_frames = 0;
  bool finished = false;

  Impl(const Transcript& t, const AlignerOptions& options)
      : transcript(t),
        model(acoustic_model_directory(options)),
        graph(align::build_alignment_graph(transcript, model)),
        search(graph, align::kAlignmentSearch) {
    std::vector<int> first_phone_of_word;
    int phones = 0;
    for (const Word& word : transcript.words) {
      first_phone_of_word.push_back(phones);
      phones += int(word.phones.size());
    }
    first_phone_of_word.push_back(phones);
    place_of_position.resize(size_t(2 * phones + 1));
    for (size_t w = 0; w < transcript.words.size(); ++w)
      for (size_t p = 0; p < transcript.words[w].phones.size(); ++p)
        place_of_position[size_t(2 * (first_phone_of_word[w] + int(p)) + 1)] = {int(w), int(p)};
    for (const align::GraphNode& node : graph.nodes) {
      if (node.word >= 0) {
        position_of_node.push_back(2 * (first_phone_of_word[size_t(node.word)] + node.phone) + 1);
      } else {  // a pause: after the word of its predecessors (the leading pause has none)
        const int after = node.predecessors.empty() ? -1 : graph.nodes[size_t(node.predecessors.front())].word;
        position_of_node.push_back(2 * first_phone_of_word[size_t(after + 1)]);
      }
    }
    pause_node_of_position.assign(place_of_position.size(), -1);
    for (size_t n = 0; n < graph.nodes.size(); ++n)
      if (graph.nodes[n].word < 0) pause_node_of_position[size_t(position_of_node[n])] = int(n);
    model.start_live();
  }

  // The time the phone change before frame i happens: halfway between the centres of frames i-1 and i.
  double frame_time(int i) const {
    return i == 0 ? 0.0 : double(i) * kFrameSeconds + model.window_centre_offset() - kFrameSeconds / 2;
  }

  int last_position() const { return committed.empty() ? -1 : committed.back().position; }

  // The places a path enters, frame by frame, never going back behind `floor` (the last committed place).
  // A path that already sits beyond the next phone at its first frame had that phone before the committed
  // frames (a later path disagreeing with the committed one): the skipped phones are put in at the shortest
  // a phone lasts (3 frames) rather than lost, so that every phone of the transcript, a p/b/m closure too, is
  // in the timeline, and later starts are pushed back as far. Optional pauses may be skipped.
  template <typename OnChange>
  void walk(const std::vector<int>& nodes, int first_frame, int floor, OnChange on_change) const {
    constexpr double kShortestPhone = 3 * kFrameSeconds;
    double free_from = committed.empty() ? 0.0 : committed.back().start + kFrameSeconds;  // starts keep their order
    for (size_t i = 0; i < nodes.size(); ++i) {
      const int position = position_of_node[size_t(nodes[i])];
      if (position <= floor) continue;
      double start = std::max(frame_time(first_frame + int(i)), free_from);
      for (int skipped = floor + 1; skipped < position; ++skipped)
        if (place_of_position[size_t(skipped)].word >= 0) on_change(skipped, start), start += kShortestPhone;
      on_change(position, start);
      floor = position;
      free_from = start + kFrameSeconds;
    }
  }

  void commit_frames(int frames, const std::vector<int>& nodes) {
    std::vector<int> part(nodes.begin(), nodes.begin() + std::min<long>(long(nodes.size()), frames - committed_frames));
    walk(part, committed_frames, last_position(), [&](int position, double start) { committed.push_back({position, start}); });
    // No surviving path (only on audio the transcript cannot explain at all): the frames stay in the last
    // phone, or a pause if nothing was committed yet.
    if (committed.empty() && frames > 0) committed.push_back({0, 0.0});
    committed_frames = frames;
    search.forget_before(committed_frames);
  }

  // Where a commit up to `frames` by the path `nodes` stops: where the path leaves the pause the stream is in, while
  // staying in that pause is still nearly as likely. A path that leaves a pause early (a breath; the first frames of a
  // stream, scored before the running cepstral mean settles, where a path that puts the first word there beats the
  // leading pause) is taken back by the frames after it as long as nothing fixed it: committed, the word would stay
  // where it was put, its first phone stretched over the pause, its vowel opening the mouth before the voice does.
  int pause_held_until(int frames, const std::vector<int>& nodes) const {
    const int last = last_position();
    if (last >= 0 && place_of_position[size_t(last)].word >= 0) return frames;
    const int pause = std::max(last, 0);
    for (int f = committed_frames; f < frames && f - committed_frames < int(nodes.size()); ++f) {
      if (position_of_node[size_t(nodes[size_t(f - committed_frames)])] <= pause) continue;
      const bool still_likely = search.cost_behind_best(pause_node_of_position[size_t(pause)]) < kPauseStillLikelyCost;
      return still_likely && search.frames() - f < kLongestPauseExitHold ? f : frames;
    }
    return frames;
  }

  PhoneSegment segment_of(int position, double start, double end) const {
    const Place& place = place_of_position[size_t(position)];
    if (place.word < 0) return {start, end, kPause, ""};
    const Word& word = transcript.words[size_t(place.word)];
    return {start, end, word.phones[size_t(place.phone)], word.text};
  }

  void feed(std::span<const std::int16_t> samples, bool end) {
    auto wanted = [&]() -> const std::vector<int>& { return search.wanted_senones(); };
    auto on_frame = [&](const std::int16_t* costs) { search.step(costs); };
    if (end)
      model.end_live(wanted, on_frame);
    else
      model.feed_live(samples, wanted, on_frame);
  }
};

StreamingAligner::StreamingAligner(const Transcript& transcript, const AlignerOptions& options)
    : impl_(std::make_unique<Impl>(transcript, options)) {}
StreamingAligner::~StreamingAligner() = default;
StreamingAligner::StreamingAligner(StreamingAligner&&) noexcept = default;
StreamingAligner& StreamingAligner::operator=(StreamingAligner&&) noexcept = default;

void StreamingAligner::push(std::span<const std::int16_t> samples) {
  if (impl_->finished) throw Error("internal: audio pushed into a stream after its end");
  impl_->feed(samples, false);
}

void StreamingAligner::finish() {
  Impl& s = *impl_;
  if (s.finished) return;
  s.feed({}, true);
  s.finished = true;
  const int frames = s.search.frames();
  if (frames == s.committed_frames) return;
  std::vector<int> nodes;
  const align::SearchResult best = s.search.best_path();
  for (const align::NodeSpan& span : best.path)
    for (int f = std::max(span.first_frame, s.committed_frames); f < span.end_frame; ++f) nodes.push_back(span.node);
  if (nodes.empty()) nodes = s.search.best_partial_nodes(s.committed_frames);
  s.commit_frames(frames, nodes);
}

double StreamingAligner::scored_until() const { return impl_->frame_time(impl_->search.frames()); }

void StreamingAligner::commit(double t) {
  Impl& s = *impl_;
  // Frames whose span starts before t.
  int frames = s.committed_frames;
  while (frames < s.search.frames() && s.frame_time(frames) < t) ++frames;
  if (frames == s.committed_frames) return;
  const std::vector<int> nodes = s.search.best_partial_nodes(s.committed_frames);
  frames = s.pause_held_until(frames, nodes);
  if (frames == s.committed_frames) return;
  s.commit_frames(frames, nodes);
}

StreamPhones StreamingAligner::phones(double since) const {
  const Impl& s = *impl_;
  StreamPhones out;
  out.committed_until = s.frame_time(s.committed_frames);
  out.scored_until = scored_until();
  // The committed entry containing `since`, and everything after it.
  auto first = std::upper_bound(s.committed.begin(), s.committed.end(), since,
                                [](double t, const Impl::Entry& e) { return t < e.start; });
  if (first != s.committed.begin()) --first;
  std::vector<Impl::Entry> entries(first, s.committed.end());
  const int committed_last = s.last_position();
  int last = committed_last;
  if (!s.finished)
    s.walk(s.search.best_partial_nodes(s.committed_frames), s.committed_frames, committed_last, [&](int position, double start) {
      entries.push_back({position, start});
      last = position;
    });
  for (size_t i = 0; i < entries.size(); ++i) {
    const double end = i + 1 < entries.size() ? entries[i + 1].start : out.scored_until;
    if (end > entries[i].start) out.segments.push_back(s.segment_of(entries[i].position, entries[i].start, end));
  }
  // Phones still to come (pauses are optional: not predicted).
  for (int position = std::max(last + 1, 0); position < int(s.place_of_position.size()); ++position)
    if (s.place_of_position[size_t(position)].word >= 0) out.upcoming.push_back(s.segment_of(position, 0, 0));
  return out;
}

}  // namespace vocalip
