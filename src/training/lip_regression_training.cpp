#include "training/lip_regression_training.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "phones/phone_set.h"

namespace vocalip {

LipRegression lip_regression_layout(std::vector<std::string> classes, int reach, int step, std::optional<int> ahead) {
  if (step < 1 || reach < 0) throw Error("internal: the lip regression's window needs a step of at least 1 frame");
  if (ahead && *ahead < -reach) throw Error("internal: the lip regression's window reaches ahead less than back");
  LipRegression layout;
  layout.classes = std::move(classes);
  if (ahead) {
    for (int tap = *ahead; tap >= -reach + step / 2; tap -= step) layout.taps.insert(layout.taps.begin(), tap);
  } else {
    for (int tap = -reach / step * step; tap <= reach; tap += step) layout.taps.push_back(tap);
  }
  layout.tap_frames = step;
  return layout;
}

LipRegressionSums::LipRegressionSums(LipRegression layout) : layout_(std::move(layout)) {
  const size_t n = layout_.features();
  gram_.assign(n * n, 0), cross_.assign(n * 3, 0);
}

void LipRegressionSums::add(const TrainingUtterance& u, const SpeakerModel& speaker, const FramePosteriors& posteriors) {
  if (posteriors.frames() == 0) return;
  double first = INFINITY, last = -INFINITY;
  for (const PhoneSegment& s : u.timeline.segments)
    if (s.phone != kPause) first = std::min(first, s.start), last = std::max(last, s.end);
  size_t segment = 0;  // the timeline's segment at the lip frame (the frames are in time order)
  const std::vector<double> features = regression_features(posteriors, layout_);
  const size_t n = layout_.features();
  const long frames = long(posteriors.frames());
  Eigen::Map<Eigen::MatrixXd> gram(gram_.data(), long(n), long(n)), cross(cross_.data(), long(n), 3);
  for (const LipFrame& f : u.lips.frames) {
    if (!f.valid) continue;
    const bool speech = f.time >= first - kRegressionSpeechMarginSeconds && f.time <= last + kRegressionSpeechMarginSeconds;
    while (segment + 1 < u.timeline.segments.size() && u.timeline.segments[segment].end <= f.time) ++segment;
    const bool bilabial = !u.timeline.segments.empty() && lip_group(u.timeline, segment) == "bilabial";
    const double y[3] = {speech ? (f.width / f.face_scale - speaker.neutral_width) / speaker.width_scale : 0,
                         speech ? (f.inner_height / f.face_scale - speaker.neutral_height) / speaker.height_scale : 0,
                         bilabial ? 1.0 : 0.0};
    const long frame = std::clamp(std::lround((f.time - posteriors.first_frame_time) / posteriors.frame_seconds), 0L, frames - 1);
    Eigen::Map<const Eigen::VectorXd> x(&features[size_t(frame) * n], long(n));
    gram.selfadjointView<Eigen::Lower>().rankUpdate(x);
    for (int k = 0; k < 3; ++k) cross.col(k) += y[k] * x;
    count_ += 1;
  }
}

LipRegressionSums& LipRegressionSums::operator+=(const LipRegressionSums& other) {
  if (other.layout_.features() != layout_.features()) throw Error("internal: lip regression sums of different layouts");
  count_ += other.count_;
  for (size_t i = 0; i < gram_.size(); ++i) gram_[i] += other.gram_[i];
  for (size_t i = 0; i < cross_.size(); ++i) cross_[i] += other.cross_[i];
  return *this;
}

LipRegression LipRegressionSums::solve(double ridge) const {
  if (count_ <= 0) throw Error("the lip regression has no frames to learn from");
  const long n = long(layout_.features());
  // The first feature is the constant 1, so gram's first column holds the feature sums: centring on the means
  // leaves the bias out of the penalty.
  Eigen::MatrixXd gram = Eigen::Map<const Eigen::MatrixXd>(gram_.data(), n, n).selfadjointView<Eigen::Lower>();
  const Eigen::MatrixXd cross = Eigen::Map<const Eigen::MatrixXd>(cross_.data(), n, 3);
  const Eigen::VectorXd mean_x = gram.col(0).tail(n - 1) / count_;
  const Eigen::Vector3d mean_y = cross.row(0).transpose() / count_;
  Eigen::MatrixXd centred = gram.bottomRightCorner(n - 1, n - 1) - count_ * mean_x * mean_x.transpose();
  centred.diagonal().array() += ridge * count_;
  const Eigen::MatrixXd centred_cross = cross.bottomRows(n - 1) - count_ * mean_x * mean_y.transpose();
  const Eigen::MatrixXd w = centred.ldlt().solve(centred_cross);
  LipRegression out = layout_;
  for (int k = 0; k < 3; ++k) {
    std::vector<double>& c = out.coefficients[size_t(k)];
    c.assign(size_t(n), 0);
    c[0] = mean_y[k] - mean_x.dot(w.col(k));
    for (long j = 1; j < n; ++j) c[size_t(j)] = w(j - 1, k);
  }
  return out;
}

}  // namespace vocalip
