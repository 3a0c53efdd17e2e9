#include "model/vocalic_units.h"

#include <algorithm>

#include "phones/phone_set.h"

namespace vocalip {
namespace {

enum class LipKind { Vowel, Consonant, Pause };

struct LipSegment {
  double start = 0, end = 0;
  LipKind kind = LipKind::Pause;
  std::string group;  // consonant group, or the vowel target
  size_t segment = 0;
  int part = 0;
};

std::vector<LipSegment> lip_segments(const Timeline& timeline) {
  const PhoneSet& set = phone_set(timeline.language);
  std::vector<LipSegment> out;
  for (size_t i = 0; i < timeline.segments.size(); ++i) {
    const PhoneSegment& s = timeline.segments[i];
    const PhoneInfo& info = set.at(s.phone);
    if (info.kind == PhoneKind::Vowel) {
      const double piece = (s.end - s.start) / static_cast<double>(info.targets.size());
      for (size_t k = 0; k < info.targets.size(); ++k) {
        double start = s.start + piece * static_cast<double>(k);
        double end = k + 1 == info.targets.size() ? s.end : start + piece;
        out.push_back({start, end, LipKind::Vowel, info.targets[k], i, static_cast<int>(k)});
      }
    } else {
      std::string group = lip_group(timeline, i);
      LipKind kind = group == kPause ? LipKind::Pause : LipKind::Consonant;
      out.push_back({s.start, s.end, kind, group, i, 0});
    }
  }
  return out;
}

struct Context {
  std::string name;
  double edge = 0;  // the far end of the context span (start for a left context, end for a right one)
};

// The context on one side of vowel v: step = -1 looks left, +1 right.
Context context_of(const std::vector<LipSegment>& segs, size_t v, int step) {
  const double vowel_edge = step < 0 ? segs[v].start : segs[v].end;
  auto at = [&](long k) -> const LipSegment* {
    return k < 0 || k >= static_cast<long>(segs.size()) ? nullptr : &segs[static_cast<size_t>(k)];
  };
  long k = static_cast<long>(v) + step;
  const LipSegment* next = at(k);
  if (!next) return {kPause, vowel_edge};
  if (next->kind == LipKind::Vowel) return {kVowelContext, (next->start + next->end) / 2};
  if (next->kind == LipKind::Pause) {
    double far = step < 0 ? std::max(next->start, vowel_edge - kPauseContextSeconds)
                          : std::min(next->end, vowel_edge + kPauseContextSeconds);
    return {kPause, far};
  }
  std::string best;
  double far = vowel_edge;
  for (const LipSegment* c = next; c && c->kind == LipKind::Consonant; k += step, c = at(k)) {
    if (best.empty() || context_rank(c->group) < context_rank(best)) best = c->group;
    far = step < 0 ? c->start : c->end;
  }
  return {best, far};
}

}  // namespace

int context_rank(const std::string& context) {
  auto it = std::find(kLipDominance.begin(), kLipDominance.end(), context);
  if (it != kLipDominance.end()) return static_cast<int>(it - kLipDominance.begin());
  return static_cast<int>(kLipDominance.size()) + (context == kPause ? 0 : 1);
}

std::vector<VocalicSpan> vocalic_spans(const Timeline& timeline) {
  const auto segs = lip_segments(timeline);
  std::vector<VocalicSpan> spans;
  for (size_t v = 0; v < segs.size(); ++v) {
    if (segs[v].kind != LipKind::Vowel) continue;
    Context left = context_of(segs, v, -1), right = context_of(segs, v, +1);
    VocalicSpan span;
    span.segment = segs[v].segment;
    span.part = segs[v].part;
    span.phone = timeline.segments[span.segment].phone;
    span.target = segs[v].group;
    span.left = left.name;
    span.right = right.name;
    span.bounds = {left.edge, segs[v].start, segs[v].end, right.edge};
    spans.push_back(std::move(span));
  }
  return spans;
}

}  // namespace vocalip
