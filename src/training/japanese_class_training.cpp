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

// English phone -> the Japanese phones it is heard as (two for a diphthong: its halves).
const std::map<std::string, std::vector<std::string>>& english_to_japanese() {
  static const std::map<std::string, std::vector<std::string>> table = {
      {"AA", {"a"}},    {"AE", {"a"}},      {"AH", {"a"}}, {"AO", {"o"}}, {"AW", {"a", "u"}}, {"AY", {"a", "i"}},
      {"EH", {"e"}},    {"EY", {"e", "i"}}, {"IH", {"i"}}, {"IY", {"i"}}, {"OW", {"o", "u"}}, {"OY", {"o", "i"}},
      {"UH", {"u"}},    {"UW", {"u"}},      {"B", {"b"}},  {"P", {"p"}},  {"M", {"m"}},       {"F", {"f"}},
      {"V", {"f"}},     {"W", {"w"}},       {"S", {"s"}},  {"Z", {"z"}},  {"SH", {"sh"}},     {"ZH", {"j"}},
      {"CH", {"ch"}},   {"JH", {"j"}},      {"T", {"t"}},  {"D", {"d"}},  {"N", {"n"}},       {"NG", {"N"}},
      {"L", {"r"}},     {"R", {"r"}},       {"Y", {"y"}},  {"K", {"k"}},  {"G", {"g"}},       {"HH", {"h"}},
      {"sil", {"sil"}},
  };
  return table;
}

}  // namespace

Timeline english_as_japanese(const Timeline& english) {
  Timeline out = english;
  out.language = Language::Japanese;
  out.segments.clear();
  for (const PhoneSegment& s : english.segments) {
    auto it = english_to_japanese().find(s.phone);
    if (it == english_to_japanese().end()) {
      out.segments.push_back(s);
      continue;
    }
    const double step = (s.end - s.start) / double(it->second.size());
    for (size_t i = 0; i < it->second.size(); ++i)
      out.segments.push_back({s.start + step * double(i), i + 1 == it->second.size() ? s.end : s.start + step * double(i + 1),
                              it->second[i], s.word});
  }
  return out;
}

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

void JapaneseClassSums::add(const FramePosteriors& posteriors, const Timeline& labels, double weight, bool phonotactics) {
  const size_t k = layout_.names.size(), width = layout_.features(), d = width - 1;
  const std::vector<double> x = japanese_class_features(posteriors, layout_);
  const std::vector<int> label = japanese_frame_classes(posteriors, labels, layout_);
  std::vector<double> kept;
  for (size_t f = 0; f < label.size(); ++f) {
    if (label[f] < 0) continue;
    const double* row = &x[f * width + 1];
    kept.insert(kept.end(), row, row + d);
    counts_[size_t(label[f])] += weight;
    for (size_t j = 0; j < d; ++j) sums_[size_t(label[f]) * d + j] += weight * row[j];
  }
  const long n = long(kept.size() / d);
  total_ += weight * double(n);
  Eigen::Map<const Eigen::MatrixXd> rows(kept.data(), long(d), n);  // one frame per column
  Eigen::Map<Eigen::MatrixXd>(scatter_.data(), long(d), long(d)).noalias() += weight * (rows * rows.transpose());
  if (!phonotactics) return;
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

std::vector<double> JapaneseClassSums::class_means() const {
  const size_t k = layout_.names.size(), d = layout_.features() - 1;
  std::vector<double> out(d * k, 0);
  for (size_t c = 0; c < k; ++c)
    for (size_t j = 0; j < d && counts_[c] > 0; ++j) out[c * d + j] = sums_[c * d + j] / counts_[c];
  return out;
}

std::vector<double> JapaneseClassSums::within_scatter() const {
  const long d = long(layout_.features() - 1), k = long(layout_.names.size());
  std::vector<double> out = scatter_, mean = class_means();
  Eigen::Map<Eigen::MatrixXd> within(out.data(), d, d);
  const Eigen::Map<const Eigen::MatrixXd> means(mean.data(), d, k);
  for (long c = 0; c < k; ++c) within.noalias() -= counts_[size_t(c)] * means.col(c) * means.col(c).transpose();
  return out;
}

JapanesePhoneClasses JapaneseClassSums::solve(double ridge, const JapaneseClassSums* spread) const {
  const size_t k = layout_.names.size(), d = layout_.features() - 1;
  for (size_t c = 0; c < k; ++c)
    if (counts_[c] == 0) throw Error("no frame of Japanese phone class '" + layout_.names[c] + "' to learn from");
  const std::vector<double> mean = class_means();
  const Eigen::Map<const Eigen::MatrixXd> means(mean.data(), long(d), long(k));
  std::vector<double> scatter = within_scatter();
  Eigen::Map<Eigen::MatrixXd> within(scatter.data(), long(d), long(d));
  double total = total_;
  if (spread) {
    const std::vector<double> spread_scatter = spread->within_scatter();
    within += Eigen::Map<const Eigen::MatrixXd>(spread_scatter.data(), long(d), long(d));
    total += spread->total_;
  }
  within /= total;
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
