#include "align/senone_scorer.h"

#include <sphinxbase/logmath.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <functional>
#include <limits>
#include <string>

#include "core/error.h"

namespace vocalip::align {
namespace {

// PocketSphinx's score units: densities in log base -logbase units are shifted right by this many bits.
constexpr int kScoreShift = 10;  // SENSCR_SHIFT
// Clamps of ptm_mgau.c (tied_mgau_common.h), so that a mixture weight plus a density fits the 8-bit log-add.
constexpr std::int32_t kMaxDensityCost = 96;  // MAX_NEG_ASCR

// Log densities of all n Gaussians of one codebook stream at x: norm - sum over dimensions of
// (x - mean)^2 * precision, each step rounded as PocketSphinx's eval_cb rounds it (this file is compiled with
// -ffp-contract=off: no fused multiply-add, whose single rounding would give other bits), then truncated to
// integers as PocketSphinx keeps them. The loops over Gaussians vectorise; target_clones builds them for
// AVX-512, AVX2 and the x86-64 baseline (SSE2), and the loader picks the best the CPU has.
__attribute__((target_clones("avx512f", "avx2", "default"))) void log_densities(const float* x, int dims, const float* means,
                                                                                const float* precisions, const float* norms,
                                                                                int n, float* work, std::int32_t* out) {
  for (int g = 0; g < n; ++g) work[g] = norms[g];
  for (int d = 0; d < dims; ++d) {
    const float xd = x[d];
    const float* mean = means + size_t(d) * size_t(n);
    const float* precision = precisions + size_t(d) * size_t(n);
    for (int g = 0; g < n; ++g) {
      const float diff = xd - mean[g];
      const float square = diff * diff;
      work[g] = work[g] - square * precision[g];
    }
  }
  for (int g = 0; g < n; ++g) out[g] = std::int32_t(work[g]);
}

// The best of scores[j], scores[j + 16], scores[j + 32], ... for each j < 16 (n a multiple of 16): 16 of the
// scores, so the N-th best of them is a lower bound of the N-th best of all.
constexpr int kStrides = 16;
__attribute__((target_clones("avx512f", "avx2", "default"))) void strided_best(const std::int32_t* scores, int n,
                                                                               std::int32_t* best) {
  for (int j = 0; j < kStrides; ++j) best[j] = scores[j];
  for (int g = kStrides; g < n; g += kStrides)
    for (int j = 0; j < kStrides; ++j) best[j] = std::max(best[j], scores[g + j]);
}

// flags[g] = 1 where scores[g] >= threshold, else 0: the candidates for the top N, found in a vector loop.
__attribute__((target_clones("avx512f", "avx2", "default"))) void at_least(const std::int32_t* scores, int n,
                                                                           std::int32_t threshold, std::uint8_t* flags) {
  for (int g = 0; g < n; ++g) flags[g] = scores[g] >= threshold;
}

}  // namespace

SenoneScorer::SenoneScorer(PtmModel model, std::vector<int> senone_codebook, int top_n, double log_base)
    : model_(std::move(model)), senone_codebook_(std::move(senone_codebook)), top_n_(top_n) {
  if (int(senone_codebook_.size()) != model_.senones)
    throw Error("acoustic model: the model definition has " + std::to_string(senone_codebook_.size()) +
                " senones, the mixture weights " + std::to_string(model_.senones));
  for (int cb : senone_codebook_)
    if (cb < 0 || cb >= model_.codebooks) throw Error("acoustic model: a senone has no codebook");
  if (top_n_ < 1 || top_n_ > model_.densities) throw Error("acoustic model: -topn out of range");
  // The 8-bit log-add table of ptm_mgau.c, from sphinxbase itself (the same roundings): entry d is what
  // adding a probability d units smaller adds to the larger one.
  logmath_t* table = logmath_init(log_base, kScoreShift, TRUE);
  if (!table || logmath_get_width(table) != 1) {
    if (table) logmath_free(table);
    throw Error("acoustic model: -logbase too small for the 8-bit score table");
  }
  for (int d = 0; d < int(log_add_.size()); ++d) log_add_[size_t(d)] = std::uint8_t(logmath_add(table, 0, -d));
  logmath_free(table);
  densities_.resize(size_t(model_.densities));
  scores_.resize(size_t(model_.densities));
  flags_.assign((size_t(model_.densities) + 7) / 8 * 8, 0);  // whole words; the padding stays 0
  top_.resize(size_t(model_.codebooks) * model_.stream_dims.size() * size_t(top_n_));
  evaluated_.assign(size_t(model_.codebooks), 0);
  kept_.resize(top_.size());
  reset();
}

void SenoneScorer::reset() {
  for (size_t i = 0; i < kept_.size(); ++i) kept_[i] = std::int32_t(i % size_t(top_n_));
}

// The top-N densities of each stream of codebook, as integers (truncated as PocketSphinx truncates them),
// best first. Found as ptm_mgau.c finds them, so that ties between Gaussians go the same way: the top N of
// the codebook's last evaluation re-sorted by their densities now (eval_topn), then every Gaussian at least
// as good as the N-th and not among them put in, ahead of those it equals (eval_cb).
void SenoneScorer::evaluate_codebook(int codebook, const float* const* feature) {
  const int n = model_.densities;
  for (int s = 0; s < stream_count(); ++s) {
    const size_t block = model_.block(codebook, s);
    const size_t index = (size_t(codebook) * size_t(stream_count()) + size_t(s)) * size_t(top_n_);
    log_densities(feature[s], model_.stream_dims[size_t(s)], model_.means.data() + block, model_.precisions.data() + block,
                  model_.log_norms.data() + index / size_t(top_n_) * size_t(n), n, densities_.data(), scores_.data());
    Top* top = &top_[index];
    std::int32_t* kept = &kept_[index];
    for (int i = 0; i < top_n_; ++i) {
      const Top entry{kept[i], scores_[size_t(kept[i])]};
      int j = i;
      for (; j > 0 && entry.score > top[j - 1].score; --j) top[j] = top[j - 1];
      top[j] = entry;
    }
    // Only Gaussians whose truncated density reaches the final N-th's can stay in (a truncated density below
    // it means the density is below it too), which is at least the N-th of those kept and the N-th of the
    // strided bests: the others are skipped, 8 at a time. (One that would have got in and been pushed out
    // again changes nothing: what it would have pushed out was no better.)
    std::int32_t threshold = top[top_n_ - 1].score;
    if (n % kStrides == 0 && top_n_ <= kStrides) {
      std::array<std::int32_t, kStrides> best;
      strided_best(scores_.data(), n, best.data());
      std::nth_element(best.begin(), best.begin() + (top_n_ - 1), best.end(), std::greater<>());
      threshold = std::max(threshold, best[size_t(top_n_ - 1)]);
    }
    at_least(scores_.data(), n, threshold, flags_.data());
    for (size_t word = 0; word < flags_.size() / 8; ++word) {
      std::uint64_t bits;
      std::memcpy(&bits, flags_.data() + word * 8, sizeof bits);
      for (; bits; bits &= bits - 1) {
        const int g = int(word * 8) + (std::countr_zero(bits) >> 3);
        if (densities_[size_t(g)] < float(top[top_n_ - 1].score)) continue;
        if (std::any_of(top, top + top_n_, [&](const Top& t) { return t.density == g; })) continue;
        const std::int32_t score = scores_[size_t(g)];
        int i = top_n_ - 1;
        for (; i > 0 && score >= top[i - 1].score; --i) top[i] = top[i - 1];
        top[i] = {g, score};
      }
    }
    for (int i = 0; i < top_n_; ++i) kept[i] = top[i].density;
  }
}

void SenoneScorer::score(const float* const* feature, std::span<const int> senones, std::int16_t* costs) {
  if (senones.empty()) return;
  if (++call_ == 0) std::fill(evaluated_.begin(), evaluated_.end(), 0), call_ = 1;
  active_.clear();
  for (int senone : senones) {
    const int cb = senone_codebook_[size_t(senone)];
    if (evaluated_[size_t(cb)] == call_) continue;
    evaluated_[size_t(cb)] = call_;
    active_.push_back(cb);
    evaluate_codebook(cb, feature);
  }
  // As ptm_mgau_codebook_norm: per stream, densities in score units below the best of the active codebooks,
  // clamped.
  const int streams = stream_count();
  for (int s = 0; s < streams; ++s) {
    std::int32_t norm = std::numeric_limits<std::int32_t>::min();
    for (int cb : active_)
      norm = std::max(norm, top_[(size_t(cb) * size_t(streams) + size_t(s)) * size_t(top_n_)].score >> kScoreShift);
    for (int cb : active_) {
      Top* top = &top_[(size_t(cb) * size_t(streams) + size_t(s)) * size_t(top_n_)];
      for (int k = 0; k < top_n_; ++k) top[k].score = std::min(norm - (top[k].score >> kScoreShift), kMaxDensityCost);
    }
  }
  // As ptm_mgau_senone_eval: per stream, the log-add over the top N of mixture weight plus density; summed.
  int best = std::numeric_limits<int>::max();
  totals_.resize(senones.size());
  for (size_t i = 0; i < senones.size(); ++i) {
    const int senone = senones[i];
    const int cb = senone_codebook_[size_t(senone)];
    int total = 0;
    for (int s = 0; s < streams; ++s) {
      const Top* top = &top_[(size_t(cb) * size_t(streams) + size_t(s)) * size_t(top_n_)];
      int stream_cost = model_.mixture_cost(s, top[0].density, senone) + top[0].score;
      for (int k = 1; k < top_n_; ++k) {
        const int cost = model_.mixture_cost(s, top[k].density, senone) + top[k].score;
        const int lower = std::min(stream_cost, cost);
        const int d = std::abs(stream_cost - cost);
        stream_cost = lower - (d < int(log_add_.size()) ? log_add_[size_t(d)] : 0);
      }
      total += stream_cost;
    }
    totals_[i] = total;
    best = std::min(best, total);
  }
  for (size_t i = 0; i < senones.size(); ++i) costs[senones[i]] = std::int16_t(totals_[i] - best);
}

}  // namespace vocalip::align
