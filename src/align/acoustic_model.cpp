#include "align/acoustic_model.h"

#include <pocketsphinx.h>
#include <sphinxbase/bitvec.h>
#include <sphinxbase/feat.h>
#include <sphinxbase/ckd_alloc.h>
#include <sphinxbase/cmd_ln.h>
#include <sphinxbase/cmn.h>
#include <sphinxbase/err.h>
#include <sphinxbase/logmath.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>

#include "audio/audio.h"
#include "core/error.h"

// PocketSphinx's acoustic-model object (acmod) is exported by libpocketsphinx but its header is not
// installed. These are its 0.8/5prealpha signatures; acmod_t is only ever used through a pointer.
extern "C" {
typedef struct acmod_s acmod_t;
acmod_t* acmod_init(cmd_ln_t* config, logmath_t* lmath, fe_t* fe, feat_t* fcb);
void acmod_free(acmod_t* acmod);
void acmod_start_stream(acmod_t* acmod);
int acmod_start_utt(acmod_t* acmod);
int acmod_end_utt(acmod_t* acmod);
int acmod_set_grow(acmod_t* acmod, int grow_feat);
int acmod_process_raw(acmod_t* acmod, int16 const** inout_raw, size_t* inout_n_samps, int full_utt);
int16 const* acmod_score(acmod_t* acmod, int* inout_frame_idx);
int acmod_process_feat(acmod_t* acmod, mfcc_t** feat);
int acmod_advance(acmod_t* acmod);
void acmod_clear_active(acmod_t* acmod);
}

namespace vocalip::align {
namespace {

constexpr float kImpossible = std::numeric_limits<float>::infinity();
constexpr int kWordPositions = 4;

thread_local std::string last_error;

void remember_errors(void*, err_lvl_t level, const char* format, ...) {
  if (level < ERR_ERROR) return;
  char text[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  last_error = text;
  while (!last_error.empty() && std::isspace(static_cast<unsigned char>(last_error.back()))) last_error.pop_back();
}

std::string model_file(const std::filesystem::path& dir, const char* name) {
  auto path = dir / name;
  if (!std::filesystem::exists(path))
    throw Error("acoustic model file " + path.string() + " is missing; install pocketsphinx-en-us or set "
                "VOCALIP_POCKETSPHINX_MODEL to the model directory");
  return path.string();
}

std::string read_binary(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in && !in.eof()) throw Error("cannot read acoustic model file " + path.string());
  return bytes;
}

// Little-endian reader over a model file with bounds checks (the Debian model is little-endian, as x86).
class Reader {
 public:
  Reader(std::string bytes, std::string name) : bytes_(std::move(bytes)), name_(std::move(name)) {}
  template <typename T>
  T take() {
    need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  std::string take_string() {
    auto end = bytes_.find('\0', pos_);
    if (end == std::string::npos) fail();
    std::string text = bytes_.substr(pos_, end - pos_);
    pos_ = end + 1;
    return text;
  }
  void skip(size_t n) { need(n), pos_ += n; }
  void align4() { pos_ = (pos_ + 3) / 4 * 4; }
  size_t find(std::string_view text) const { return bytes_.find(text, pos_); }
  void seek(size_t pos) { pos_ = pos; }
  [[noreturn]] void fail() const { throw Error("acoustic model file " + name_ + " is damaged or of an unknown format"); }

 private:
  void need(size_t n) const {
    if (pos_ + n > bytes_.size()) fail();
  }
  std::string bytes_;
  std::string name_;
  size_t pos_ = 0;
};

bool normalise(std::array<double, 4>& values) {
  double sum = 0;
  for (double v : values) sum += v;
  if (sum <= 0) return false;
  for (double& v : values) v /= sum;
  return true;
}

float cost_of(double probability) {
  return probability > 0 ? float(-std::log(probability) / kScoreUnitNats) : kImpossible;
}

// The leading members of PocketSphinx 5prealpha's struct acmod_s, up to its bit vector of senones to score
// (see AcousticModel::can_select_senones).
struct AcmodLayout {
  cmd_ln_t* config;
  logmath_t* logmath;
  void* strings;
  fe_t* fe;
  feat_t* fcb;
  void* mdef;
  void* tmat;
  void* mgau;
  void* mllr;
  int16* senone_scores;
  bitvec_t* active_senones;
};

}  // namespace

// Feature frames one live call of feat_s2mfc2feat_live may return: one cepstrum in, at most the delta window more out.
constexpr int kLiveFeatureFrames = 16;

// Live cepstral mean: the model's prior mean (-cmninit) counts as CMN_WIN frames, as in PocketSphinx's own
// live mean, but the mean is updated on every frame (PocketSphinx's moves only every 8 s, too late for one
// sentence). On held-out GRID sentences a prior of 300 or 1000 frames aligns as well (within 1 %).
constexpr int kCepstralPriorFrames = CMN_WIN;

void capture_pocketsphinx_log() {
  err_set_callback(remember_errors, nullptr);
  err_set_logfp(nullptr);
}

const std::string& last_pocketsphinx_error() { return last_error; }

struct AcousticModel::Pocketsphinx {
  cmd_ln_t* config = nullptr;
  logmath_t* logmath = nullptr;
  acmod_t* acmod = nullptr;
  // Live scoring (start_live): one cepstrum at a time from the front end, its feature frames, and whether the
  // stream has had its first cepstrum (the feature computation's start of utterance).
  mfcc_t** cepstrum = nullptr;
  mfcc_t*** features = nullptr;
  bool live_begun = false;
  std::vector<mfcc_t> cepstral_mean_prior;  // the model's -cmninit
  ~Pocketsphinx() {
    if (features) feat_array_free(features);
    if (cepstrum) ckd_free_2d(cepstrum);
    if (acmod) acmod_free(acmod);
    if (logmath) logmath_free(logmath);
    if (config) cmd_ln_free_r(config);
  }
};

AcousticModel::AcousticModel(const std::filesystem::path& dir) {
  capture_pocketsphinx_log();
  read_model_definition(model_file(dir, "mdef"));
  start_pocketsphinx(dir, false);
  read_transition_matrices(model_file(dir, "transition_matrices"));
  select_senones_ = can_select_senones();
  if (!select_senones_) start_pocketsphinx(dir, true);
}

void AcousticModel::start_pocketsphinx(const std::filesystem::path& dir, bool all_senones) {
  pocketsphinx_ = std::make_unique<Pocketsphinx>();
  auto& ps = *pocketsphinx_;
  ps.config = cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", dir.c_str(), "-compallsen", all_senones ? "yes" : "no",
                          // Every frame must stay in place: PocketSphinx's voice activity detection would drop
                          // the pauses, and with them the time axis.
                          "-remove_silence", "no", nullptr);
  if (!ps.config) throw Error("internal: PocketSphinx rejected the aligner's configuration");
  // What ps_init would fill in: acmod reads the model's files from these computed settings.
  const std::pair<const char*, const char*> files[] = {{"_mdef", "mdef"}, {"_mean", "means"}, {"_var", "variances"},
                                                       {"_sendump", "sendump"}, {"_featparams", "feat.params"},
                                                       {"_tmat", "transition_matrices"}};
  for (const auto& [setting, file] : files) cmd_ln_set_str_extra_r(ps.config, setting, model_file(dir, file).c_str());
  if (!cmd_ln_parse_file_r(ps.config, ps_args(), model_file(dir, "feat.params").c_str(), FALSE))
    throw Error("cannot read " + (dir / "feat.params").string());
  ps.logmath = logmath_init(cmd_ln_float_r(ps.config, "-logbase"), 0, FALSE);
  ps.acmod = ps.logmath ? acmod_init(ps.config, ps.logmath, nullptr, nullptr) : nullptr;
  if (!ps.acmod) throw Error("cannot load the acoustic model in " + dir.string() + " (" + last_pocketsphinx_error() + ")");
  acmod_set_grow(ps.acmod, TRUE);
  if (cmd_ln_int_r(ps.config, "-frate") != int(std::lround(1 / kFrameSeconds)))
    throw Error("acoustic model in " + dir.string() + " does not use 100 frames per second");
  window_centre_offset_ = cmd_ln_float_r(ps.config, "-wlen") / 2;
}

// Scoring only the senones the search needs is several times faster than scoring all of them, but
// PocketSphinx has no public way to name them: acmod keeps them in a bit vector that its internal
// acmod_activate_hmm() fills. The aligner sets that vector itself, after checking on a short probe
// utterance that the members around it are where PocketSphinx 5prealpha puts them: the configuration and
// log-math objects it was given, and the score array acmod_score() returns. If the check fails (another
// PocketSphinx build), all senones are scored: slower, same result.
bool AcousticModel::can_select_senones() {
  acmod_t* acmod = pocketsphinx_->acmod;
  const auto* layout = reinterpret_cast<const AcmodLayout*>(acmod);
  if (layout->config != pocketsphinx_->config || layout->logmath != pocketsphinx_->logmath) return false;
  std::vector<int16> tone(kAlignSampleRate / 2);  // PocketSphinx makes no frames of inputs of 0.1 s or less
  for (size_t i = 0; i < tone.size(); ++i) tone[i] = int16(1000 * std::sin(double(i) * 0.17));
  const int16* data = tone.data();
  size_t left = tone.size();
  if (acmod_start_utt(acmod) < 0 || acmod_process_raw(acmod, &data, &left, TRUE) <= 0) return false;
  acmod_end_utt(acmod);
  acmod_clear_active(acmod);
  return acmod_score(acmod, nullptr) == layout->senone_scores && layout->active_senones != nullptr;
}

AcousticModel::~AcousticModel() = default;

// The binary model definition ("BMDF", written by sphinxtrain; its layout is described in its own header):
// counts, phone names, a context tree (word position -> base -> left -> right -> phone id), per phone its
// senone sequence and transition matrix, and the senone sequences (preceded by their total length).
void AcousticModel::read_model_definition(const std::filesystem::path& path) {
  Reader in(read_binary(path), path.string());
  if (in.take<std::int32_t>() != 0x46444d42 /* "BMDF" */ || in.take<std::int32_t>() != 1) in.fail();
  in.skip(size_t(in.take<std::int32_t>()));  // format description text
  const int ciphones = in.take<std::int32_t>(), phones = in.take<std::int32_t>();
  emitting_states_ = in.take<std::int32_t>();
  context_independent_senones_ = in.take<std::int32_t>();
  senone_count_ = in.take<std::int32_t>();
  const int matrices = in.take<std::int32_t>(), sequences = in.take<std::int32_t>();
  in.take<std::int32_t>();  // context width
  const int tree_nodes = in.take<std::int32_t>();
  silence_id_ = in.take<std::int32_t>();
  if (emitting_states_ != 3 || ciphones <= 0 || phones < ciphones || tree_nodes < kWordPositions || matrices <= 0)
    in.fail();
  for (int i = 0; i < ciphones; ++i) phone_ids_.emplace(in.take_string(), i);
  in.align4();
  context_tree_.resize(size_t(tree_nodes));
  for (auto& node : context_tree_)
    node = {in.take<std::int16_t>(), in.take<std::int16_t>(), in.take<std::int32_t>()};
  phone_senone_sequence_.resize(size_t(phones));
  phone_transition_matrix_.resize(size_t(phones));
  filler_.resize(size_t(ciphones));
  for (int p = 0; p < phones; ++p) {
    phone_senone_sequence_[p] = in.take<std::int32_t>();
    phone_transition_matrix_[p] = in.take<std::int32_t>();
    const auto filler = in.take<std::uint8_t>();
    in.skip(3);
    if (p < ciphones) filler_[p] = filler != 0;
    if (phone_senone_sequence_[p] < 0 || phone_senone_sequence_[p] >= sequences ||
        phone_transition_matrix_[p] < 0 || phone_transition_matrix_[p] >= matrices)
      in.fail();
  }
  if (in.take<std::int32_t>() != sequences * 3) in.fail();
  senone_sequences_.resize(size_t(sequences) * 3);
  for (auto& senone : senone_sequences_) {
    senone = in.take<std::uint16_t>();
    if (senone >= senone_count_) in.fail();
  }
  transition_costs_.resize(size_t(matrices));
}

// Transition matrices (sphinxtrain "s3" binary): text header up to "endhdr\n", a byte-order word, the
// dimensions, then counts per matrix row; normalised and floored here as PocketSphinx does (-tmatfloor).
void AcousticModel::read_transition_matrices(const std::filesystem::path& path) {
  Reader in(read_binary(path), path.string());
  const auto header_end = in.find("endhdr\n");
  if (header_end == std::string::npos) in.fail();
  in.seek(header_end + 7);
  if (in.take<std::uint32_t>() != 0x11223344) in.fail();
  const int matrices = in.take<std::int32_t>(), rows = in.take<std::int32_t>(), columns = in.take<std::int32_t>();
  if (matrices != int(transition_costs_.size()) || rows != 3 || columns != 4 || in.take<std::int32_t>() != 3 * 4 * matrices)
    in.fail();
  const double floor = cmd_ln_float_r(pocketsphinx_->config, "-tmatfloor");
  for (auto& matrix : transition_costs_) {
    for (auto& row : matrix) {
      std::array<double, 4> values{};
      for (auto& v : values) v = in.take<float>();
      if (!normalise(values)) in.fail();
      for (auto& v : values)
        if (v > 0) v = std::max(v, floor);
      normalise(values);
      for (size_t k = 0; k < 4; ++k) row[k] = cost_of(values[k]);
    }
  }
}

int AcousticModel::phone_id(std::string_view name) const {
  auto it = phone_ids_.find(name);
  return it == phone_ids_.end() ? -1 : it->second;
}

// The context tree walk of sphinxbase's bin_mdef_phone_id: levels are word position, base, left, right.
int AcousticModel::find_phone(int base, int left, int right, WordPosition position) const {
  const std::array<int, 4> path{int(position), base, filler_[left] ? silence_id_ : left,
                                filler_[right] ? silence_id_ : right};
  size_t first = 0, count = kWordPositions;
  for (int level = 0; level < 4; ++level) {
    size_t i = first;
    while (i < first + count && context_tree_[i].context != path[level]) ++i;
    if (i == first + count) return -1;
    const TreeNode& node = context_tree_[i];
    if (node.children == 0) return node.first_child_or_phone;
    first = size_t(node.first_child_or_phone);
    count = size_t(node.children);
    if (first + count > context_tree_.size()) return -1;
  }
  return -1;
}

PhoneHmm AcousticModel::hmm_of(int phone) const {
  PhoneHmm hmm;
  const auto& costs = transition_costs_[size_t(phone_transition_matrix_[phone])];
  for (size_t s = 0; s < 3; ++s) {
    hmm.senones[s] = senone_sequences_[size_t(phone_senone_sequence_[phone]) * 3 + s];
    hmm.stay_cost[s] = costs[s][s];
    hmm.advance_cost[s] = costs[s][s + 1];
  }
  return hmm;
}

PhoneHmm AcousticModel::hmm(int base, int left, int right, WordPosition position) const {
  if (filler_[base]) return hmm_of(base);
  int phone = find_phone(base, left, right, position);
  for (int other = 0; phone < 0 && other < kWordPositions; ++other)
    phone = find_phone(base, left, right, WordPosition(other));
  return hmm_of(phone >= 0 ? phone : base);
}

int AcousticModel::score(std::span<const float> samples, const std::function<const std::vector<int>&()>& wanted,
                         const std::function<void(const std::int16_t*)>& on_frame) {
  std::vector<int16> pcm(samples.size());
  std::transform(samples.begin(), samples.end(), pcm.begin(),
                 [](float s) { return int16(std::lround(std::clamp(s, -1.0f, 1.0f) * 32767)); });
  acmod_t* acmod = pocketsphinx_->acmod;
  // Every stretch is a stream of its own, as ps_decode_raw() makes each file. acmod_start_utt() alone keeps
  // the front end's noise estimate (5prealpha's -remove_noise, on by default, tracks the noise floor of each
  // filter band across the utterances of a stream and subtracts it): the features, and so the alignment,
  // would depend on the audio scored before (the last utterance, or the probe tone of can_select_senones).
  // Starting the stream resets it, so the estimate starts from this stretch's own first frame.
  acmod_start_stream(acmod);
  if (acmod_start_utt(acmod) < 0) throw Error("internal: PocketSphinx could not start an utterance");
  const int16* data = pcm.data();
  size_t left = pcm.size();
  int frames = 0;
  while (left > 0) {
    const int processed = acmod_process_raw(acmod, &data, &left, TRUE);
    if (processed <= 0) break;
    frames += processed;
  }
  acmod_end_utt(acmod);
  bitvec_t* active = select_senones_ ? reinterpret_cast<const AcmodLayout*>(acmod)->active_senones : nullptr;
  int scored = 0;
  for (; scored < frames; ++scored) {
    const std::vector<int>& senones = wanted();
    if (active) {
      acmod_clear_active(acmod);
      for (int senone : senones) bitvec_set(active, senone);
    }
    const int16* scores = acmod_score(acmod, nullptr);
    if (!scores) break;
    on_frame(scores);
    acmod_advance(acmod);
  }
  return scored;
}

// Live scoring drives PocketSphinx's front end (fe) and feature computation (feat) itself, one 10 ms cepstrum at
// a time, and hands each feature frame to acmod to score: acmod's own live path (acmod_process_raw) does not
// say how many frames it has ready, and batches its work by the sizes of the pieces it is given, which the
// running cepstral mean would then depend on.
void AcousticModel::start_live() {
  auto& ps = *pocketsphinx_;
  const auto* layout = reinterpret_cast<const AcmodLayout*>(ps.acmod);
  if (layout->config != ps.config) throw Error("internal: this PocketSphinx build cannot score live audio");
  if (!ps.cepstrum) ps.cepstrum = static_cast<mfcc_t**>(ckd_calloc_2d(1, size_t(fe_get_output_size(layout->fe)), sizeof(mfcc_t)));
  if (!ps.features) ps.features = feat_array_alloc(layout->fcb, kLiveFeatureFrames);
  if (ps.cepstral_mean_prior.empty()) {
    const char* prior = cmd_ln_str_r(ps.config, "-cmninit");
    for (const char* p = prior ? prior : ""; *p;) {
      char* end = nullptr;
      ps.cepstral_mean_prior.push_back(mfcc_t(std::strtod(p, &end)));
      if (end == p) throw Error("internal: the acoustic model's -cmninit is not a list of numbers");
      p = *end == ',' ? end + 1 : end;
    }
  }
  cmn_t* cmn = layout->fcb->cmn_struct;
  if (int(ps.cepstral_mean_prior.size()) != cmn->veclen) throw Error("internal: the acoustic model's -cmninit has the wrong length");
  for (int i = 0; i < cmn->veclen; ++i) {
    cmn->cmn_mean[i] = ps.cepstral_mean_prior[size_t(i)];
    cmn->sum[i] = ps.cepstral_mean_prior[size_t(i)] * kCepstralPriorFrames;
  }
  cmn->nframe = kCepstralPriorFrames;
  acmod_set_grow(ps.acmod, FALSE);  // frames are scored as they come: a small ring buffer is enough
  acmod_start_stream(ps.acmod);     // resets the front end's noise estimate, as score() does
  if (acmod_start_utt(ps.acmod) < 0) throw Error("internal: PocketSphinx could not start an utterance");
  ps.live_begun = false;
}

void AcousticModel::score_live_features(int count, const std::function<const std::vector<int>&()>& wanted,
                                        const std::function<void(const std::int16_t*)>& on_frame) {
  acmod_t* acmod = pocketsphinx_->acmod;
  bitvec_t* active = select_senones_ ? reinterpret_cast<const AcmodLayout*>(acmod)->active_senones : nullptr;
  for (int i = 0; i < count; ++i) {
    if (acmod_process_feat(acmod, pocketsphinx_->features[i]) != 1) throw Error("internal: PocketSphinx refused a feature frame");
    const std::vector<int>& senones = wanted();
    if (active) {
      acmod_clear_active(acmod);
      for (int senone : senones) bitvec_set(active, senone);
    }
    const int16* scores = acmod_score(acmod, nullptr);
    if (!scores) throw Error("internal: PocketSphinx could not score a live frame");
    on_frame(scores);
    acmod_advance(acmod);
  }
}

int AcousticModel::feed_live(std::span<const std::int16_t> samples, const std::function<const std::vector<int>&()>& wanted,
                             const std::function<void(const std::int16_t*)>& on_frame) {
  auto& ps = *pocketsphinx_;
  const auto* layout = reinterpret_cast<const AcmodLayout*>(ps.acmod);
  const int16* data = samples.data();
  size_t left = samples.size();
  int scored = 0;
  while (left > 0) {
    int32 cepstra = 1;
    const size_t before = left;
    if (fe_process_frames(layout->fe, &data, &left, ps.cepstrum, &cepstra, nullptr) < 0)
      throw Error("internal: PocketSphinx's front end failed on live audio");
    if (cepstra == 0) {
      if (left == before) break;  // the rest waits in the front end for the next samples
      continue;
    }
    int32 consumed = 1;
    const int frames = feat_s2mfc2feat_live(layout->fcb, ps.cepstrum, &consumed, !ps.live_begun, FALSE, ps.features);
    cmn_live_update(layout->fcb->cmn_struct);
    ps.live_begun = true;
    score_live_features(frames, wanted, on_frame);
    scored += frames;
  }
  return scored;
}

int AcousticModel::end_live(const std::function<const std::vector<int>&()>& wanted,
                            const std::function<void(const std::int16_t*)>& on_frame) {
  auto& ps = *pocketsphinx_;
  const auto* layout = reinterpret_cast<const AcmodLayout*>(ps.acmod);
  int32 cepstra = 0;
  fe_end_utt(layout->fe, ps.cepstrum[0], &cepstra);
  if (!ps.live_begun && cepstra == 0) return 0;  // too little audio for one frame
  // Without an earlier cepstrum, this one is the whole utterance: feat computes it in one block.
  const int frames = feat_s2mfc2feat_live(layout->fcb, ps.cepstrum, &cepstra, !ps.live_begun, TRUE, ps.features);
  ps.live_begun = true;
  score_live_features(frames, wanted, on_frame);
  acmod_end_utt(ps.acmod);
  return frames;
}

}  // namespace vocalip::align
