#pragma once
// Forced alignment of a live stream: audio arriving in pieces + its known transcript -> the phones so far.
//
// How: PocketSphinx scores each 10 ms frame as soon as its audio is in (AcousticModel::feed_live: running
// cepstral mean, as its live decoder), and the same graph as Aligner's (context-dependent phones, optional
// pauses) is searched frame-synchronously by the same beam Viterbi. The best partial path at the newest frame
// gives the phones up to now; commit() fixes the frames up to a time by that path (a fixed-lag decision: the
// caller commits what lies far enough behind the newest frame), and they never change again. Where a later
// best path disagrees with what is committed, it is read as still being in the last committed phone, so the
// committed timeline only ever grows and stays in transcript order. Leaving a pause is committed only once
// staying in it has become unlikely (a path that puts a word into the silence before it is taken back first).
//
// Cost per frame is the search's band (bounded as Aligner's); a commit traces back only over the frames not
// yet committed, and the search forgets the committed frames, so memory does not grow with the stream's
// length beyond the committed phones themselves.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "align/aligner.h"
#include "align/stream_phones.h"
#include "core/timeline.h"
#include "text/transcript.h"

namespace vocalip {

class StreamingAligner : public StreamPhoneSource {
 public:
  // Loads the acoustic model (~0.1 s). Throws Error as Aligner does for a transcript without phones.
  explicit StreamingAligner(const Transcript& transcript, const AlignerOptions& options = {});
  ~StreamingAligner() override;
  StreamingAligner(StreamingAligner&&) noexcept;
  StreamingAligner& operator=(StreamingAligner&&) noexcept;

  // The next samples (16 kHz mono); scores and searches every frame they complete.
  void push(std::span<const std::int16_t> samples) override;
  // The audio has ended: scores the last frames and commits everything, by the best complete path where
  // one survives (the transcript said to its end), else by the best partial one.
  void finish() override;

  // Seconds: where the audio that the scored frames cover ends (frame boundaries are halfway between
  // analysis-window centres, as Aligner's).
  double scored_until() const override;
  // Fixes the phones up to time t (clamped to scored_until()), or only up to where the best path leaves a pause
  // while staying in it is still likely (then the next commits go on from there).
  void commit(double t) override;
  // The phones from the committed one containing time `since` on, as described at StreamPhones.
  StreamPhones phones(double since) const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vocalip
