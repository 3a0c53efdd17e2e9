#include "align/streaming_japanese_decoder.h"

#include <algorithm>
#include <cmath>

#include "align/acoustic_model.h"
#include "align/live_phone_posteriors.h"
#include "core/error.h"

namespace vocalip {

struct StreamingJapaneseDecoder::Impl {
  LivePhonePosteriors posteriors;
  const JapanesePhoneClasses& classes;
  JapanesePhoneSearch search;
  size_t reach;  // frames either side that a frame's features read
  size_t committed_frame = 0;
  double committed_until = 0;
  std::vector<StartedPhone> committed;
  bool finished = false;

  Impl(const AlignerOptions& options, const JapanesePhoneClasses& c, const JapaneseDecoderOptions& decoder,
       std::vector<float> prior)
      : posteriors(options, std::move(prior)), classes(c), search(c, decoder), reach(size_t(japanese_class_reach(c))) {}

  // Frame f's class scores from the posteriors so far: the window of rows its features read, the frames before the
  // stream's start or after the last scored one repeating the first or last, as japanese_class_features pads a
  // whole recording.
  std::vector<double> scores_of(size_t f) const {
    const size_t width = posteriors.classes().size();
    FramePosteriors window;
    window.classes = posteriors.classes();
    window.values.reserve((2 * reach + 1) * width);
    for (long q = long(f) - long(reach); q <= long(f + reach); ++q) {
      const float* row = posteriors.frame(size_t(std::clamp(q, long(posteriors.first_kept()), long(scored()) - 1)));
      window.values.insert(window.values.end(), row, row + width);
    }
    return japanese_class_scores(window, classes, reach, reach + 1);
  }
  size_t scored() const { return posteriors.frames(); }

  // Searches every frame whose features' posteriors have all come (all of them once the audio has ended).
  void search_ready() {
    while (search.frames() < scored() && (finished || search.frames() + reach < scored()))
      search.advance(scores_of(search.frames()).data());
    // Keep what frames still to be searched read (the stream's first frame stands in before it).
    posteriors.forget_before(search.frames() > reach ? search.frames() - reach : 0);
  }

  // Where frame f's span begins: halfway from the frame before (0 for frame 0).
  double boundary(size_t f) const {
    return f == 0 ? 0 : posteriors.first_frame_time() + (double(f) - 0.5) * align::kFrameSeconds;
  }

  // The best path from the committed frame on, to the last scored posterior frame: the frames whose features still
  // wait for posteriors searched provisionally on those so far (as if the audio ended there), in a copy of the search.
  std::vector<PhoneSegment> provisional() const {
    JapanesePhoneSearch ahead = search;
    while (ahead.frames() < scored()) ahead.advance(scores_of(ahead.frames()).data());
    return japanese_segments(ahead.best_path(committed_frame, finished), committed_frame, posteriors.first_frame_time(),
                             align::kFrameSeconds, classes);
  }
  double provisional_until() const { return boundary(scored()); }
};

const std::vector<float>& japanese_cepstral_mean_prior() {
  static const std::vector<float> prior = {46.06f, 6.46f,  3.71f,  5.25f,  0.44f,  4.61f, -2.48f,
                                           -2.09f, -0.37f, -4.64f, -0.77f, -0.76f, -0.74f};
  return prior;
}

StreamingJapaneseDecoder::StreamingJapaneseDecoder(const AlignerOptions& options, const JapanesePhoneClasses& classes,
                                                   const JapaneseDecoderOptions& decoder, std::vector<float> cepstral_mean_prior)
    : impl_(std::make_unique<Impl>(options, classes, decoder, std::move(cepstral_mean_prior))) {}
StreamingJapaneseDecoder::~StreamingJapaneseDecoder() = default;

void StreamingJapaneseDecoder::push(std::span<const std::int16_t> samples) {
  Impl& s = *impl_;
  if (s.finished) throw Error("internal: audio pushed into a stream after its end");
  s.posteriors.push(samples);
  s.search_ready();
}

void StreamingJapaneseDecoder::finish() {
  Impl& s = *impl_;
  if (s.finished) return;
  s.posteriors.finish();
  s.finished = true;
  s.search_ready();
  commit(scored_until());
}

double StreamingJapaneseDecoder::scored_until() const { return impl_->provisional_until(); }

void StreamingJapaneseDecoder::commit(double t) {
  Impl& s = *impl_;
  // The whole frames whose spans end by t (at most the frames searched with all their posteriors).
  const size_t frames = s.search.frames();
  size_t until = s.committed_frame;
  while (until < frames && s.boundary(until + 1) <= t + 1e-9) ++until;
  if (s.finished) until = frames;
  if (until <= s.committed_frame) return;
  for (const PhoneSegment& p : s.provisional()) {
    if (p.start >= s.boundary(until)) break;
    if (!s.committed.empty() && s.committed.back().phone == p.phone) continue;
    s.committed.push_back({p.phone, std::max(p.start, s.committed_until)});
  }
  s.committed_frame = until;
  s.committed_until = s.boundary(until);
  s.search.forget_before(until);
}

StreamPhones StreamingJapaneseDecoder::phones(double since) const {
  const Impl& s = *impl_;
  std::vector<StartedPhone> phones = started_since(s.committed, since);
  for (const PhoneSegment& p : s.provisional()) {
    if (!phones.empty() && phones.back().phone == p.phone) continue;
    phones.push_back({p.phone, std::max(p.start, s.committed_until)});
  }
  return stream_phones(phones, s.committed_until, std::max(scored_until(), s.committed_until));
}

}  // namespace vocalip
