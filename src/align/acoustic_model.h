#pragma once
// Private to align/: the pocketsphinx-en-us acoustic model as the aligner needs it. PocketSphinx computes the
// features (its public fe and feat functions); the senone scores are computed here (SenoneScorer), only for
// the senones the search asks for, as PocketSphinx computes them; the model definition (which senones and
// transition matrix a triphone uses) and the transition matrices are read here from the model files, so the
// aligner can run its own Viterbi search over exactly the graph it builds (context-dependent phones across
// words, optional pauses) without depending on PocketSphinx's internal structures.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/mapped_file.h"

namespace vocalip::align {

class SenoneScorer;

// Sphinx word positions of a phone, in the model's numbering.
enum class WordPosition { Internal = 0, Begin = 1, End = 2, Single = 3 };

// Senone scores are costs (negated log-likelihoods) in these units; transition costs use the same units.
inline constexpr double kScoreUnitNats = 1024 * 9.9995000333e-05;  // 2^SENSCR_SHIFT * ln(1.0001)

// One 3-state left-to-right phone HMM: the senone of each state and the costs of staying in a state and of
// moving on (the last state's "move on" leaves the phone).
struct PhoneHmm {
  std::array<int, 3> senones{};
  std::array<float, 3> stay_cost{};
  std::array<float, 3> advance_cost{};
};

inline constexpr double kFrameSeconds = 0.010;  // the model's frame shift (feat.params: -frate 100)

// PocketSphinx logs every step (and ps_init its whole configuration) to stderr, which belongs to the user:
// this drops its log for the whole process and keeps only the last error, per thread, to explain a failure.
// Called before any PocketSphinx object is made here; repeated calls are harmless.
void capture_pocketsphinx_log();
const std::string& last_pocketsphinx_error();

class AcousticModel {
 public:
  explicit AcousticModel(const std::filesystem::path& model_dir);  // throws Error
  ~AcousticModel();
  AcousticModel(const AcousticModel&) = delete;
  AcousticModel& operator=(const AcousticModel&) = delete;

  // Context-independent phone id of an acoustic phone name ("AA", "SIL"), or -1.
  int phone_id(std::string_view name) const;
  int silence_id() const { return silence_id_; }

  // The HMM of base phone in context; backs off to other word positions, then to the context-independent
  // phone, when the model has no such triphone. Fillers (SIL, noise) have no context.
  PhoneHmm hmm(int base, int left, int right, WordPosition position) const;
  // The context-independent phones, by id (phone_id's numbering), and each one's own HMM.
  std::vector<std::string> phone_names() const;
  PhoneHmm context_independent_hmm(int phone) const { return hmm_of(phone); }

  int senone_count() const { return senone_count_; }
  // Senones 0 .. this-1 are those of the context-independent phones (every phone and silence, 3 each).
  int context_independent_senones() const { return context_independent_senones_; }

  // Computes features for samples (16 kHz mono, one utterance: cepstral mean normalisation over the whole
  // stretch, as the model was trained, and noise estimation from this stretch alone: the result does not
  // depend on earlier calls), then for each 10 ms frame: asks wanted() which senones the caller
  // needs, and calls on_frame with the senone costs (indexed by senone; lower is better; only the wanted
  // ones are meaningful, and they are relative to the best of them). Returns the number of frames.
  int score(std::span<const float> samples, const std::function<const std::vector<int>&()>& wanted,
            const std::function<void(const std::int16_t*)>& on_frame);
  // The cepstral mean that the last score() normalised by (a live stream's prior: start_live).
  std::vector<float> cepstral_mean() const;

  // Live scoring of one stream whose audio arrives in pieces (stream/). The features are those of PocketSphinx's
  // live decoder: the cepstral mean is a running estimate (there is no whole utterance to average over yet), so
  // the costs differ somewhat from score()'s on the same audio. start_live() begins a stream (forgetting any
  // earlier one and what score() saw); feed_live() takes the next samples and scores, as score() does, every
  // frame they complete: frame i once the audio reaches the end of frame i + 3's analysis window (the delta
  // features look 3 frames ahead); end_live() scores the frames the end of the audio completes. Returns the
  // number of frames scored by the call. The frames do not depend on how the samples are split into calls.
  // cepstral_mean_prior: the mean the running one starts from (empty: the model's -cmninit); throws Error if it is
  // not one value per cepstral coefficient.
  void start_live(std::span<const float> cepstral_mean_prior = {});
  int feed_live(std::span<const std::int16_t> samples, const std::function<const std::vector<int>&()>& wanted,
                const std::function<void(const std::int16_t*)>& on_frame);
  int end_live(const std::function<const std::vector<int>&()>& wanted, const std::function<void(const std::int16_t*)>& on_frame);

  // Seconds from a frame's start to the centre of its analysis window: the time a frame "means".
  double window_centre_offset() const { return window_centre_offset_; }

 private:
  struct Pocketsphinx;
  void start_pocketsphinx(const std::filesystem::path& dir);
  void score_frame(const float* const* feature, const std::function<const std::vector<int>&()>& wanted,
                   const std::function<void(const std::int16_t*)>& on_frame);
  void read_model_definition(const std::filesystem::path& dir);
  void read_transition_matrices(const std::filesystem::path& dir);
  int find_phone(int base, int left, int right, WordPosition position) const;
  PhoneHmm hmm_of(int phone) const;

  std::unique_ptr<Pocketsphinx> pocketsphinx_;
  std::unique_ptr<SenoneScorer> scorer_;
  std::vector<std::int16_t> costs_;  // the costs handed to on_frame, indexed by senone
  int silence_id_ = -1;
  int senone_count_ = 0;
  int context_independent_senones_ = 0;
  int emitting_states_ = 0;
  double window_centre_offset_ = 0;
  std::map<std::string, int, std::less<>> phone_ids_;
  std::vector<bool> filler_;
  // The model definition's context tree, phones and senone sequences, in place in the mapped mdef_.
  struct TreeNode {
    std::int16_t context;
    std::int16_t children;
    std::int32_t first_child_or_phone;
  };
  struct PhoneRecord {
    std::int32_t senone_sequence;
    std::int32_t transition_matrix;
    std::uint8_t filler_or_position;
    std::uint8_t base;
  };
  static constexpr size_t kTreeNodeBytes = 8, kPhoneRecordBytes = 12;
  TreeNode tree_node(size_t i) const;
  PhoneRecord phone_record(int phone) const;
  int sequence_senone(int sequence, int state) const;
  MappedFile mdef_;
  const char* context_tree_ = nullptr;
  int tree_nodes_ = 0;
  const char* phone_records_ = nullptr;
  const char* senone_sequences_ = nullptr;                             // emitting_states_ senones (uint16) per sequence
  std::vector<int> senone_codebook_;                                   // per senone: its Gaussian codebook (base phone)
  std::vector<std::array<std::array<float, 4>, 3>> transition_costs_;  // [matrix][from state][to state]
};

}  // namespace vocalip::align
