#pragma once
// Japanese phones of a live stream without a transcript (`vocalip stream --lang ja`): the English phone posteriors
// of the live front end (live_phone_posteriors.h: a running cepstral mean), scored as Japanese
// phone classes and searched frame by frame by the offline decoder's search (japanese_phone_decoder.h). A frame is
// searched once the posteriors its features read have come (japanese_class_reach: 120 ms later); the phones after it,
// up to the last posterior frame, are searched provisionally in a copy of the search, on the posteriors so far (as
// if the audio ended there). commit() fixes the best path up to a time, at most to the frames searched in full
// (fixed-lag decision, as StreamingRecogniser's). Memory stays bounded: the search forgets what is committed, and
// only the posteriors that frames still to be searched read are kept.
#include <memory>

#include "align/aligner.h"
#include "align/japanese_phone_decoder.h"
#include "align/stream_phones.h"

namespace vocalip {

class StreamingJapaneseDecoder : public StreamPhoneSource {
 public:
  // Loads the acoustic model; the classes must outlive the decoder. Throws Error if the model is missing.
  explicit StreamingJapaneseDecoder(const AlignerOptions& options = {},
                                    const JapanesePhoneClasses& classes = default_japanese_phone_classes(),
                                    const JapaneseDecoderOptions& decoder = {});
  ~StreamingJapaneseDecoder() override;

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
