#include "batch/batch_line.h"

#include <cstdint>
#include <cstdio>
#include <fstream>

#include "align/phone_posteriors.h"
#include "align/voice_only_phones.h"
#include "audio/audio.h"
#include "core/error.h"
#include "core/input_limits.h"
#include "export/exporter.h"
#include "model/model_file.h"
#include "synth/synthesize.h"
#include "timing/text_timing.h"

namespace vocalip {
namespace {

class Fnv1a {
 public:
  void add(std::string_view bytes) {
    for (unsigned char c : bytes) hash_ = (hash_ ^ c) * 0x100000001b3ull;
  }
  // Length first, so that ("ab", "c") and ("a", "bc") differ.
  void add_field(std::string_view bytes) {
    add(std::to_string(bytes.size()) + ":");
    add(bytes);
  }
  // The same as add_field of the file's bytes, read block by block: a long recording is never held whole.
  void add_file_field(const std::filesystem::path& path, const char* what) {
    std::ifstream in(path, std::ios::binary);
    std::error_code error;
    const auto size = std::filesystem::file_size(path, error);
    if (!in || error) throw Error("cannot read " + std::string(what) + " '" + path.string() + "'; check the path");
    add(std::to_string(size) + ":");
    char block[65536];
    while (in.read(block, sizeof block) || in.gcount() > 0) add(std::string_view(block, size_t(in.gcount())));
    if (in.bad()) throw Error("cannot read " + std::string(what) + " '" + path.string() + "' (read error)");
  }
  std::string hex() const {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash_));
    return text;
  }

 private:
  uint64_t hash_ = 0xcbf29ce484222325ull;
};

std::string line_text(const BatchLine& line) {
  return line.text_file.empty() ? line.text : limits::read_limited_file(line.text_file, limits::kTranscriptBytes, "text file");
}

}  // namespace

BatchResources::BatchResources(const UnitModel& model, double fps) : model_(model), fps_(fps) {
  Fnv1a hash;
  hash.add(serialize_model(model));
  model_identity_ = hash.hex();
}

const EnglishFrontEnd& BatchResources::english() const { return english_; }

const JapaneseFrontEnd& BatchResources::japanese() const {
  std::call_once(japanese_loaded_, [this] { japanese_ = std::make_unique<JapaneseFrontEnd>(); });
  return *japanese_;
}

Transcript BatchResources::transcript(const std::string& text, Language language) const {
  return language == Language::Japanese ? japanese().read(text) : english().read(text);
}

namespace {
// posteriors: of English audio (synth/lip_regression.h), else null.
Animation animation_of(Timeline timeline, double duration, double fps, const BatchResources& resources,
                       const FramePosteriors* posteriors = nullptr) {
  SynthesisOptions synthesis;
  synthesis.fps = fps;
  synthesis.posteriors = posteriors;
  SynthesisResult result = synthesize(timeline, resources.model(), synthesis);
  return {std::move(timeline), std::move(result.weights), std::move(result.lip), duration};
}
}  // namespace

std::string line_content_hash(const BatchLine& line, const BatchResources& resources) {
  Fnv1a hash;
  hash.add_field(kBatchVersion);
  hash.add_field(resources.model_identity());
  hash.add_field(std::to_string(resources.fps()));
  hash.add_field(line.audio.empty() ? "" : std::filesystem::absolute(line.audio).string());
  if (line.audio.empty())
    hash.add_field("");
  else
    hash.add_file_field(line.audio, "audio file");
  hash.add_field(line_text(line));
  hash.add_field(line.lang);
  hash.add_field(line.format);
  hash.add_field(line.output.string());
  return hash.hex();
}

Animation animate_utterance(const Audio* audio, const std::optional<std::string>& transcript_text, const std::string& lang,
                            double fps, const BatchResources& resources, LineWorker& worker, std::string* warning,
                            const Progress& progress) {
  // Each stage's share of the whole: on one core alignment takes about 0.005 of real time, the posteriors 0.008.
  auto part = [&progress](double from, double to) -> Progress {
    if (!progress) return {};
    return [&progress, from, to](double done) { progress(from + (to - from) * done); };
  };
  auto scorer = [&worker](Language language) {  // English audio's posteriors, with or without a transcript
    if (language == Language::English && !worker.scorer) worker.scorer = std::make_unique<PhonePosteriorScorer>();
    return worker.scorer.get();
  };
  if (audio && !transcript_text) {
    // Without text there is no script to tell the language by: auto recognises English phones.
    const Language language = choose_language(lang, "");
    VoiceOnlyPhones phones =
        voice_only_phones(*audio, language, true, part(0, 0.95), scorer(language));  // as `vocalip animate AUDIO`
    for (const std::string& w : phones.warnings)
      if (warning) *warning += (warning->empty() ? "" : "; ") + w;
    return animation_of(std::move(phones.timeline), audio->duration(), fps, resources,
                        phones.posteriors ? &*phones.posteriors : nullptr);
  }
  if (!transcript_text) throw Error("nothing to animate: give audio, a transcript, or both");
  const std::string& text = *transcript_text;
  const Language language = choose_language(lang, text);
  const Transcript transcript = resources.transcript(text, language);
  if (!audio) {
    Timeline timeline = timeline_from_text(text, transcript);
    const double duration = timeline.segments.back().end;
    return animation_of(std::move(timeline), duration, fps, resources);
  }
  if (!worker.aligner) worker.aligner = std::make_unique<Aligner>();
  const bool english = language == Language::English;
  Timeline timeline = worker.aligner->align(*audio, transcript, part(0, english ? 0.35 : 0.95));
  // As `vocalip animate AUDIO --text ...`: English audio's posteriors give the voice's share of the lips.
  std::optional<FramePosteriors> posteriors = transcript_lip_posteriors(*audio, language, scorer(language), part(0.35, 0.95));
  if (warning && timeline.low_confidence) *warning = "the audio matches the transcript poorly";
  return animation_of(std::move(timeline), audio->duration(), fps, resources, posteriors ? &*posteriors : nullptr);
}

std::string animate_line(const BatchLine& line, const BatchResources& resources, LineWorker& worker, std::string* warning) {
  ExportFormat format = export_format_for(line.output, line.format);
  ExportOptions export_options;
  if (!line.audio.empty()) export_options.sound_file = std::filesystem::absolute(line.audio).string();
  // A text file is a transcript even when it is empty (the front end refuses it): only a line without one is voice only.
  std::optional<std::string> text;
  if (!line.text.empty() || !line.text_file.empty()) text = line_text(line);
  std::optional<Audio> audio;
  if (!line.audio.empty()) audio = load_audio(line.audio);
  return export_bytes(animate_utterance(audio ? &*audio : nullptr, text, line.lang, resources.fps(), resources, worker, warning),
                      format, export_options);
}

std::filesystem::path hash_file_of(const std::filesystem::path& output) {
  return std::filesystem::path(output.string() + ".vocalip-hash");
}

}  // namespace vocalip
