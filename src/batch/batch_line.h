#pragma once
// One line of a batch: its content hash (for skipping unchanged lines) and the work of `vocalip animate` on it.
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "align/aligner.h"
#include "align/phone_posteriors.h"
#include "audio/audio.h"
#include "batch/manifest.h"
#include "export/animation.h"
#include "model/unit_model.h"
#include "text/english.h"
#include "text/japanese.h"

namespace vocalip {

// In every hash: a new version re-runs all lines. It has a revision of the outputs beside the release, since
// synthesis improves between releases; tests/batch_test.cpp pins it to a digest of `animate`'s output on the bundled
// example, so that a change to the output fails that test until the revision here is raised.
// 4: regressed closures weigh the height; 5: Japanese voice-only lips expected under the Japanese confusions; 6: consonants
// between vowels show spread and rounded lips (BlendOptions::consonant_targets); 7: English r rounds the lips, and the
// default model keeps 32 instances a key; 8: the mouth shuts 30 ms ahead of a p/b/m's middle (kClosureLeadSeconds); 9: a
// Gaussian per 0.1 s of a segment (BlendOptions::gaussian_spacing).
inline constexpr const char* kBatchVersion = "vocalip 0.1.0, outputs 9";

// What every worker shares: loaded once, only read afterwards.
class BatchResources {
 public:
  // The model's identity in hashes is a hash of its serialised bytes, so a retrained model re-runs every line.
  BatchResources(const UnitModel& model, double fps);

  const UnitModel& model() const { return model_; }
  const std::string& model_identity() const { return model_identity_; }
  double fps() const { return fps_; }
  const EnglishFrontEnd& english() const;
  // Loaded on first use: a batch without Japanese never loads the MeCab dictionary. Thread-safe.
  const JapaneseFrontEnd& japanese() const;
  // The text read by the front end of its language. Throws Error as the front ends do.
  Transcript transcript(const std::string& text, Language language) const;

 private:
  const UnitModel& model_;
  std::string model_identity_;
  double fps_;
  EnglishFrontEnd english_;
  mutable std::once_flag japanese_loaded_;
  mutable std::unique_ptr<JapaneseFrontEnd> japanese_;
};

// FNV-1a (64 bit) of everything the output depends on: the audio's bytes and path (rhubarb-json names it), the
// transcript, lang, format, output name, fps, model identity and kBatchVersion. Hex. Throws Error if the audio or
// text file cannot be read.
std::string line_content_hash(const BatchLine& line, const BatchResources& resources);

// A worker thread's own acoustic models (neither is thread-safe), each made on first need, so that text-only batches
// never load them.
struct LineWorker {
  std::unique_ptr<Aligner> aligner;
  std::unique_ptr<PhonePosteriorScorer> scorer;
};

// What `vocalip animate` makes of an utterance: audio (null: timing from the text alone) with its transcript (none:
// the phones recognised from the voice, in the language of lang), lang as --lang (en, ja, auto), at fps frames a
// second, with the worker's models. warning is set (one line) where `vocalip animate` warns: the audio matches the
// transcript poorly, or, without a transcript, it is narrow band or most of its sound is not heard as speech (both:
// joined by "; "). Throws Error with a one-line reason.
// progress: the share done, from 0 to 1 (it may throw to stop the work).
Animation animate_utterance(const Audio* audio, const std::optional<std::string>& transcript, const std::string& lang, double fps,
                            const BatchResources& resources, LineWorker& worker, std::string* warning = nullptr,
                            const Progress& progress = {});

// The output file's contents, exactly as `vocalip animate` writes them for the same inputs (animate_utterance, then
// the line's format).
std::string animate_line(const BatchLine& line, const BatchResources& resources, LineWorker& worker,
                         std::string* warning = nullptr);

// The sidecar that records the hash an output was made from: <output>.vocalip-hash.
std::filesystem::path hash_file_of(const std::filesystem::path& output);

}  // namespace vocalip
