#include "training/japanese_class_training.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"

namespace vocalip {
namespace {

// name, the phone it is written as, the Japanese phones in it.
struct ClassRow {
  const char* name;
  const char* phone;
  std::vector<std::string> members;
};

const std::vector<ClassRow>& class_rows() {
  static const std::vector<ClassRow> rows = {
      {"a", "a", {"a", "a:", "A"}},
      {"i", "i", {"i", "i:"}},
      {"u", "u", {"u", "u:"}},
      {"e", "e", {"e", "e:", "E"}},
      {"o", "o", {"o", "o:", "O"}},
      {"I", "I", {"I"}},
      {"U", "U", {"U"}},
      {"N", "N", {"N"}},
      {"cl", "cl", {"cl"}},
      {"sil", "sil", {"sil", "pau"}},
      {"m", "m", {"m", "my"}},
      {"b", "b", {"b", "by", "p", "py"}},
      {"f", "f", {"f", "v"}},
      {"w", "w", {"w"}},
      {"s", "s", {"s", "z"}},
      {"sh", "sh", {"sh", "j", "ch"}},
      {"t", "t", {"t", "d", "ts", "ty", "dy"}},
      {"n", "n", {"n", "ny"}},
      {"r", "r", {"r", "ry"}},
      {"y", "y", {"y"}},
      {"k", "k", {"k", "ky", "g", "gy"}},
      {"h", "h", {"h", "hy"}},
  };
  return rows;
}

}  // namespace

std::string japanese_phone_class(const std::string& phone) {
  for (const ClassRow& row : class_rows())
    if (std::find(row.members.begin(), row.members.end(), phone) != row.members.end()) return row.name;
  return "";
}

JapanesePhoneClasses japanese_class_layout(std::vector<std::string> inputs, int reach, int step, double floor) {
  JapanesePhoneClasses m;
  m.inputs = std::move(inputs);
  for (int t = -reach; t <= reach; t += step) m.taps.push_back(t);
  m.tap_frames = step;
  m.floor = floor;
  for (const ClassRow& row : class_rows()) m.names.push_back(row.name), m.phones.push_back(row.phone);
  return m;
}

std::vector<int> japanese_frame_classes(const FramePosteriors& posteriors, const Timeline& labels,
                                        const JapanesePhoneClasses& layout) {
  std::vector<int> out(posteriors.frames(), -1);
  size_t i = 0;
  for (size_t f = 0; f < out.size(); ++f) {
    const double t = posteriors.first_frame_time + double(f) * posteriors.frame_seconds;
    while (i < labels.segments.size() && labels.segments[i].end <= t) ++i;
    if (i == labels.segments.size()) break;
    if (labels.segments[i].start > t) continue;
    const std::string name = japanese_phone_class(labels.segments[i].phone);
    auto it = std::find(layout.names.begin(), layout.names.end(), name);
    if (it != layout.names.end()) out[f] = int(it - layout.names.begin());
  }
  return out;
}

JapaneseClassSums::JapaneseClassSums(JapanesePhoneClasses layout) : layout_(std::move(layout)) {
  const size_t k = layout_.names.size(), d = layout_.features() - 1;
  counts_.assign(k, 0), sums_.assign(k * d, 0), scatter_.assign(d * d, 0), transitions_.assign(k * k, 0);
}

void JapaneseClassSums::add(const FramePosteriors& posteriors, const Timeline& labels) {
  const size_t k = layout_.names.size(), width = layout_.features(), d = width - 1;
  const std::vector<double> x = japanese_class_features(posteriors, layout_);
  const std::vector<int> label = japanese_frame_classes(posteriors, labels, layout_);
  std::vector<double> kept;
  for (size_t f = 0; f < label.size(); ++f) {
    if (label[f] < 0) continue;
    const double* row = &x[f * width + 1];
    kept.insert(kept.end(), row, row + d);
    counts_[size_t(label[f])] += 1;
    for (size_t j = 0; j < d; ++j) sums_[size_t(label[f]) * d + j] += row[j];
  }
  const long n = long(kept.size() / d);
  total_ += double(n);
  Eigen::Map<const Eigen::MatrixXd> rows(kept.data(), long(d), n);  // one frame per column
  Eigen::Map<Eigen::MatrixXd>(scatter_.data(), long(d), long(d)).noalias() += rows * rows.transpose();
  // Transitions between the classes of the label sequence (a class repeated, as a long vowel's two vowels, is one).
  int previous = -1;
  for (const PhoneSegment& s : labels.segments) {
    auto it = std::find(layout_.names.begin(), layout_.names.end(), japanese_phone_class(s.phone));
    if (it == layout_.names.end()) continue;
    const int c = int(it - layout_.names.begin());
    if (previous >= 0 && previous != c) transitions_[size_t(previous) * k + size_t(c)] += 1;
    previous = c;
  }
}

JapanesePhoneClasses JapaneseClassSums::solve(double ridge) const {
  const size_t k = layout_.names.size(), d = layout_.features() - 1;
  Eigen::MatrixXd within = Eigen::Map<const Eigen::MatrixXd>(scatter_.data(), long(d), long(d));
  Eigen::MatrixXd means = Eigen::MatrixXd::Zero(long(d), long(k));
  for (size_t c = 0; c < k; ++c) {
    if (counts_[c] == 0) throw Error("no frame of Japanese phone class '" + layout_.names[c] + "' to learn from");
    for (size_t j = 0; j < d; ++j) means(long(j), long(c)) = sums_[c * d + j] / counts_[c];
    within.noalias() -= counts_[c] * means.col(long(c)) * means.col(long(c)).transpose();
  }
  within /= total_;
  within.diagonal().array() += ridge * within.diagonal().mean();
  const Eigen::LDLT<Eigen::MatrixXd> solver(within);
  const Eigen::MatrixXd w = solver.solve(means);  // Sigma^-1 mu_c per column
  JapanesePhoneClasses out = layout_;
  out.coefficients.assign(k, std::vector<double>(d + 1));
  for (size_t c = 0; c < k; ++c) {
    out.coefficients[c][0] = -0.5 * means.col(long(c)).dot(w.col(long(c)));
    for (size_t j = 0; j < d; ++j) out.coefficients[c][j + 1] = w(long(j), long(c));
  }
  out.transitions.assign(k * k, 0);
  for (size_t a = 0; a < k; ++a) {
    double row = 0;
    for (size_t b = 0; b < k; ++b) row += b == a ? 0 : transitions_[a * k + b] + 0.5;
    for (size_t b = 0; b < k; ++b)
      out.transitions[a * k + b] = b == a ? -INFINITY : std::log((transitions_[a * k + b] + 0.5) / row);
  }
  return out;
}

}  // namespace vocalip
