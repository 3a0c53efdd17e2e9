#pragma once
// English phones of a live stream without a transcript: PocketSphinx's phone recognition (its allphone search over
// context-independent phones with pocketsphinx-en-us's phone language model), fed frame by frame as the audio
// arrives. The best partial hypothesis's phone segmentation is the timeline so far; commit() fixes it up to a time
// (fixed-lag decision, as StreamingAligner's). ARPAbet phones; noise and silence become pauses.
//
// Cost: the search is PocketSphinx's per 10 ms frame; reading the partial hypothesis traces back over the
// current recognition utterance, which is restarted at a pause once it is longer than 10 s (at the latest at
// 30 s), so both stay bounded however long the stream runs. The cepstral mean is updated every frame, as
// AcousticModel::feed_live does.
#include <memory>

#include "align/aligner.h"
#include "align/stream_phones.h"

namespace vocalip {

class StreamingRecogniser : public StreamPhoneSource {
 public:
  // Loads the acoustic model and the phone language model. Throws Error if either is missing.
  explicit StreamingRecogniser(const AlignerOptions& options = {});
  ~StreamingRecogniser() override;

  void push(std::span<const std::int16_t> samples) override;
  void finish() override;
  double scored_until() const override;
  void commit(double t) override;
  StreamPhones phones(double since) const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vocalip
