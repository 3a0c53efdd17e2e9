#include "align/acoustic_model.h"

#include <pocketsphinx.h>
#include <sphinxbase/agc.h>
#include <sphinxbase/ckd_alloc.h>
#include <sphinxbase/cmd_ln.h>
#include <sphinxbase/cmn.h>
#include <sphinxbase/err.h>
#include <sphinxbase/fe.h>
#include <sphinxbase/feat.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <type_traits>

#include "align/ptm_model_file.h"
#include "align/senone_scorer.h"
#include "audio/audio.h"
#include "core/error.h"

namespace vocalip::align {
namespace {

static_assert(std::is_same_v<mfcc_t, float>, "the senone scorer takes PocketSphinx's features as floats");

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

bool normalise(std::array<double, 4>& values) {
  double sum = 0;
  for (double v : values) sum += v;
  if (sum <= 0) return false;
  for (double& v : values) v /= sum;
  return true;
}

float cost_of(double probability) { return probability > 0 ? float(-std::log(probability) / kScoreUnitNats) : kImpossible; }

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
  fe_t* fe = nullptr;     // front end: samples to cepstra
  feat_t* fcb = nullptr;  // cepstra to feature streams (mean normalisation, deltas)
  // score(): the cepstra and feature frames of one stretch, grown as needed.
  mfcc_t** cepstra = nullptr;
  int cepstra_rows = 0;
  mfcc_t*** utterance_features = nullptr;
  int feature_rows = 0;
  // Live scoring (start_live): one cepstrum at a time from the front end, its feature frames, and whether the
  // stream has had its first cepstrum (the feature computation's start of utterance).
  mfcc_t** cepstrum = nullptr;
  mfcc_t*** features = nullptr;
  bool live_begun = false;
  std::vector<mfcc_t> cepstral_mean_prior;  // the model's -cmninit
  ~Pocketsphinx() {
    if (features) feat_array_free(features);
    if (cepstrum) ckd_free_2d(cepstrum);
    if (utterance_features) feat_array_free(utterance_features);
    if (cepstra) ckd_free_2d(cepstra);
    if (fcb) feat_free(fcb);
    if (fe) fe_free(fe);
    if (config) cmd_ln_free_r(config);
  }
};

AcousticModel::AcousticModel(const std::filesystem::path& dir) {
  capture_pocketsphinx_log();
  read_model_definition(dir);
  start_pocketsphinx(dir);
  read_transition_matrices(dir);
  const auto& config = pocketsphinx_->config;
  const double log_base = cmd_ln_float_r(config, "-logbase");
  scorer_ = std::make_unique<SenoneScorer>(read_ptm_model(dir, log_base, float(cmd_ln_float_r(config, "-varfloor"))),
                                           senone_codebook_, int(cmd_ln_int_r(config, "-topn")), log_base);
  if (scorer_->stream_count() != feat_dimension1(pocketsphinx_->fcb))
    throw Error("acoustic model in " + dir.string() + ": its feature streams do not match feat.params");
  for (int s = 0; s < scorer_->stream_count(); ++s)
    if (scorer_->stream_dims()[size_t(s)] != int(feat_dimension2(pocketsphinx_->fcb, s)))
      throw Error("acoustic model in " + dir.string() + ": its feature streams do not match feat.params");
  costs_.assign(size_t(senone_count_), 0);
}

// PocketSphinx's feature computation, made as its acmod_init makes it (acmod_init_feat), from the model's
// feat.params over PocketSphinx's defaults; the scores are computed here (SenoneScorer), from the model files.
void AcousticModel::start_pocketsphinx(const std::filesystem::path& dir) {
  pocketsphinx_ = std::make_unique<Pocketsphinx>();
  auto& ps = *pocketsphinx_;
  ps.config = cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", dir.c_str(),
                          // Every frame must stay in place: PocketSphinx's voice activity detection would drop
                          // the pauses, and with them the time axis.
                          "-remove_silence", "no", nullptr);
  if (!ps.config) throw Error("internal: PocketSphinx rejected the aligner's configuration");
  read_model_file(dir, "feat.params");  // a clear error if it is missing
  if (!cmd_ln_parse_file_r(ps.config, ps_args(), (dir / "feat.params").c_str(), FALSE))
    throw Error("cannot read " + (dir / "feat.params").string());
  if (cmd_ln_int_r(ps.config, "-frate") != int(std::lround(1 / kFrameSeconds)))
    throw Error("acoustic model in " + dir.string() + " does not use 100 frames per second");
  if (cmd_ln_str_r(ps.config, "-lda")) throw Error("acoustic model in " + dir.string() + ": LDA features are not supported");
  window_centre_offset_ = cmd_ln_float_r(ps.config, "-wlen") / 2;
  ps.fe = fe_init_auto_r(ps.config);
  if (ps.fe)
    ps.fcb = feat_init(cmd_ln_str_r(ps.config, "-feat"), cmn_type_from_str(cmd_ln_str_r(ps.config, "-cmn")),
                       cmd_ln_boolean_r(ps.config, "-varnorm"), agc_type_from_str(cmd_ln_str_r(ps.config, "-agc")), 1,
                       cmd_ln_int_r(ps.config, "-ceplen"));
  if (!ps.fcb || fe_get_output_size(ps.fe) != feat_cepsize(ps.fcb))
    throw Error("cannot set up PocketSphinx's features for the model in " + dir.string() + " (" + last_pocketsphinx_error() +
                ")");
  if (const char* streams = cmd_ln_str_r(ps.config, "-svspec")) {
    int32** subvectors = parse_subvecs(streams);  // feat_set_subvecs owns them
    if (!subvectors || feat_set_subvecs(ps.fcb, subvectors) < 0)
      throw Error("acoustic model in " + dir.string() + ": bad -svspec in feat.params");
  }
}

AcousticModel::~AcousticModel() = default;

// The binary model definition ("BMDF", written by sphinxtrain; its layout is described in its own header):
// counts, phone names, a context tree (word position -> base -> left -> right -> phone id), per phone its
// senone sequence and transition matrix, and the senone sequences (preceded by their total length). The tree,
// the phones and the sequences (140k entries each) are read in place from the mapped file, not copied: a run
// looks up only the few triphones of its words. Every phone is checked here, so the look-ups need not be.
void AcousticModel::read_model_definition(const std::filesystem::path& dir) {
  ModelFileReader in(read_model_file(dir, "mdef"), (dir / "mdef").string());
  if (in.take<std::int32_t>() != 0x46444d42 /* "BMDF" */ || in.take<std::int32_t>() != 1) in.fail();
  in.skip(size_t(in.take<std::int32_t>()));  // format description text
  const int ciphones = in.take<std::int32_t>(), phones = in.take<std::int32_t>();
  emitting_states_ = in.take<std::int32_t>();
  context_independent_senones_ = in.take<std::int32_t>();
  senone_count_ = in.take<std::int32_t>();
  const int matrices = in.take<std::int32_t>(), sequences = in.take<std::int32_t>();
  in.take<std::int32_t>();  // context width
  tree_nodes_ = in.take<std::int32_t>();
  silence_id_ = in.take<std::int32_t>();
  if (emitting_states_ != 3 || ciphones <= 0 || phones < ciphones || tree_nodes_ < kWordPositions || matrices <= 0 ||
      sequences <= 0 || senone_count_ <= 0 || silence_id_ < 0 || silence_id_ >= ciphones)
    in.fail();
  for (int i = 0; i < ciphones; ++i) phone_ids_.emplace(in.take_string(), i);
  in.align4();
  context_tree_ = in.take_bytes(size_t(tree_nodes_) * kTreeNodeBytes);
  phone_records_ = in.take_bytes(size_t(phones) * kPhoneRecordBytes);
  if (in.take<std::int32_t>() != sequences * 3) in.fail();
  senone_sequences_ = in.take_bytes(size_t(sequences) * 3 * sizeof(std::uint16_t));
  filler_.resize(size_t(ciphones));
  // Each senone's Gaussian codebook is that of its base phone (PTM), the first phone using it, as
  // bin_mdef_read's sen2cimap.
  senone_codebook_.assign(size_t(senone_count_), -1);
  for (int p = 0; p < phones; ++p) {
    const PhoneRecord phone = phone_record(p);
    // Context-independent phones: filler flag and 3 reserved bytes; triphones: word position and the base,
    // left and right phones.
    if (p < ciphones) filler_[size_t(p)] = phone.filler_or_position != 0;
    const int base = p < ciphones ? p : phone.base;
    if (phone.senone_sequence < 0 || phone.senone_sequence >= sequences || phone.transition_matrix < 0 ||
        phone.transition_matrix >= matrices || base >= ciphones)
      in.fail();
    for (int s = 0; s < 3; ++s) {
      const int senone = sequence_senone(phone.senone_sequence, s);
      if (senone >= senone_count_) in.fail();
      int& codebook = senone_codebook_[size_t(senone)];
      if (codebook < 0) codebook = base;
    }
  }
  for (int& codebook : senone_codebook_)
    if (codebook < 0) codebook = 0;  // a senone no phone uses: never asked for
  mdef_ = std::move(in).release();
  transition_costs_.resize(size_t(matrices));
}

AcousticModel::PhoneRecord AcousticModel::phone_record(int phone) const {
  const char* record = phone_records_ + size_t(phone) * kPhoneRecordBytes;
  PhoneRecord r;
  std::memcpy(&r.senone_sequence, record, 4);
  std::memcpy(&r.transition_matrix, record + 4, 4);
  r.filler_or_position = std::uint8_t(record[8]);
  r.base = std::uint8_t(record[9]);
  return r;
}

int AcousticModel::sequence_senone(int sequence, int state) const {
  std::uint16_t senone;
  std::memcpy(&senone, senone_sequences_ + (size_t(sequence) * 3 + size_t(state)) * sizeof senone, sizeof senone);
  return senone;
}

AcousticModel::TreeNode AcousticModel::tree_node(size_t i) const {
  const char* bytes = context_tree_ + i * kTreeNodeBytes;
  TreeNode node;
  std::memcpy(&node.context, bytes, 2);
  std::memcpy(&node.children, bytes + 2, 2);
  std::memcpy(&node.first_child_or_phone, bytes + 4, 4);
  return node;
}

// Transition matrices (sphinxtrain "s3" binary): text header up to "endhdr\n", a byte-order word, the
// dimensions, then counts per matrix row; normalised and floored here as PocketSphinx does (-tmatfloor).
void AcousticModel::read_transition_matrices(const std::filesystem::path& dir) {
  ModelFileReader in(read_model_file(dir, "transition_matrices"), (dir / "transition_matrices").string());
  in.skip_s3_header();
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

std::vector<std::string> AcousticModel::phone_names() const {
  std::vector<std::string> names(phone_ids_.size());
  for (const auto& [name, id] : phone_ids_) names[size_t(id)] = name;
  return names;
}

// The context tree walk of sphinxbase's bin_mdef_phone_id: levels are word position, base, left, right.
int AcousticModel::find_phone(int base, int left, int right, WordPosition position) const {
  const std::array<int, 4> path{int(position), base, filler_[left] ? silence_id_ : left, filler_[right] ? silence_id_ : right};
  size_t first = 0, count = kWordPositions;
  for (int level = 0; level < 4; ++level) {
    size_t i = first;
    while (i < first + count && tree_node(i).context != path[level]) ++i;
    if (i == first + count) return -1;
    const TreeNode node = tree_node(i);
    if (node.children == 0) return node.first_child_or_phone;
    first = size_t(node.first_child_or_phone);
    count = size_t(node.children);
    if (node.first_child_or_phone < 0 || node.children < 0 || first + count > size_t(tree_nodes_)) return -1;
  }
  return -1;
}

PhoneHmm AcousticModel::hmm_of(int phone) const {
  PhoneHmm hmm;
  const PhoneRecord record = phone_record(phone);
  const auto& costs = transition_costs_[size_t(record.transition_matrix)];
  for (size_t s = 0; s < 3; ++s) {
    hmm.senones[s] = sequence_senone(record.senone_sequence, int(s));
    hmm.stay_cost[s] = costs[s][s];
    hmm.advance_cost[s] = costs[s][s + 1];
  }
  return hmm;
}

PhoneHmm AcousticModel::hmm(int base, int left, int right, WordPosition position) const {
  if (filler_[base]) return hmm_of(base);
  int phone = find_phone(base, left, right, position);
  for (int other = 0; phone < 0 && other < kWordPositions; ++other) phone = find_phone(base, left, right, WordPosition(other));
  return hmm_of(phone >= 0 ? phone : base);
}

void AcousticModel::score_frame(const float* const* feature, const std::function<const std::vector<int>&()>& wanted,
                                const std::function<void(const std::int16_t*)>& on_frame) {
  scorer_->score(feature, wanted(), costs_.data());
  on_frame(costs_.data());
}

int AcousticModel::score(std::span<const float> samples, const std::function<const std::vector<int>&()>& wanted,
                         const std::function<void(const std::int16_t*)>& on_frame) {
  std::vector<int16> pcm = to_pcm16(samples);
  auto& ps = *pocketsphinx_;
  // As PocketSphinx's acmod does for a whole utterance (acmod_process_full_raw), every stretch a stream of its
  // own, as ps_decode_raw() makes each file: fe_start_stream() resets the front end's noise estimate
  // (5prealpha's -remove_noise tracks the noise floor of each filter band across the utterances of a stream),
  // so the features do not depend on the audio scored before. Then all the cepstra, and the features with the
  // cepstral mean of the whole stretch.
  fe_start_stream(ps.fe);
  fe_start_utt(ps.fe);
  scorer_->reset();
  const int16* data = pcm.data();
  size_t left = pcm.size();
  int32 cepstra = 0;
  fe_process_frames(ps.fe, nullptr, &left, nullptr, &cepstra, nullptr);  // how many there will be
  if (ps.cepstra_rows < cepstra + 1) {
    if (ps.cepstra) ckd_free_2d(ps.cepstra);
    ps.cepstra_rows = cepstra + 1;
    ps.cepstra = static_cast<mfcc_t**>(ckd_calloc_2d(size_t(ps.cepstra_rows), size_t(fe_get_output_size(ps.fe)), sizeof(mfcc_t)));
  }
  if (fe_process_frames(ps.fe, &data, &left, ps.cepstra, &cepstra, nullptr) < 0)
    throw Error("internal: PocketSphinx's front end failed");
  int32 tail = 0;
  fe_end_utt(ps.fe, ps.cepstra[cepstra], &tail);
  cepstra += tail;
  if (cepstra <= 0) return 0;
  if (ps.feature_rows < cepstra) {
    if (ps.utterance_features) feat_array_free(ps.utterance_features);
    ps.feature_rows = cepstra;
    ps.utterance_features = feat_array_alloc(ps.fcb, ps.feature_rows);
  }
  const int frames = feat_s2mfc2feat_live(ps.fcb, ps.cepstra, &cepstra, TRUE, TRUE, ps.utterance_features);
  for (int i = 0; i < frames; ++i) score_frame(ps.utterance_features[i], wanted, on_frame);
  return frames;
}

std::vector<float> AcousticModel::cepstral_mean() const {
  const cmn_t* cmn = pocketsphinx_->fcb->cmn_struct;
  return std::vector<float>(cmn->cmn_mean, cmn->cmn_mean + cmn->veclen);
}

// Live scoring drives PocketSphinx's front end (fe) and feature computation (feat) one 10 ms cepstrum at a
// time, so the running cepstral mean does not depend on how the audio is split into calls.
void AcousticModel::start_live(std::span<const float> cepstral_mean_prior) {
  auto& ps = *pocketsphinx_;
  if (!ps.cepstrum) ps.cepstrum = static_cast<mfcc_t**>(ckd_calloc_2d(1, size_t(fe_get_output_size(ps.fe)), sizeof(mfcc_t)));
  if (!ps.features) ps.features = feat_array_alloc(ps.fcb, kLiveFeatureFrames);
  if (ps.cepstral_mean_prior.empty()) {
    const char* prior = cmd_ln_str_r(ps.config, "-cmninit");
    for (const char* p = prior ? prior : ""; *p;) {
      char* end = nullptr;
      ps.cepstral_mean_prior.push_back(mfcc_t(std::strtod(p, &end)));
      if (end == p) throw Error("internal: the acoustic model's -cmninit is not a list of numbers");
      p = *end == ',' ? end + 1 : end;
    }
  }
  cmn_t* cmn = ps.fcb->cmn_struct;
  if (int(ps.cepstral_mean_prior.size()) != cmn->veclen)
    throw Error("internal: the acoustic model's -cmninit has the wrong length");
  if (!cepstral_mean_prior.empty() && int(cepstral_mean_prior.size()) != cmn->veclen)
    throw Error("a cepstral mean prior needs " + std::to_string(cmn->veclen) + " values");
  for (int i = 0; i < cmn->veclen; ++i) {
    const float prior = cepstral_mean_prior.empty() ? ps.cepstral_mean_prior[size_t(i)] : cepstral_mean_prior[size_t(i)];
    cmn->cmn_mean[i] = prior;
    cmn->sum[i] = prior * kCepstralPriorFrames;
  }
  cmn->nframe = kCepstralPriorFrames;
  fe_start_stream(ps.fe);  // resets the front end's noise estimate, as score() does
  fe_start_utt(ps.fe);
  scorer_->reset();
  ps.live_begun = false;
}

int AcousticModel::feed_live(std::span<const std::int16_t> samples, const std::function<const std::vector<int>&()>& wanted,
                             const std::function<void(const std::int16_t*)>& on_frame) {
  auto& ps = *pocketsphinx_;
  const int16* data = samples.data();
  size_t left = samples.size();
  int scored = 0;
  while (left > 0) {
    int32 cepstra = 1;
    const size_t before = left;
    if (fe_process_frames(ps.fe, &data, &left, ps.cepstrum, &cepstra, nullptr) < 0)
      throw Error("internal: PocketSphinx's front end failed on live audio");
    if (cepstra == 0) {
      if (left == before) break;  // the rest waits in the front end for the next samples
      continue;
    }
    int32 consumed = 1;
    const int frames = feat_s2mfc2feat_live(ps.fcb, ps.cepstrum, &consumed, !ps.live_begun, FALSE, ps.features);
    cmn_live_update(ps.fcb->cmn_struct);
    ps.live_begun = true;
    for (int i = 0; i < frames; ++i) score_frame(ps.features[i], wanted, on_frame);
    scored += frames;
  }
  return scored;
}

int AcousticModel::end_live(const std::function<const std::vector<int>&()>& wanted,
                            const std::function<void(const std::int16_t*)>& on_frame) {
  auto& ps = *pocketsphinx_;
  int32 cepstra = 0;
  fe_end_utt(ps.fe, ps.cepstrum[0], &cepstra);
  if (!ps.live_begun && cepstra == 0) return 0;  // too little audio for one frame
  // Without an earlier cepstrum, this one is the whole utterance: feat computes it in one block.
  const int frames = feat_s2mfc2feat_live(ps.fcb, ps.cepstrum, &cepstra, !ps.live_begun, TRUE, ps.features);
  ps.live_begun = true;
  for (int i = 0; i < frames; ++i) score_frame(ps.features[i], wanted, on_frame);
  return frames;
}

}  // namespace vocalip::align
