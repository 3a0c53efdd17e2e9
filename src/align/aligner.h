#pragma once
// Forced alignment with the pocketsphinx-en-us acoustic model: audio + transcript -> phone timeline.
//
// How: PocketSphinx computes features and senone scores; the aligner runs its own Viterbi search over a
// graph of the transcript's context-dependent phones (triphones across word boundaries too), where between
// any two words the path may go through a pause (silence model) or straight on; leading and trailing
// silence are optional too. So pauses are detected, not assumed. Japanese phones align through their
// English acoustic phones (data/phones/ja.tsv: ts = T S, cl = silence) and come back as one segment each.
//
// Output: segments of the transcript's phones (its phone set), word filled in, and "sil" for the detected
// pauses, contiguous from 0 to the audio's end. Boundaries are on the model's 10 ms frame grid, placed
// halfway between the centres of the analysis windows of the two frames they separate.
//
// Long audio: scored in stretches of at most 40 s cut at the quietest point, and searched with a beam
// (and a cap on the active band), so time and memory grow linearly with the length (about 0.02 x real
// time and 1 MB per minute beyond the audio itself).
#include <filesystem>
#include <functional>
#include <memory>

#include "audio/audio.h"
#include "core/timeline.h"
#include "text/transcript.h"

namespace vocalip {

struct AlignerOptions {
  // The acoustic model folder (with mdef), or the package folder holding it in en-us/. Empty:
  // $VOCALIP_POCKETSPHINX_MODEL, else the pocketsphinx-en-us package's.
  std::filesystem::path model_dir;
};

// The acoustic model folder the options name (resolving the default and the package folder); not checked.
std::filesystem::path acoustic_model_directory(const AlignerOptions& options);

// Called with the share of the audio done, in [0, 1].
using Progress = std::function<void(double)>;

class Aligner {
 public:
  explicit Aligner(const AlignerOptions& options = {});  // loads the acoustic model (~0.1 s); throws Error
  ~Aligner();
  Aligner(Aligner&&) noexcept;
  Aligner& operator=(Aligner&&) noexcept;

  // Audio at another rate than 16 kHz is resampled. Throws Error if the audio is empty or too short for the
  // transcript, if the transcript has no phones, or if no alignment fits at all (a transcript of other
  // words usually ends here); a poor match is returned with Timeline::low_confidence set (confidence: see
  // aligner.cpp). progress is called every 5 s of audio and at the end. Not thread-safe: one Aligner per thread.
  Timeline align(const Audio& audio, const Transcript& transcript, const Progress& progress = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vocalip
