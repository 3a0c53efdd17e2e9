#include "align/streaming_recogniser.h"

#include <pocketsphinx.h>
#include <sphinxbase/cmn.h>
#include <sphinxbase/err.h>
#include <sphinxbase/feat.h>

#include <algorithm>
#include <string>
#include <vector>

#include "align/acoustic_model.h"
#include "core/error.h"
#include "phones/phone_set.h"

namespace vocalip {
namespace {

using align::kFrameSeconds;

constexpr double kRestartAfterSeconds = 10;  // a recognition utterance this long restarts at its next pause
constexpr double kLongestUtteranceSeconds = 30;

// Noise and silence models ("SIL", "+NSN+", ...) are pauses.
std::string phone_of(const char* name) {
  const std::string phone = name ? name : "";
  return phone.empty() || phone == "SIL" || phone.front() == '+' || phone.front() == '<' ? kPause : phone;
}

}  // namespace

struct StreamingRecogniser::Impl {
  cmd_ln_t* config = nullptr;
  ps_decoder_t* decoder = nullptr;
  double window_centre_offset = 0;
  int utterance_first_frame = 0;  // stream frame of the current recognition utterance's frame 0
  size_t fed_samples = 0;
  std::vector<StartedPhone> committed;
  double committed_until = 0;
  bool finished = false;

  explicit Impl(const AlignerOptions& options) {
    align::capture_pocketsphinx_log();
    const std::filesystem::path dir = acoustic_model_directory(options);
    if (!std::filesystem::exists(dir / "mdef"))
      throw Error("phone recognition needs the pocketsphinx-en-us acoustic model in " + dir.string() +
                  "; install pocketsphinx-en-us or set VOCALIP_POCKETSPHINX_MODEL");
    const std::filesystem::path phone_model = dir.parent_path() / "en-us-phone.lm.bin";
    if (!std::filesystem::exists(phone_model))
      throw Error("phone recognition needs the phone language model " + phone_model.string() +
                  "; install pocketsphinx-en-us or set VOCALIP_POCKETSPHINX_MODEL");
    // Settings of PocketSphinx's phone recognition tutorial (beams 1e-20, language weight 2; the insertion penalty is
    // its default), with context-independent phones: about 40 times faster than with triphones (which run slower
    // than real time on one core), and on GRID sentences about as accurate.
    config = cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", dir.c_str(), "-allphone", phone_model.c_str(), "-allphone_ci", "yes",
                         "-backtrace", "no", "-beam", "1e-20", "-pbeam", "1e-20", "-lw", "2.0", "-wip", "0.65", "-remove_silence",
                         "no", nullptr);
    decoder = config ? ps_init(config) : nullptr;
    // A constructor that throws runs no destructor: whatever PocketSphinx allocated is released first.
    if (!decoder) {
      const std::string reason = align::last_pocketsphinx_error();
      release();
      throw Error("cannot load the phone recogniser from " + dir.string() + " (" + reason + ")");
    }
    window_centre_offset = cmd_ln_float_r(config, "-wlen") / 2;
    cmn_t* cmn = ps_get_feat(decoder)->cmn_struct;  // its prior counts as CMN_WIN frames, updated every frame
    for (int i = 0; i < cmn->veclen; ++i) cmn->sum[i] = cmn->cmn_mean[i] * CMN_WIN;
    cmn->nframe = CMN_WIN;
    if (ps_start_utt(decoder) < 0) {
      finished = true;  // no utterance to end
      release();
      throw Error("internal: PocketSphinx could not start recognition");
    }
  }
  ~Impl() { release(); }

  void release() {
    // PocketSphinx 5prealpha's allphone search keeps the phone list of its last hypothesis until the next one,
    // and ps_free does not free it: the hypothesis of a fresh utterance (no history) is empty and releases it.
    if (decoder) {
      if (!finished) ps_end_utt(decoder);
      if (ps_start_utt(decoder) >= 0)
        if (ps_seg_t* none = ps_seg_iter(decoder)) ps_seg_free(none);
      ps_free(decoder);
      decoder = nullptr;
    }
    if (config) cmd_ln_free_r(config);
    config = nullptr;
  }

  double frame_time(int frame) const {
    return frame == 0 ? 0.0 : double(frame) * kFrameSeconds + window_centre_offset - kFrameSeconds / 2;
  }
  int scored_frames() const { return finished ? utterance_first_frame : utterance_first_frame + ps_get_n_frames(decoder); }

  // The current recognition utterance's phones: (phone, start, end) in stream seconds.
  std::vector<PhoneSegment> hypothesis() const {
    std::vector<PhoneSegment> out;
    // The allphone search numbers its frames on from the utterances before (ps_get_n_frames starts again at
    // 0): the first phone starts at the utterance's first frame, so frames count from there.
    int base = -1;
    for (ps_seg_t* s = ps_seg_iter(decoder); s; s = ps_seg_next(s)) {
      int first = 0, last = 0;
      ps_seg_frames(s, &first, &last);
      if (base < 0) base = first;
      first -= base;
      last -= base;
      const std::string phone = phone_of(ps_seg_word(s));
      const double start = frame_time(utterance_first_frame + first), end = frame_time(utterance_first_frame + last + 1);
      if (!out.empty() && out.back().phone == phone)
        out.back().end = end;
      else
        out.push_back({start, end, phone, ""});
    }
    return out;
  }

  // Appends the hypothesis's phones between committed_until and t to the committed ones.
  void commit_from(const std::vector<PhoneSegment>& phones, double t) {
    for (const PhoneSegment& p : phones) {
      if (p.end <= committed_until || p.start >= t) continue;
      if (!committed.empty() && committed.back().phone == p.phone) continue;
      committed.push_back({p.phone, std::max(p.start, committed_until)});
    }
    if (committed.empty() && t > 0) committed.push_back({kPause, 0});
    committed_until = std::max(committed_until, t);
  }

  // Ends the recognition utterance and commits all of it. A restart begins the next one at the audio fed so
  // far (whole frame shifts: the frames keep one grid).
  void end_utterance(bool restart) {
    ps_end_utt(decoder);
    const double end = frame_time(utterance_first_frame + ps_get_n_frames(decoder));
    commit_from(hypothesis(), end);
    utterance_first_frame =
        restart ? int(fed_samples / (kAlignSampleRate / 100)) : utterance_first_frame + ps_get_n_frames(decoder);
  }
};

StreamingRecogniser::StreamingRecogniser(const AlignerOptions& options) : impl_(std::make_unique<Impl>(options)) {}
StreamingRecogniser::~StreamingRecogniser() = default;

void StreamingRecogniser::push(std::span<const std::int16_t> samples) {
  Impl& s = *impl_;
  if (s.finished) throw Error("internal: audio pushed into a stream after its end");
  if (samples.empty()) return;
  if (ps_process_raw(s.decoder, samples.data(), samples.size(), FALSE, FALSE) < 0)
    throw Error("internal: PocketSphinx's phone recognition failed (" + align::last_pocketsphinx_error() + ")");
  cmn_live_update(ps_get_feat(s.decoder)->cmn_struct);
  s.fed_samples += samples.size();
}

void StreamingRecogniser::finish() {
  Impl& s = *impl_;
  if (s.finished) return;
  s.end_utterance(false);
  s.finished = true;
}

double StreamingRecogniser::scored_until() const { return impl_->frame_time(impl_->scored_frames()); }

void StreamingRecogniser::commit(double t) {
  Impl& s = *impl_;
  t = std::min(t, scored_until());
  if (t <= s.committed_until) return;
  const std::vector<PhoneSegment> phones = s.hypothesis();
  s.commit_from(phones, t);
  // A long recognition utterance restarts at a pause, so that tracing back the hypothesis stays cheap.
  const double length = t - s.frame_time(s.utterance_first_frame);
  const bool at_pause = !phones.empty() && phones.back().phone == kPause && phones.back().start < t;
  if (s.fed_samples % (kAlignSampleRate / 100) == 0 &&
      ((length > kRestartAfterSeconds && at_pause) || length > kLongestUtteranceSeconds)) {
    s.end_utterance(true);
    if (ps_start_utt(s.decoder) < 0) throw Error("internal: PocketSphinx could not restart recognition");
  }
}

StreamPhones StreamingRecogniser::phones(double since) const {
  const Impl& s = *impl_;
  std::vector<StartedPhone> phones = started_since(s.committed, since);
  if (!s.finished)
    for (const PhoneSegment& p : s.hypothesis()) {
      if (p.end <= s.committed_until) continue;
      if (!phones.empty() && phones.back().phone == p.phone) continue;
      phones.push_back({p.phone, std::max(p.start, s.committed_until)});
    }
  return stream_phones(phones, s.committed_until, std::max(scored_until(), s.committed_until));
}

}  // namespace vocalip
