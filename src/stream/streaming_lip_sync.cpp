#include "stream/streaming_lip_sync.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "align/live_phone_loop.h"
#include "align/live_phone_posteriors.h"
#include "align/streaming_aligner.h"
#include "align/streaming_japanese_decoder.h"
#include "audio/audio.h"
#include "core/error.h"
#include "phones/phone_set.h"
#include "stream/kept_closures.h"

namespace vocalip {
namespace {

// The acoustic front end is fed in blocks of one frame shift, aligned to the start of the stream, whatever
// pieces the audio comes in; each frame out is decided after a whole number of blocks.
constexpr size_t kBlock = kAlignSampleRate / 100;

// The provisional end of the timeline: the phone being spoken is given at least its nominal length, and (unless
// it is a pause, which may last) the transcript's next phones follow at theirs, up to this far past the newest
// scored audio (a unit reaches
// about that far: enough for the frames decided now to see what comes next).
constexpr double kPredictSeconds = 0.3;
constexpr double kNominalVowelSeconds = 0.12;  // about the mean vowel of read English (GRID, ARCTIC)
constexpr double kNominalConsonantSeconds = 0.07;

double nominal_seconds(Language language, const std::string& phone) {
  if (phone == kPause) return kPredictSeconds;
  return phone_set(language).at(phone).kind == PhoneKind::Vowel ? kNominalVowelSeconds : kNominalConsonantSeconds;
}

// Japanese without a transcript: the fast seam holds for the frames out within this of a bilabial of the window.
constexpr double kBilabialSeamReachSeconds = 0.1;

bool near_bilabial(const Timeline& timeline, double from, double to) {
  for (size_t i = 0; i < timeline.segments.size(); ++i) {
    const PhoneSegment& s = timeline.segments[i];
    if (s.end > from - kBilabialSeamReachSeconds && s.start < to + kBilabialSeamReachSeconds &&
        lip_group(timeline, i) == "bilabial")
      return true;
  }
  return false;
}

bool has_vowel(const Timeline& timeline) {
  const PhoneSet& phones = phone_set(timeline.language);
  return std::any_of(timeline.segments.begin(), timeline.segments.end(),
                     [&](const PhoneSegment& s) { return s.phone != kPause && phones.at(s.phone).kind == PhoneKind::Vowel; });
}

void check(const StreamOptions& options) {
  auto fail = [](const std::string& what) { throw Error(what); };
  if (!(options.lookahead >= 0 && options.lookahead <= kMaxLookahead)) {
    std::ostringstream m;
    m << "look-ahead " << options.lookahead << " s is out of range; give 0 to " << kMaxLookahead << " s";
    fail(m.str());
  }
  if (!(options.history > 0 && options.history <= 60)) fail("stream history must be more than 0 and at most 60 s");
  if (!(options.live_recognition_history > 0 && options.live_recognition_history <= 60))
    fail("stream history without a transcript must be more than 0 and at most 60 s");
  for (double seam : {options.seam_seconds, options.live_seam_seconds, options.japanese_live_seam_seconds,
                      options.japanese_live_open_seam_seconds})
    if (!(seam > 0 && seam <= 10)) fail("stream seam time must be more than 0 and at most 10 s");
  if (!(options.live_closure_threshold >= 0 && options.live_closure_threshold <= 1))
    fail("the live closure threshold must be within [0, 1]");
  if (!(options.synthesis.fps >= kMinFps && options.synthesis.fps <= kMaxFps)) {
    std::ostringstream m;
    m << "frame rate " << options.synthesis.fps << " is out of range; give an fps from " << kMinFps << " to " << kMaxFps;
    fail(m.str());
  }
}

}  // namespace

struct StreamingLipSync::Impl {
  const UnitModel& model;
  Language language;
  StreamOptions options;
  std::unique_ptr<StreamPhoneSource> phone_source;
  std::vector<std::string> targets;
  std::vector<std::int16_t> block;  // the samples of the block not yet complete
  size_t blocks = 0;                // complete blocks fed to the aligner
  size_t next_frame = 0;            // the first frame not out yet
  std::vector<double> last_weights;
  LipSample last_lip;
  bool finished = false;
  bool recognised = false;  // no transcript: phones recognised
  // English: the live posteriors the lips are regressed from (without a transcript the phone loop's; with one scored
  // alongside the streaming aligner: own_posteriors), and the regression.
  const LivePhonePosteriors* posteriors = nullptr;
  std::unique_ptr<LivePhonePosteriors> own_posteriors;
  const LipRegression* regression = nullptr;
  std::vector<double> kept_closures;  // no transcript, English: the closures kept (stream/kept_closures.h), s

  Impl(const UnitModel& m, const Transcript* transcript, const StreamOptions& o)
      : model(m), language(transcript ? transcript->language : o.recognised_language), options(o) {
    check(options);
    recognised = !transcript;
    const LipRegression* live_regression = options.live_regression ? options.live_regression : &default_live_lip_regression();
    if (transcript) {
      phone_source = std::make_unique<StreamingAligner>(*transcript, options.aligner);
      // English: the live regression's lips mixed into the units' as `animate` mixes the offline one's (synthesize.h).
      if (language == Language::English && options.synthesis.transcript_regression_weight > 0 &&
          !live_regression->classes.empty()) {
        regression = live_regression;
        own_posteriors = std::make_unique<LivePhonePosteriors>(options.aligner);
        posteriors = own_posteriors.get();
      }
    } else if (language == Language::Japanese) {
      phone_source = std::make_unique<StreamingJapaneseDecoder>(  // as `animate --lang ja`
          options.aligner, options.japanese_classes ? *options.japanese_classes : default_japanese_phone_classes(),
          JapaneseDecoderOptions{},
          options.japanese_cepstral_prior ? *options.japanese_cepstral_prior : japanese_cepstral_mean_prior());
    } else {
      regression = live_regression;
      if (regression->classes.empty()) throw Error("this build has no live lip regression for lips from the voice alone");
      // The posteriors a window reads reach back its history and the regression's taps (a second is ample).
      auto loop = std::make_unique<LivePhoneLoop>(options.aligner, options.live_recognition_history + 1);
      posteriors = &loop->posteriors();
      phone_source = std::move(loop);
    }
    for (const BlendTarget& t : vowel_blend_targets(model)) targets.push_back(t.name);
    for (const BlendTarget& t : options.synthesis.extra_targets) targets.push_back(t.name);
    block.reserve(kBlock);
  }

  size_t received() const { return blocks * kBlock + block.size(); }
  double frame_time(size_t k) const { return double(k) / options.synthesis.fps; }
  // The sample count at which frame k is final.
  size_t decision_sample(size_t k) const {
    return size_t(std::ceil((frame_time(k) + options.lookahead) * kAlignSampleRate - 1e-6));
  }

  // The window's timeline, from a frame boundary at or before `since` (frame first_frame there), or empty.
  Timeline window(double since, double end_of_audio, size_t& first_frame) const {
    StreamPhones phones = phone_source->phones(since);
    Timeline timeline;
    timeline.language = language;
    timeline.recognised = recognised;
    auto& segments = phones.segments;
    if (segments.empty()) return timeline;
    if (finished) {
      segments.back().end = std::max(end_of_audio, segments.back().start + 1e-3);
    } else {
      PhoneSegment& open = segments.back();
      const bool in_speech = open.phone != kPause;  // a pause may last: what follows it is not predicted
      open.end = std::max(open.end, open.start + nominal_seconds(language, open.phone));
      const double horizon = phones.scored_until + kPredictSeconds;
      for (const PhoneSegment& next : phones.upcoming) {
        if (!in_speech || segments.back().end >= horizon) break;
        const double start = segments.back().end;
        segments.push_back({start, start + nominal_seconds(language, next.phone), next.phone, next.word});
      }
      if (segments.back().end < horizon) {
        if (segments.back().phone == kPause)
          segments.back().end = horizon;
        else
          segments.push_back({segments.back().end, horizon, kPause, ""});
      }
    }
    // Regressed lips need no phones before the window's history: a long pause before it is cut there.
    if (recognised && posteriors) {
      while (segments.size() > 1 && segments.front().end <= since + 1e-6) segments.erase(segments.begin());
      segments.front().start = std::max(segments.front().start, std::min(since, segments.front().end - 1e-3));
    }
    first_frame = size_t(std::floor(segments.front().start * options.synthesis.fps + 1e-9));
    const double shift = frame_time(first_frame);
    for (PhoneSegment& s : segments) s.start -= shift, s.end -= shift;
    segments.front().start = 0;
    timeline.segments = std::move(segments);
    return timeline;
  }

  // Frames [from, to) decided now.
  void emit(size_t from, size_t to, double end_of_audio, std::vector<StreamFrame>& out) {
    if (from >= to) return;
    const double fps = options.synthesis.fps;
    size_t first_frame = 0;
    const double history = recognised ? options.live_recognition_history : options.history;
    const double since = std::max(0.0, frame_time(from) - history);
    Timeline timeline = window(since, end_of_audio, first_frame);
    const double shift = frame_time(first_frame);
    // Lips from the voice alone: the closures kept are bilabials of the window (the regression adds none near them).
    const bool keeps_closures = recognised && posteriors;
    if (keeps_closures) {
      std::erase_if(kept_closures, [&](double c) { return c + kRegressedClosureSeconds / 2 < since; });
      std::vector<double> in_window;
      for (double c : kept_closures) in_window.push_back(c - shift);
      if (!timeline.segments.empty()) timeline = with_closures(timeline, in_window);
    }
    SynthesisOptions synthesis = options.synthesis;
    // Japanese without a transcript: the phones as decoded. The lips expected under the confusions (synthesize.h),
    // as `animate` takes them, gain less live than offline and close less, at several times the CPU a piece
    // (ja-speech, bench/japanese_voice_only --classes-by-folder, vowel / r / shut at m/b/p, slowest 100 ms piece:
    // 64 draws 56.0 % / 0.581 / 61.2 %, 40 ms; 8 draws 56.1 % / 0.571 / 61.2 %, 6.1 ms; none 55.1 % / 0.578 / 62.7 %, 3.8 ms).
    if (recognised && language == Language::Japanese) synthesis.recognition_samples = 0;
    // A window is cut from the stream: at rest only where the stream itself starts, and where it has ended.
    synthesis.motion.rest_at_start = synthesis.blend.rest_at_start = first_frame == 0;
    synthesis.motion.rest_at_end = synthesis.blend.rest_at_end = finished;
    // Live, a closure is found at most the look-ahead before its frames go out: centred ahead of the p/b/m's middle
    // it often fell in frames already out (stream with the transcript, validation: shut at 92-96 % of the p/b/m
    // instead of 96-100 %; voice only 81-98 % instead of 91-100 %).
    synthesis.motion.closure_lead = synthesis.blend.closure_lead = 0;
    // The live posteriors, all scored by now, from the regression's reach before the window on, on its clock.
    FramePosteriors window_posteriors;
    if (posteriors) {
      int reach = 0;
      for (int tap : regression->taps) reach = std::max(reach, std::abs(tap));
      const long at_start = std::lround((shift - posteriors->first_frame_time()) / 0.01);
      window_posteriors = posteriors->since(size_t(std::max(0L, at_start - reach - regression->tap_frames)));
      window_posteriors.first_frame_time -= shift;
      synthesis.posteriors = &window_posteriors;
      synthesis.regression = regression;
      if (recognised) synthesis.regressed_closure_threshold = options.live_closure_threshold;
    }
    std::vector<std::vector<double>> weights(targets.size());
    std::vector<LipSample> lip;
    if (!timeline.segments.empty() && has_vowel(timeline)) {
      SynthesisResult result = synthesize(timeline, model, synthesis);
      weights = std::move(result.weights.weights);
      lip = std::move(result.lip.samples);
      if (keeps_closures) {
        for (double& c : result.regressed_closures) c += shift;
        keep_closures(kept_closures, result.regressed_closures, frame_time(from), frame_time(to - 1));
      }
    }
    // The window's value at global frame k (a window without speech, or frames beyond its end: neutral).
    auto weight_at = [&](size_t n, size_t k) {
      const size_t i = k - first_frame;
      return k >= first_frame && i < weights[n].size() ? weights[n][i] : 0.0;
    };
    auto lip_at = [&](size_t k) {
      const size_t i = k - first_frame;
      return k >= first_frame && i < lip.size() ? lip[i] : LipSample{};
    };
    const double seam = !recognised                     ? options.seam_seconds
                        : language == Language::English ? options.live_seam_seconds
                        : near_bilabial(timeline, frame_time(from) - shift, frame_time(to - 1) - shift)
                            ? options.japanese_live_seam_seconds
                            : options.japanese_live_open_seam_seconds;
    const double decay = std::exp(-1 / (fps * seam));
    std::vector<double> weight_offset(targets.size(), 0.0);
    LipSample lip_offset;
    if (from > 0) {
      for (size_t n = 0; n < targets.size(); ++n) weight_offset[n] = last_weights[n] - weight_at(n, from - 1);
      const LipSample previous = lip_at(from - 1);
      lip_offset = {last_lip.width - previous.width, last_lip.height - previous.height};
    }
    double fade = 1;
    for (size_t k = from; k < to; ++k) {
      fade *= decay;
      StreamFrame frame{k, frame_time(k), std::vector<double>(targets.size()), {}};
      for (size_t n = 0; n < targets.size(); ++n)
        frame.weights[n] = std::clamp(weight_at(n, k) + fade * weight_offset[n], 0.0, 1.0);
      const LipSample l = lip_at(k);
      frame.lip = {l.width + fade * lip_offset.width, l.height + fade * lip_offset.height};
      last_weights = frame.weights;
      last_lip = frame.lip;
      out.push_back(std::move(frame));
    }
    next_frame = to;
  }

  std::vector<StreamFrame> push(std::span<const std::int16_t> samples) {
    if (finished) throw Error("audio pushed into a stream after finish()");
    std::vector<StreamFrame> out;
    size_t used = 0;
    for (;;) {
      const size_t take = std::min(kBlock - block.size(), samples.size() - used);
      const size_t arrived_blocks = blocks;
      block.insert(block.end(), samples.begin() + long(used), samples.begin() + long(used + take));
      used += take;
      // Frames whose decision point lies in the current block are decided with the state after the blocks
      // before it, as soon as the audio up to that point has arrived (every sample of this push has).
      {
        const size_t available = arrived_blocks * kBlock + block.size() + (samples.size() - used);
        const size_t block_end = (arrived_blocks + 1) * kBlock;
        size_t to = next_frame;
        while (decision_sample(to) <= available && decision_sample(to) < block_end) ++to;
        if (to > next_frame) {
          phone_source->commit(frame_time(to - 1));
          if (own_posteriors) {
            const double kept = (recognised ? options.live_recognition_history : options.history) + 1;
            own_posteriors->forget_before(
                size_t(std::max(0.0, (frame_time(to - 1) - kept - own_posteriors->first_frame_time()) / 0.01)));
          }
          emit(next_frame, to, 0, out);
        }
      }
      if (block.size() < kBlock) break;
      phone_source->push(block);
      if (own_posteriors) own_posteriors->push(block);
      block.clear();
      ++blocks;
    }
    return out;
  }

  std::vector<StreamFrame> finish() {
    if (finished) throw Error("finish() called twice on a stream");
    if (received() == 0) throw Error("no audio arrived: the stream is empty");
    std::vector<StreamFrame> out;
    if (!block.empty()) phone_source->push(block);
    phone_source->finish();
    if (own_posteriors) {
      if (!block.empty()) own_posteriors->push(block);
      own_posteriors->finish();
    }
    finished = true;
    const double duration = double(received()) / kAlignSampleRate;
    const size_t frames = size_t(std::floor(duration * options.synthesis.fps + 1e-9)) + 1;
    emit(next_frame, frames, duration, out);
    return out;
  }
};

StreamingLipSync::StreamingLipSync(const UnitModel& model, const Transcript& transcript, const StreamOptions& options)
    : impl_(std::make_unique<Impl>(model, &transcript, options)) {}
StreamingLipSync::StreamingLipSync(const UnitModel& model, const StreamOptions& options)
    : impl_(std::make_unique<Impl>(model, nullptr, options)) {}
StreamingLipSync::~StreamingLipSync() = default;
StreamingLipSync::StreamingLipSync(StreamingLipSync&&) noexcept = default;
StreamingLipSync& StreamingLipSync::operator=(StreamingLipSync&&) noexcept = default;

const std::vector<std::string>& StreamingLipSync::targets() const { return impl_->targets; }

std::vector<StreamFrame> StreamingLipSync::push(std::span<const std::int16_t> samples) { return impl_->push(samples); }

std::vector<StreamFrame> StreamingLipSync::push(std::span<const float> samples) { return impl_->push(to_pcm16(samples)); }

std::vector<StreamFrame> StreamingLipSync::finish() { return impl_->finish(); }

double StreamingLipSync::received_seconds() const { return double(impl_->received()) / kAlignSampleRate; }

Timeline StreamingLipSync::timeline() const {
  Timeline timeline;
  timeline.language = impl_->language;
  timeline.recognised = impl_->recognised;
  StreamPhones phones = impl_->phone_source->phones(0);
  for (PhoneSegment& s : phones.segments)
    if (s.start < phones.committed_until) timeline.segments.push_back(std::move(s));
  if (!timeline.segments.empty()) timeline.segments.back().end = phones.committed_until;
  return timeline;
}

}  // namespace vocalip
