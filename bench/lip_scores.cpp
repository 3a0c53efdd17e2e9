#include "lip_scores.h"

#include <cmath>

namespace vocalip::bench {
namespace {

class Pearson {
 public:
  void add(double x, double y) { n_ += 1, sx_ += x, sy_ += y, sxx_ += x * x, syy_ += y * y, sxy_ += x * y; }
  double r() const {
    const double cov = sxy_ - sx_ * sy_ / n_, vx = sxx_ - sx_ * sx_ / n_, vy = syy_ - sy_ * sy_ / n_;
    return vx > 0 && vy > 0 ? cov / std::sqrt(vx * vy) : std::nan("");
  }

 private:
  double n_ = 0, sx_ = 0, sy_ = 0, sxx_ = 0, syy_ = 0, sxy_ = 0;
};

std::vector<double> z_scored(const std::vector<double>& v) {
  double mean = 0, square = 0;
  for (double x : v) mean += x / static_cast<double>(v.size());
  for (double x : v) square += (x - mean) * (x - mean) / static_cast<double>(v.size());
  const double sd = square > 0 ? std::sqrt(square) : 1;
  std::vector<double> out;
  for (double x : v) out.push_back((x - mean) / sd);
  return out;
}

}  // namespace

double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  Pearson p;
  for (size_t i = 0; i < x.size(); ++i) p.add(x[i], y[i]);
  return p.r();
}

Samples pooled(const std::vector<const Samples*>& parts) {
  Samples out;
  auto append = [](std::vector<double>& to, const std::vector<double>& from) {
    const std::vector<double> z = z_scored(from);
    to.insert(to.end(), z.begin(), z.end());
  };
  for (const Samples* s : parts) {
    for (int m = 0; m < 2; ++m) append(out.height[m], s->height[m]), append(out.width[m], s->width[m]);
    append(out.true_height, s->true_height), append(out.true_width, s->true_width);
  }
  return out;
}

}  // namespace vocalip::bench
