#include "align/ptm_model_file.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>

#include "core/error.h"

namespace vocalip::align {
namespace {

// The Gaussian parameters of one file (means or variances), [codebook][stream][density][dimension], left in
// the file's bytes (read once, not copied: the model is loaded on every run).
struct GaussianFile {
  explicit GaussianFile(ModelFileReader reader) : in(std::move(reader)) {}
  ModelFileReader in;
  int codebooks = 0, streams = 0, densities = 0;
  std::vector<int> stream_dims;
  const char* data = nullptr;
  float value(size_t i) const {
    float v;
    std::memcpy(&v, data + i * sizeof(float), sizeof v);
    return v;
  }
};

// Sphinxtrain's s3 Gaussian file: header, byte-order word, the counts, the stream lengths, the number of
// floats to follow and the floats (then a checksum, not checked here).
GaussianFile read_gaussians(const std::filesystem::path& dir, const char* name) {
  GaussianFile file(ModelFileReader(read_model_file(dir, name), (dir / name).string()));
  auto& in = file.in;
  in.skip_s3_header();
  file.codebooks = in.take<std::int32_t>();
  file.streams = in.take<std::int32_t>();
  file.densities = in.take<std::int32_t>();
  if (file.codebooks <= 0 || file.codebooks > 256 || file.streams <= 0 || file.streams > 8 || file.densities <= 0 ||
      file.densities > 4096)
    in.fail();
  size_t per_density = 0;
  for (int s = 0; s < file.streams; ++s) {
    file.stream_dims.push_back(in.take<std::int32_t>());
    if (file.stream_dims.back() <= 0 || file.stream_dims.back() > 256) in.fail();
    per_density += size_t(file.stream_dims.back());
  }
  const size_t count = size_t(file.codebooks) * size_t(file.densities) * per_density;
  if (in.take<std::int32_t>() != std::int64_t(count)) in.fail();
  file.data = in.take_bytes(count * sizeof(float));
  return file;
}

// sendump (written by sphinxtrain's sendump tool, read by ptm_mgau.c's read_sendump): length-prefixed
// strings up to an empty one, the last of them saying the cluster count; with no clusters, the rows
// (densities) and columns (senones), then per stream, per density, one byte per senone.
void read_mixture_weights(const std::filesystem::path& dir, PtmModel& model) {
  ModelFileReader in(read_model_file(dir, "sendump"), (dir / "sendump").string());
  int clusters = 0;
  for (;;) {
    const auto length = in.take<std::int32_t>();
    if (length == 0) break;
    if (length < 0 || length > 999) in.fail();
    const std::string_view text(in.take_bytes(size_t(length)), size_t(length));
    if (text.starts_with("cluster_count ")) clusters = std::atoi(std::string(text.substr(14)).c_str());
  }
  if (clusters != 0) in.fail();  // the 4-bit clustered form is not used by pocketsphinx-en-us
  const int rows = in.take<std::int32_t>(), columns = in.take<std::int32_t>();
  if (rows != model.densities || columns <= 0) in.fail();
  model.senones = columns;
  const size_t count = model.stream_dims.size() * size_t(rows) * size_t(columns);
  // The bytes are mapped: they stay where they are as the file moves into the model.
  model.mixture_costs = reinterpret_cast<const std::uint8_t*>(in.take_bytes(count));
  model.mixture_file = std::move(in).release();
}

}  // namespace

MappedFile read_model_file(const std::filesystem::path& dir, const char* name) {
  const auto path = dir / name;
  auto file = MappedFile::open(path);
  if (file) return std::move(*file);
  std::error_code error;
  if (std::filesystem::exists(path, error)) throw Error("cannot read acoustic model file " + path.string());
  throw Error("acoustic model file " + path.string() +
              " is missing; install pocketsphinx-en-us or set VOCALIP_POCKETSPHINX_MODEL to the model directory");
}

std::string ModelFileReader::take_string() {
  const auto end = bytes_.find('\0', pos_);
  if (end == std::string_view::npos) fail();
  std::string text(bytes_.substr(pos_, end - pos_));
  pos_ = end + 1;
  return text;
}

void ModelFileReader::skip_s3_header() {
  const auto end = bytes_.find("endhdr\n", pos_);
  if (end == std::string_view::npos) fail();
  pos_ = end + 7;
  if (take<std::uint32_t>() != 0x11223344) fail();
}

void ModelFileReader::fail() const { throw Error("acoustic model file " + name_ + " is damaged or of an unknown format"); }

PtmModel read_ptm_model(const std::filesystem::path& dir, double log_base, float variance_floor) {
  PtmModel model;
  // As gauden_dist_precompute (ms_gauden.c): the variance floored; per dimension, the log normaliser
  // log(1 / sqrt(2 pi var)) and the precision 1 / (2 var) converted to log units and truncated to integers,
  // the normalisers summed in float.
  const double inv_log_base = 1.0 / std::log(log_base);
  {
    const GaussianFile variances = read_gaussians(dir, "variances");
    model.codebooks = variances.codebooks;
    model.densities = variances.densities;
    model.stream_dims = variances.stream_dims;
    for (int dims : model.stream_dims) model.stream_offset.push_back(std::exchange(model.total_dims, model.total_dims + dims));
    const size_t n = size_t(model.densities), streams = model.stream_dims.size();
    model.precisions.resize(size_t(model.codebooks) * size_t(model.total_dims) * n);
    model.log_norms.resize(size_t(model.codebooks) * streams * n);
    size_t source = 0;
    for (int cb = 0; cb < model.codebooks; ++cb)
      for (size_t s = 0; s < streams; ++s) {
        const size_t block = model.block(cb, int(s));
        const int dims = model.stream_dims[s];
        for (size_t g = 0; g < n; ++g) {
          float norm = 0;
          for (int d = 0; d < dims; ++d, ++source) {
            const float var = std::max(variances.value(source), variance_floor);
            norm += float(int(std::log(1.0 / std::sqrt(double(var) * 2.0 * M_PI)) * inv_log_base));
            model.precisions[block + size_t(d) * n + g] = float(int(1.0 / (double(var) * 2.0) * inv_log_base));
          }
          model.log_norms[(size_t(cb) * streams + s) * n + g] = norm;
        }
      }
  }
  const GaussianFile means = read_gaussians(dir, "means");
  if (means.codebooks != model.codebooks || means.densities != model.densities || means.stream_dims != model.stream_dims)
    throw Error("acoustic model in " + dir.string() + ": means and variances differ in shape");
  model.means.resize(model.precisions.size());
  const size_t n = size_t(model.densities);
  size_t source = 0;
  for (int cb = 0; cb < model.codebooks; ++cb)
    for (size_t s = 0; s < model.stream_dims.size(); ++s) {
      const size_t block = model.block(cb, int(s));
      for (size_t g = 0; g < n; ++g)
        for (int d = 0; d < model.stream_dims[s]; ++d) model.means[block + size_t(d) * n + g] = means.value(source++);
    }
  read_mixture_weights(dir, model);
  return model;
}

}  // namespace vocalip::align
