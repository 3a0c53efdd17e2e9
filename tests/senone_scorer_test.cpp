// The aligner's own senone scores (align/senone_scorer) against PocketSphinx's, on real speech: PocketSphinx's
// acoustic model object (acmod, exported by libpocketsphinx, its header not installed) scores every senone of
// every frame (-compallsen), from the same features, and the aligner's scores must be the same numbers.
#include <gtest/gtest.h>
#include <pocketsphinx.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <numeric>
#include <random>
#include <vector>

#include "align/acoustic_model.h"
#include "test_support.h"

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
int acmod_advance(acmod_t* acmod);
}

namespace {

using vocalip::align::AcousticModel;

const std::filesystem::path kModel = VOCALIP_POCKETSPHINX_MODEL_DIR_FOR_TESTS;
const std::filesystem::path kSpeech = "/usr/share/pocketsphinx/test/data";

std::vector<std::int16_t> read_raw(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::int16_t> samples;
  std::int16_t s;
  while (in.read(reinterpret_cast<char*>(&s), sizeof s)) samples.push_back(s);
  return samples;
}

// Every senone's score of every frame, from PocketSphinx's acmod scoring all of them.
std::vector<std::vector<std::int16_t>> pocketsphinx_scores(const std::vector<std::int16_t>& pcm, int senones) {
  vocalip::align::capture_pocketsphinx_log();
  cmd_ln_t* config =
      cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", kModel.c_str(), "-compallsen", "yes", "-remove_silence", "no", nullptr);
  const std::pair<const char*, const char*> files[] = {{"_mdef", "mdef"},
                                                       {"_mean", "means"},
                                                       {"_var", "variances"},
                                                       {"_sendump", "sendump"},
                                                       {"_featparams", "feat.params"},
                                                       {"_tmat", "transition_matrices"}};
  for (const auto& [setting, file] : files) cmd_ln_set_str_extra_r(config, setting, (kModel / file).c_str());
  cmd_ln_parse_file_r(config, ps_args(), (kModel / "feat.params").c_str(), FALSE);
  logmath_t* logmath = logmath_init(cmd_ln_float_r(config, "-logbase"), 0, FALSE);
  acmod_t* acmod = acmod_init(config, logmath, nullptr, nullptr);
  EXPECT_NE(acmod, nullptr);
  std::vector<std::vector<std::int16_t>> frames;
  if (!acmod) return frames;
  acmod_set_grow(acmod, TRUE);
  acmod_start_stream(acmod);
  acmod_start_utt(acmod);
  const std::int16_t* data = pcm.data();
  size_t left = pcm.size();
  const int count = acmod_process_raw(acmod, &data, &left, TRUE);
  acmod_end_utt(acmod);
  for (int i = 0; i < count; ++i) {
    const std::int16_t* scores = acmod_score(acmod, nullptr);
    if (!scores) break;
    frames.emplace_back(scores, scores + senones);
    acmod_advance(acmod);
  }
  acmod_free(acmod);
  logmath_free(logmath);
  cmd_ln_free_r(config);
  return frames;
}

// The aligner's scores of the senones wanted(frame) asks for, other entries -1.
std::vector<std::vector<std::int16_t>> aligner_scores(AcousticModel& model, const std::vector<std::int16_t>& pcm,
                                                      const std::function<std::vector<int>(size_t)>& wanted) {
  std::vector<float> samples(pcm.size());
  std::transform(pcm.begin(), pcm.end(), samples.begin(), [](std::int16_t s) { return float(s) / 32767; });
  std::vector<std::vector<std::int16_t>> frames;
  std::vector<int> asked;
  model.score(
      samples,
      [&]() -> const std::vector<int>& {
        asked = wanted(frames.size());
        return asked;
      },
      [&](const std::int16_t* costs) {
        std::vector<std::int16_t> frame(size_t(model.senone_count()), -1);
        for (int s : asked) frame[size_t(s)] = costs[s];
        frames.push_back(std::move(frame));
      });
  return frames;
}

class SenoneScorerTest : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kModel / "sendump") || !std::filesystem::exists(kSpeech / GetParam()))
      GTEST_SKIP() << "pocketsphinx-en-us or pocketsphinx-testdata not installed";
    pcm_ = read_raw(kSpeech / GetParam());
  }
  std::vector<std::int16_t> pcm_;
};

// All senones asked for: PocketSphinx's scores exactly, frame by frame (the features are PocketSphinx's, the
// densities the same float operations in the same order, ties between Gaussians broken the same way, the
// rest integer arithmetic). Tolerance: none.
TEST_P(SenoneScorerTest, AllSenonesScoreAsPocketSphinx) {
  AcousticModel model(kModel);
  std::vector<int> all(size_t(model.senone_count()));
  std::iota(all.begin(), all.end(), 0);
  const auto ours = aligner_scores(model, pcm_, [&](size_t) { return all; });
  const auto theirs = pocketsphinx_scores(pcm_, model.senone_count());
  ASSERT_GT(ours.size(), 100u);
  ASSERT_EQ(ours.size(), theirs.size());
  size_t differing = 0, compared = 0;
  int largest = 0;
  for (size_t f = 0; f < ours.size(); ++f)
    for (size_t s = 0; s < all.size(); ++s, ++compared) {
      const int d = std::abs(int(ours[f][s]) - int(theirs[f][s]));
      differing += d != 0;
      largest = std::max(largest, d);
    }
  EXPECT_EQ(differing, 0u) << "of " << compared << ", by up to " << largest;
}

// A few senones asked for, with those of the context-independent phones, as the aligner asks on its reference
// frames: each score relative to the best of those asked for, and otherwise PocketSphinx's. (With every
// codebook in use, the densities are normalised by the same best as when PocketSphinx scores all senones;
// with fewer, PocketSphinx normalises by the best of those it scores, which depends on its internal choice
// of senones.) Tolerance: none.
TEST_P(SenoneScorerTest, SelectedSenonesScoreAsPocketSphinx) {
  AcousticModel model(kModel);
  std::mt19937 random(7);
  std::uniform_int_distribution<int> senone(0, model.senone_count() - 1);
  const auto ours = aligner_scores(model, pcm_, [&](size_t) {
    std::vector<int> some(size_t(model.context_independent_senones()));
    std::iota(some.begin(), some.end(), 0);
    for (int i = 0; i < 40; ++i) some.push_back(senone(random));
    return some;
  });
  const auto theirs = pocketsphinx_scores(pcm_, model.senone_count());
  ASSERT_EQ(ours.size(), theirs.size());
  size_t compared = 0, differing = 0;
  int largest = 0;
  for (size_t f = 0; f < ours.size(); ++f) {
    const auto best = std::find(ours[f].begin(), ours[f].end(), 0);
    ASSERT_NE(best, ours[f].end());
    const int their_best = theirs[f][size_t(best - ours[f].begin())];
    for (size_t s = 0; s < ours[f].size(); ++s) {
      if (ours[f][s] < 0) continue;
      ++compared;
      const int d = std::abs(int(ours[f][s]) - (int(theirs[f][s]) - their_best));
      differing += d != 0;
      largest = std::max(largest, d);
    }
  }
  ASSERT_GT(compared, 100 * ours.size());
  EXPECT_EQ(differing, 0u) << "of " << compared << ", by up to " << largest;
}

// A truncated or foreign model file is a clear error naming it, not a crash or a read past its end (the files are
// mapped and read in place: half of mdef ends inside its phone records).
TEST(SenoneScorer, DamagedModelFilesAreClearErrors) {
  if (!std::filesystem::exists(kModel / "sendump")) GTEST_SKIP() << "pocketsphinx-en-us not installed";
  for (const char* damaged : {"mdef", "transition_matrices", "means", "variances", "sendump"}) {
    const size_t half = std::filesystem::file_size(kModel / damaged) / 2;
    for (const size_t keep : {size_t(0), size_t(40), std::min(size_t(100000), half), half}) {
      vocalip::testing::TempDir dir;
      for (const auto& entry : std::filesystem::directory_iterator(kModel))
        std::filesystem::copy_file(entry.path(), dir / entry.path().filename().string());
      std::filesystem::resize_file(dir / damaged, keep);
      const std::string error = vocalip::testing::error_of([&] { AcousticModel model(dir.path()); });
      EXPECT_NE(error.find(damaged), std::string::npos) << damaged << " cut to " << keep << ": " << error;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(RealSpeech, SenoneScorerTest, ::testing::Values("goforward.raw", "numbers.raw", "something.raw"));

}  // namespace
