#pragma once
// Forced alignment with PocketSphinx (pocketsphinx-en-us): audio + transcript -> phone timeline, with
// optional pauses between words detected, not assumed. Japanese phones align through their English
// acoustic phones (data/phones/ja.tsv). Long audio is split at pauses so the cost stays linear.
#include <filesystem>
#include <functional>
#include <memory>

#include "audio/audio.h"
#include "core/timeline.h"
#include "text/transcript.h"

namespace vocalip {

struct AlignerOptions {
  std::filesystem::path model_dir;  // empty: the pocketsphinx-en-us model (or $VOCALIP_POCKETSPHINX_MODEL)
};

// Called with the share of the audio done, in [0, 1].
using Progress = std::function<void(double)>;

class Aligner {
 public:
  explicit Aligner(const AlignerOptions& options = {});  // loads the acoustic model; throws Error
  ~Aligner();
  Aligner(Aligner&&) noexcept;
  Aligner& operator=(Aligner&&) noexcept;

  // Throws Error if the transcript cannot be aligned to the audio at all; a poor match is returned with
  // Timeline::low_confidence set.
  Timeline align(const Audio& audio, const Transcript& transcript, const Progress& progress = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vocalip
