#pragma once
// Private to align/: reading the files of a PocketSphinx phonetically tied (PTM) acoustic model, the Gaussian
// codebooks and the senones' mixture weights, into the layout SenoneScorer computes with. The values are
// prepared as PocketSphinx's ms_gauden.c and ptm_mgau.c prepare them (same roundings), so that the scores
// computed from them are PocketSphinx's.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/mapped_file.h"

namespace vocalip::align {

// An acoustic model file, mapped (read in place); throws Error (naming the variable that points at the model) if
// it is missing.
MappedFile read_model_file(const std::filesystem::path& dir, const char* name);

// Little-endian reader over a model file with bounds checks (the Debian model is little-endian, as x86).
class ModelFileReader {
 public:
  ModelFileReader(MappedFile file, std::string name) : file_(std::move(file)), bytes_(file_.bytes()), name_(std::move(name)) {}
  template <typename T>
  T take() {
    need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  std::string take_string();
  const char* take_bytes(size_t n) {
    need(n);
    pos_ += n;
    return bytes_.data() + pos_ - n;
  }
  void skip(size_t n) { take_bytes(n); }
  MappedFile release() && { return std::move(file_); }
  void align4() { pos_ = (pos_ + 3) / 4 * 4; }
  // Skips a sphinxtrain "s3" text header (up to "endhdr\n") and checks the byte-order word after it.
  void skip_s3_header();
  [[noreturn]] void fail() const;

 private:
  void need(size_t n) const {
    if (pos_ + n > bytes_.size()) fail();
  }
  MappedFile file_;
  std::string_view bytes_;
  std::string name_;
  size_t pos_ = 0;
};

struct PtmModel {
  int codebooks = 0;  // one per context-independent phone
  int densities = 0;  // Gaussians per codebook and stream
  int senones = 0;
  std::vector<int> stream_dims;    // feature stream lengths (feat.params -svspec)
  std::vector<int> stream_offset;  // first dimension of each stream among all of them
  int total_dims = 0;
  // Per codebook, per stream, per dimension: the densities' means, one after another (so a vector loop runs
  // over densities); likewise the precisions 1 / (2 variance) in log units (integers, as PocketSphinx
  // truncates them). Block of (codebook, stream) starts at (codebook * total_dims + stream_offset) * densities.
  std::vector<float> means;
  std::vector<float> precisions;
  // Per codebook, per stream, per density: log of the Gaussian's normalising factor, in log units.
  std::vector<float> log_norms;
  // Negated quantised log mixture weights (sendump), [stream][density][senone], in score units: the bytes
  // of the mapped file from mixture_costs on (not copied).
  MappedFile mixture_file;
  const std::uint8_t* mixture_costs = nullptr;

  size_t block(int codebook, int stream) const {
    return (size_t(codebook) * size_t(total_dims) + size_t(stream_offset[size_t(stream)])) * size_t(densities);
  }
  std::uint8_t mixture_cost(int stream, int density, int senone) const {
    return mixture_costs[(size_t(stream) * size_t(densities) + size_t(density)) * size_t(senones) + size_t(senone)];
  }
};

// Reads means, variances and sendump from dir. log_base is PocketSphinx's -logbase (the log units of the
// densities), variance_floor its -varfloor.
PtmModel read_ptm_model(const std::filesystem::path& dir, double log_base, float variance_floor);

}  // namespace vocalip::align
