#include "stream/stream_warnings.h"

#include <algorithm>
#include <chrono>
#include <utility>

#include "align/phone_posteriors.h"
#include "align/phone_recognition.h"
#include "align/recognition_confidence.h"

namespace vocalip {

StreamWarnings::StreamWarnings(AlignerOptions options) : options_(std::move(options)) {}

void StreamWarnings::check(std::vector<std::string>& out) {
  if (checked_) return;
  checked_ = true;
  if (heard_.samples.empty()) return;
  heard_.samples.resize(std::min(heard_.samples.size(), size_t(kStreamCheckSeconds * kAlignSampleRate)));  // however cut
  if (narrow_band(heard_)) out.push_back(kNarrowBandWarning);
  unsure_ = std::async(std::launch::async, [options = options_, audio = std::move(heard_)] {
    return recognition_unsure(audio, PhonePosteriorScorer(options).score(audio));
  });
  heard_.samples = {};
}

std::vector<std::string> StreamWarnings::collect(bool wait) {
  std::vector<std::string> out;
  if (!unsure_.valid() || (!wait && unsure_.wait_for(std::chrono::seconds(0)) != std::future_status::ready)) return out;
  if (unsure_.get()) out.push_back(kUnsureRecognitionWarning);
  return out;
}

std::vector<std::string> StreamWarnings::push(std::span<const std::int16_t> samples) {
  std::vector<std::string> out;
  if (!checked_) {
    for (std::int16_t v : samples) heard_.samples.push_back(float(v) / 32768.0f);
    if (heard_.duration() >= kStreamCheckSeconds) check(out);
  }
  for (std::string& w : collect(false)) out.push_back(std::move(w));
  return out;
}

std::vector<std::string> StreamWarnings::finish() {
  std::vector<std::string> out;
  check(out);
  for (std::string& w : collect(true)) out.push_back(std::move(w));
  return out;
}

}  // namespace vocalip
