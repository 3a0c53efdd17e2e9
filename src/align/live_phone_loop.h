#pragma once
// Phones of a live stream without a transcript, from its live phone posteriors (live_phone_posteriors.h): the loop of
// phone_loop.h (Viterbi over the context-independent phones, each at least kPhoneLoopMinimumFrames long, a cost for
// every phone entered) run frame by frame as the posteriors come. The best partial path to the newest frame is the
// timeline so far; commit() fixes it up to a time (a fixed-lag decision, as StreamingAligner's): from then on only
// the paths through the committed state at that time go on, so the committed phones and those after them are one path
// of the loop, every phone at least its least length. English phones (ARPAbet; silence and the
// noise models are pauses). The posteriors stay readable (posteriors()) for the lips regressed from them.
//
// Cost per 10 ms frame: the loop's phones x states; per commit or read, a trace back over the frames not yet committed
// (a commit: from every state). Memory: the
// committed phones, the uncommitted frames' back pointers and keep_seconds of posteriors behind the committed time.
#include <memory>

#include "align/aligner.h"
#include "align/live_phone_posteriors.h"
#include "align/phone_loop.h"
#include "align/stream_phones.h"

namespace vocalip {

class LivePhoneLoop : public StreamPhoneSource {
 public:
  // Loads the acoustic model; throws Error.
  explicit LivePhoneLoop(const AlignerOptions& options = {}, double keep_seconds = 2, double entry_cost = kPhoneLoopEntryCost);
  ~LivePhoneLoop() override;

  void push(std::span<const std::int16_t> samples) override;
  void finish() override;
  double scored_until() const override;
  void commit(double t) override;
  StreamPhones phones(double since) const override;

  // Every frame scored so far, those more than keep_seconds before the committed time forgotten.
  const LivePhonePosteriors& posteriors() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vocalip
