#include "synth/band_matrix.h"

#include <algorithm>
#include <cmath>

namespace vocalip {

bool cholesky_solve(SymmetricBandMatrix& m, std::vector<double>& rhs) {
  const size_t n = m.size(), band = m.band();
  std::vector<double> inverse(n);  // 1 / L(j, j): a multiply per element instead of a division
  // Factor in place: m becomes L with A = L L^T, same band.
  for (size_t i = 0; i < n; ++i) {
    const size_t first = i > band ? i - band : 0;
    for (size_t j = first; j <= i; ++j) {
      double sum = m.at(i, j);
      for (size_t k = std::max(first, j > band ? j - band : 0); k < j; ++k) sum -= m.at(i, k) * m.at(j, k);
      if (i == j) {
        if (!(sum > 0)) return false;
        m.at(i, i) = std::sqrt(sum);
        inverse[i] = 1 / m.at(i, i);
      } else {
        m.at(i, j) = sum * inverse[j];
      }
    }
  }
  for (size_t i = 0; i < n; ++i) {  // L y = rhs
    const size_t first = i > band ? i - band : 0;
    for (size_t k = first; k < i; ++k) rhs[i] -= m.at(i, k) * rhs[k];
    rhs[i] *= inverse[i];
  }
  for (size_t i = n; i-- > 0;) {  // L^T x = y
    for (size_t k = i + 1; k <= std::min(n - 1, i + band); ++k) rhs[i] -= m.at(k, i) * rhs[k];
    rhs[i] *= inverse[i];
  }
  return true;
}

}  // namespace vocalip
