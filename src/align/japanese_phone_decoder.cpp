#include "align/japanese_phone_decoder.h"

#include <algorithm>
#include <cmath>

#include "phones/phone_set.h"

namespace vocalip {

namespace {
constexpr unsigned char kStay = 0, kAdvance = 1, kEnter = 2;
}

JapanesePhoneSearch::JapanesePhoneSearch(const JapanesePhoneClasses& model, const JapaneseDecoderOptions& options)
    : classes_(model.names.size()),
      states_(size_t(std::max(1, options.minimum_frames))),
      enter_(classes_ * classes_),
      bonus_(classes_, 0.0),
      scale_(options.score_scale),
      entry_cost_(options.entry_cost),
      cost_(classes_ * states_, INFINITY),
      next_(classes_ * states_) {
  for (size_t a = 0; a < classes_; ++a)
    for (size_t b = 0; b < classes_; ++b)
      enter_[a * classes_ + b] =
          a == b ? INFINITY : options.entry_cost - options.language_weight * model.transitions[a * classes_ + b];
  for (size_t c = 0; c < classes_; ++c) {
    const PhoneInfo* info = phone_set(Language::Japanese).find(model.phones[c]);
    if (info && info->group == "bilabial")
      bonus_[c] = model.phones[c].starts_with("m") ? options.m_bonus : options.bilabial_bonus;
  }
}

void JapanesePhoneSearch::advance(const double* scores) {
  const size_t S = states_, C = classes_;
  how_.resize(how_.size() + C * S, kStay);
  left_.resize(left_.size() + C, 0);
  unsigned char* how = &how_[how_.size() - C * S];
  unsigned char* left = &left_[left_.size() - C];
  for (size_t b = 0; b < C; ++b) {
    const double e = -scale_ * scores[b] - bonus_[b];
    if (frames_ == 0) {
      cost_[b * S] = entry_cost_ + e;
      continue;
    }
    double best = INFINITY;
    size_t from = 0;
    for (size_t a = 0; a < C; ++a) {
      const double c = cost_[a * S + S - 1] + enter_[a * C + b];
      if (c < best) best = c, from = a;
    }
    for (size_t s = 0; s < S; ++s) {
      const size_t i = b * S + s;
      double v = s == S - 1 ? cost_[i] : INFINITY;
      unsigned char h = kStay;
      if (s > 0 && cost_[i - 1] < v) v = cost_[i - 1], h = kAdvance;
      if (s == 0 && best < v) v = best, h = kEnter;
      next_[i] = v + e;
      how[i] = h;
    }
    left[b] = (unsigned char)from;
  }
  if (frames_ > 0) std::swap(cost_, next_);
  ++frames_;
}

std::vector<size_t> JapanesePhoneSearch::best_path(size_t from, bool ended) const {
  from = std::max(from, first_kept_);
  if (from >= frames_) return {};
  const size_t S = states_, C = classes_;
  // The best state at the last frame; before the end, a class not yet through its chain is as good as one that is.
  size_t best = S - 1;
  for (size_t i = 0; i < C * S; ++i)
    if ((!ended || i % S == S - 1) && cost_[i] < cost_[best]) best = i;
  size_t c = best / S, s = best % S;
  std::vector<size_t> out(frames_ - from);
  for (size_t f = frames_; f-- > from;) {
    out[f - from] = c;
    if (f == 0) break;
    const size_t k = f - first_kept_;
    const unsigned char h = how_[k * C * S + c * S + s];
    if (h == kAdvance)
      --s;
    else if (h == kEnter)
      c = left_[k * C + c], s = S - 1;
  }
  return out;
}

void JapanesePhoneSearch::forget_before(size_t frame) {
  frame = std::min(frame, frames_);
  if (frame <= first_kept_) return;
  const size_t drop = frame - first_kept_;
  how_.erase(how_.begin(), how_.begin() + long(drop * classes_ * states_));
  left_.erase(left_.begin(), left_.begin() + long(drop * classes_));
  first_kept_ = frame;
}

std::vector<PhoneSegment> japanese_segments(const std::vector<size_t>& labels, size_t first, double first_frame_time,
                                            double frame_seconds, const JapanesePhoneClasses& model) {
  std::vector<PhoneSegment> out;
  for (size_t i = 0; i < labels.size(); ++i) {
    const size_t f = first + i;
    const std::string& phone = model.phones[labels[i]];
    if (!out.empty() && out.back().phone == phone) continue;
    const double start = f == 0 ? 0 : first_frame_time + (double(f) - 0.5) * frame_seconds;
    if (!out.empty()) out.back().end = start;
    out.push_back({start, start, phone, ""});
  }
  return out;
}

Timeline decode_japanese_phones(const FramePosteriors& posteriors, double duration, const JapanesePhoneClasses& model,
                                const JapaneseDecoderOptions& options) {
  Timeline out;
  out.recognised = true;
  out.language = Language::Japanese;
  const size_t frames = posteriors.frames(), classes = model.names.size();
  if (frames == 0) {
    out.segments.push_back({0, duration, kPause, ""});
    return out;
  }
  const std::vector<double> scores = japanese_class_scores(posteriors, model);
  JapanesePhoneSearch search(model, options);
  for (size_t f = 0; f < frames; ++f) search.advance(&scores[f * classes]);
  for (PhoneSegment& s :
       japanese_segments(search.best_path(0, true), 0, posteriors.first_frame_time, posteriors.frame_seconds, model))
    if (s.start < duration) out.segments.push_back(s);
  for (size_t i = 0; i + 1 < out.segments.size(); ++i) out.segments[i].end = out.segments[i + 1].start;
  out.segments.back().end = duration;
  // A bilabial with pauses (or the recording's ends) on both sides is a closed mouth at rest: one pause. The bonus
  // finds such ones in the odd last frames of a recording's padded end (measured on quiet noise).
  std::vector<PhoneSegment> merged;
  for (size_t i = 0; i < out.segments.size(); ++i) {
    PhoneSegment s = out.segments[i];
    const PhoneInfo* info = phone_set(Language::Japanese).find(s.phone);
    const bool pause_before = i == 0 || out.segments[i - 1].phone == kPause;
    const bool pause_after = i + 1 == out.segments.size() || out.segments[i + 1].phone == kPause;
    if (info && info->group == "bilabial" && pause_before && pause_after) s.phone = kPause;
    if (!merged.empty() && merged.back().phone == s.phone)
      merged.back().end = s.end;
    else
      merged.push_back(s);
  }
  out.segments = std::move(merged);
  return out;
}

}  // namespace vocalip
