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
#include <vector>

#include "align/aligner.h"
#include "align/japanese_phone_decoder.h"
#include "align/stream_phones.h"

namespace vocalip {

// Where a Japanese stream's running cepstral mean starts: the mean of the 18 utterances' cepstral means of ja-speech
// (the development set), instead of the English model's -cmninit (its c0 41.0, Japanese speech 46.1). On ja-speech,
// each folder's stream with the mean of the other folders' utterances (bench/japanese_voice_only --classes-by-folder),
// with the open seam (StreamOptions::japanese_live_open_seam_seconds): vowel / r / shut at m/b/p 55.5 % / 0.582 /
// 62.7 % -> 56.2 % / 0.587 / 64.2 %; alone 55.1 % / 0.578 / 62.7 % -> 55.5 % / 0.582 / 64.2 %. The utterance's own
// mean (an oracle) reaches 56.8 % / 0.588: the rest of the gap to offline is the running mean itself.
const std::vector<float>& japanese_cepstral_mean_prior();

class StreamingJapaneseDecoder : public StreamPhoneSource {
 public:
  // Loads the acoustic model; the classes must outlive the decoder. Throws Error if the model is missing or the
  // prior has the wrong length (LivePhonePosteriors' cepstral_mean_prior).
  explicit StreamingJapaneseDecoder(const AlignerOptions& options = {},
                                    const JapanesePhoneClasses& classes = default_japanese_phone_classes(),
                                    const JapaneseDecoderOptions& decoder = {},
                                    std::vector<float> cepstral_mean_prior = japanese_cepstral_mean_prior());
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
