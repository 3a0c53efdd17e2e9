#pragma once
// A symmetric banded matrix and its Cholesky solve: the normal equations of the blend-weight fit, whose
// Jacobian is banded because each Gaussian only reaches a few neighbouring segments. O(n * band^2).
#include <cstddef>
#include <vector>

namespace vocalip {

class SymmetricBandMatrix {
 public:
  SymmetricBandMatrix(size_t size, size_t band) : size_(size), band_(band), data_(size * (band + 1), 0.0) {}
  size_t size() const { return size_; }
  // All zero, with a new band (keeping the storage where it is large enough).
  void set_zero(size_t band) {
    band_ = band;
    data_.assign(size_ * (band + 1), 0.0);
  }
  size_t band() const { return band_; }
  // Lower triangle: requires column <= row <= column + band.
  double& at(size_t row, size_t column) { return data_[row * (band_ + 1) + (row - column)]; }
  double at(size_t row, size_t column) const { return data_[row * (band_ + 1) + (row - column)]; }

 private:
  size_t size_, band_;
  std::vector<double> data_;
};

// Solves A x = rhs in place: rhs becomes x and the matrix its Cholesky factor. Returns false, leaving both
// unspecified, if A is not positive definite.
bool cholesky_solve(SymmetricBandMatrix& matrix, std::vector<double>& rhs);

}  // namespace vocalip
