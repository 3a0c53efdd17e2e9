#pragma once
// The warnings of a stream without a transcript, as `animate AUDIO` judges a whole file: from the stream's first
// kStreamCheckSeconds, whether it is narrow band (telephone audio) and whether its sound is mostly not speech (music,
// noise: align/recognition_confidence.h), each given once when it has been heard (or at the end). The second check
// scores their phone posteriors once more, as `animate` does (about 0.03 s of CPU, once), on a thread of its own that
// loads its own scorer, so that no piece of the stream waits for it: the live posteriors of the first seconds hear
// loud noise as speech, where a whole recording's do not.
#include <cstdint>
#include <future>
#include <span>
#include <string>
#include <vector>

#include "align/aligner.h"
#include "audio/audio.h"

namespace vocalip {

inline constexpr double kStreamCheckSeconds = 3;

class StreamWarnings {
 public:
  explicit StreamWarnings(AlignerOptions options = {});  // going away, it waits for a check still running (std::async)

  // The stream's next samples (16 kHz mono); returns the warnings (one line each) that became known.
  std::vector<std::string> push(std::span<const std::int16_t> samples);
  // The audio has ended: every warning still to come (waits for the check).
  std::vector<std::string> finish();

 private:
  void check(std::vector<std::string>& out);
  std::vector<std::string> collect(bool wait);

  AlignerOptions options_;
  Audio heard_;  // the first kStreamCheckSeconds, while the checks wait for them
  bool checked_ = false;
  std::future<bool> unsure_;
};

}  // namespace vocalip
