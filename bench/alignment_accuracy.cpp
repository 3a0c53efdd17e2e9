// Accuracy and speed of forced alignment on real speech (see bench/run_alignment_accuracy.sh).
//
// Accuracy: phone boundaries of the aligner against reference labels: emuR-ae-andosl (hand-labelled,
// Australian English) and CMU ARCTIC a0009 (HTS labels, themselves automatic). Reference labels are mapped
// to ARPAbet with bench/data/*_to_arpabet.tsv. How boundaries are matched: the reference phone sequence and
// the aligner's (pauses included, as "sil") are aligned by edit distance, where a reference phone matches
// an aligned phone if the table allows that ARPAbet phone for it. A reference boundary is scored when the
// phones on both of its sides matched, one to one, two consecutive aligned segments: then the aligner's
// boundary between those two segments is the one that corresponds. Boundaries next to a phone the two sides
// disagree on (a dialect vowel, an elided or inserted phone, a pause only one side has) are not scored; the
// table says how many were.
//
// Japanese: Open JTalk speaks the texts of ../shared/data/ja-speech (the transcripts only, not their
// audio) and our own sentences (bench/data/ja_sentences.txt, the set the Japanese acoustic phones of
// data/phones/ja.tsv are tuned on); the wav is aligned with the Japanese front end's transcript and scored
// against Open JTalk's labels, which are exact. The labels are first laid onto the transcript's phones
// (timeline_from_open_jtalk_labels: Open JTalk's "o o" is our "o:"), then matched as above. A reference
// boundary the labels do not have (around a phone only the transcript has, whose time is a guess) is not
// scored. A text whose synthesis broke down (see kLongestOpenJTalkPhone) is left out, with a note. The real
// sample julius-segkit-sample-ja has no reference timing: its aligned phones are printed.
//
// Confidence: Timeline::confidence and low_confidence for every utterance with its own transcript and with
// the next utterance's.
//
// Speed: the real-time factor (processing time / audio duration) of alignment on the LibriVox speech of
// pocketsphinx-testdata, model loading counted separately; optionally (--long-minutes N) a long input made
// by repeating that speech and its transcript, with time and peak memory.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "align/aligner.h"
#include "audio/audio.h"
#include "core/error.h"
#include "core/tsv.h"
#include "labels/labels.h"
#include "text/english.h"
#include "text/japanese.h"
#include "timing/japanese_timing.h"
#include "timing/open_jtalk.h"

namespace fs = std::filesystem;
using namespace vocalip;

namespace {

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + path.string());
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// ---- Reference labels -------------------------------------------------------------------------------

struct ReferencePhone {
  double start = 0, end = 0;
  std::string label;                 // as in the reference (after joining multi-label phones)
  std::vector<std::string> accepts;  // aligned phones (ARPAbet, Japanese or "sil") it matches; empty: never scored
  bool end_known = true;             // false: the reference's time for the end is a guess (not scored)
};

class LabelMap {
 public:
  // identity: labels not in the table map to themselves in upper case (ARCTIC's phones are ARPAbet).
  LabelMap(const fs::path& table, bool identity) : identity_(identity) {
    for (const auto& row : parse_tsv(read_text(table))) {
      if (row.fields.size() != 2) throw Error(table.string() + " line " + std::to_string(row.line) + ": expected label<TAB>arpabet");
      rules_.push_back({split_words(row.fields[0]), split_words(row.fields[1])});
    }
    // Longest label sequences first, so "t S" wins over "t".
    std::stable_sort(rules_.begin(), rules_.end(), [](auto& a, auto& b) { return a.labels.size() > b.labels.size(); });
  }

  std::vector<ReferencePhone> apply(const std::vector<LabelInterval>& intervals, const std::string& source) const {
    std::vector<ReferencePhone> phones;
    for (size_t i = 0; i < intervals.size();) {
      const Rule* rule = match(intervals, i);
      if (!rule && !identity_) throw Error(source + ": label '" + intervals[i].label + "' is not in the mapping table");
      const size_t n = rule ? rule->labels.size() : 1;
      ReferencePhone phone{intervals[i].start, intervals[i + n - 1].end, intervals[i].label, {}};
      for (size_t k = 1; k < n; ++k) phone.label += " " + intervals[i + k].label;
      if (rule && rule->arpabet == std::vector<std::string>{"+"}) {
        if (phones.empty()) throw Error(source + ": '" + intervals[i].label + "' continues nothing");
        phones.back().end = phone.end;
        phones.back().label += " " + phone.label;
      } else {
        if (!rule) phone.accepts = {upper(intervals[i].label)};
        else if (rule->arpabet != std::vector<std::string>{"?"}) phone.accepts = rule->arpabet;
        phones.push_back(phone);
      }
      i += n;
    }
    return phones;
  }

 private:
  struct Rule {
    std::vector<std::string> labels, arpabet;
  };
  const Rule* match(const std::vector<LabelInterval>& intervals, size_t i) const {
    for (const Rule& rule : rules_) {
      if (i + rule.labels.size() > intervals.size()) continue;
      bool same = true;
      for (size_t k = 0; k < rule.labels.size() && same; ++k) same = intervals[i + k].label == rule.labels[k];
      if (same) return &rule;
    }
    return nullptr;
  }
  static std::string upper(std::string s) {
    for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
    return s;
  }
  std::vector<Rule> rules_;
  bool identity_;
};

// ESPS/xlabel files of the EMU database: a header up to "#", then "time colour label" lines where time is
// the END of the segment (the first segment starts at 0); lines end in CR LF. The stretch after the last label is silence.
std::vector<LabelInterval> read_esps_lab(const fs::path& path, double duration) {
  std::istringstream in(read_text(path));
  std::string line;
  while (std::getline(in, line) && line.substr(0, line.find_last_not_of("\r") + 1) != "#") {}
  std::vector<LabelInterval> intervals;
  double start = 0, end = 0;
  std::string colour, label;
  while (in >> end >> colour >> label) {
    intervals.push_back({start, end, label});
    start = end;
  }
  if (duration - start > 0.010) intervals.push_back({start, duration, "H#"});
  return intervals;
}

// ---- Boundary matching --------------------------------------------------------------------------------

struct BoundaryErrors {
  std::vector<double> errors;  // seconds, aligned less reference
  size_t reference_boundaries = 0;
  void add(const BoundaryErrors& other) {
    errors.insert(errors.end(), other.errors.begin(), other.errors.end());
    reference_boundaries += other.reference_boundaries;
  }
};

bool accepts(const ReferencePhone& reference, const PhoneSegment& aligned) {
  return std::find(reference.accepts.begin(), reference.accepts.end(), aligned.phone) != reference.accepts.end();
}

// Edit-distance alignment of the two phone sequences; returns, per reference phone, the index of the
// aligned segment it matched (accepts() true), or -1.
std::vector<int> match_phones(const std::vector<ReferencePhone>& reference, const std::vector<PhoneSegment>& aligned) {
  const size_t R = reference.size(), A = aligned.size();
  std::vector<std::vector<int>> cost(R + 1, std::vector<int>(A + 1));
  for (size_t r = 0; r <= R; ++r) cost[r][0] = int(r);
  for (size_t a = 0; a <= A; ++a) cost[0][a] = int(a);
  for (size_t r = 1; r <= R; ++r)
    for (size_t a = 1; a <= A; ++a)
      cost[r][a] = std::min({cost[r - 1][a - 1] + (accepts(reference[r - 1], aligned[a - 1]) ? 0 : 1),
                             cost[r - 1][a] + 1, cost[r][a - 1] + 1});
  std::vector<int> matched(R, -1);
  for (size_t r = R, a = A; r > 0 && a > 0;) {
    const bool same = accepts(reference[r - 1], aligned[a - 1]);
    if (cost[r][a] == cost[r - 1][a - 1] + (same ? 0 : 1)) {
      if (same) matched[r - 1] = int(a - 1);
      --r, --a;
    } else if (cost[r][a] == cost[r - 1][a] + 1) {
      --r;
    } else {
      --a;
    }
  }
  return matched;
}

BoundaryErrors score_boundaries(const std::vector<ReferencePhone>& reference, const Timeline& timeline,
                                const std::string& name, bool verbose) {
  const std::vector<int> matched = match_phones(reference, timeline.segments);
  BoundaryErrors result;
  result.reference_boundaries = reference.size() - 1;
  for (size_t r = 0; r + 1 < reference.size(); ++r) {
    const int a = matched[r];
    const bool scored = a >= 0 && matched[r + 1] == a + 1 && reference[r].end_known;
    const double error = scored ? timeline.segments[size_t(a)].end - reference[r].end : 0;
    if (scored) result.errors.push_back(error);
    if (verbose) {
      std::printf("  %-9s %6s | %-6s ref %.3f", name.c_str(), reference[r].label.c_str(), reference[r + 1].label.c_str(),
                  reference[r].end);
      if (scored) std::printf("  aligned %.3f  error %+4.0f ms\n", timeline.segments[size_t(a)].end, error * 1000);
      else std::printf("  (not scored)\n");
    }
  }
  return result;
}

void print_accuracy_row(const std::string& name, int utterances, const BoundaryErrors& e) {
  std::vector<double> sorted;
  double sum = 0, signed_sum = 0;
  for (double x : e.errors) sorted.push_back(std::abs(x)), sum += std::abs(x), signed_sum += x;
  std::sort(sorted.begin(), sorted.end());
  auto share = [&](double limit) {
    return sorted.empty() ? 0.0 : 100.0 * double(std::upper_bound(sorted.begin(), sorted.end(), limit) - sorted.begin()) / double(sorted.size());
  };
  const double n = sorted.empty() ? 1.0 : double(sorted.size());
  std::printf("| %-34s | %4d | %4zu / %-4zu | %6.1f %% | %6.1f %% | %6.1f ms | %6.1f ms | %+6.1f ms |\n", name.c_str(),
              utterances, sorted.size(), e.reference_boundaries, share(0.020), share(0.050), 1000 * sum / n,
              sorted.empty() ? 0.0 : 1000 * sorted[sorted.size() / 2], 1000 * signed_sum / n);
}

// ---- Speed ---------------------------------------------------------------------------------------------

double cpu_seconds() { return double(std::clock()) / CLOCKS_PER_SEC; }
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
long peak_rss_kib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

struct Utterance {
  Audio audio;
  std::string text;
};

// pocketsphinx-testdata's LibriVox files and their transcripts ("<s> words </s> (file id)").
std::vector<Utterance> librivox(const fs::path& dir) {
  std::vector<Utterance> utterances;
  std::istringstream lines(read_text(dir / "transcription"));
  for (std::string line; std::getline(lines, line);) {
    const auto open = line.rfind('('), close = line.rfind(')');
    if (open == std::string::npos || close < open) continue;
    std::string text = line.substr(0, open);
    for (const char* tag : {"<s>", "</s>"})
      if (auto at = text.find(tag); at != std::string::npos) text.erase(at, std::string(tag).size());
    utterances.push_back({load_audio(dir / (line.substr(open + 1, close - open - 1) + ".wav")), text});
  }
  if (utterances.empty()) throw Error("no utterances in " + (dir / "transcription").string());
  return utterances;
}

void print_speed(Aligner& aligner, const EnglishFrontEnd& english, const std::vector<Utterance>& utterances,
                 const std::string& name, double model_seconds) {
  double audio_seconds = 0, cpu = 0, wall = 0;
  bool flagged = false;
  for (const auto& u : utterances) {
    const Transcript transcript = english.read(u.text);
    const double cpu0 = cpu_seconds(), wall0 = wall_seconds();
    const Timeline timeline = aligner.align(u.audio, transcript);
    cpu += cpu_seconds() - cpu0, wall += wall_seconds() - wall0;
    audio_seconds += u.audio.duration();
    flagged = flagged || timeline.low_confidence;
  }
  std::printf("| %-34s | %5zu | %8.1f s | %7.3f s | %7.3f s | %7.4f | %7.4f | %5.0f MiB | %s |\n", name.c_str(),
              utterances.size(), audio_seconds, model_seconds, cpu, cpu / audio_seconds, wall / audio_seconds,
              double(peak_rss_kib()) / 1024, flagged ? "yes" : "no");
}

// One long utterance: the given ones back to back (with their own pauses) until minutes are reached.
// Peak memory then includes this audio (4 bytes a sample), reserved at once.
Utterance repeated(const std::vector<Utterance>& utterances, double minutes) {
  size_t samples = 0;
  for (const auto& u : utterances) samples += u.audio.samples.size();
  Utterance joined;
  joined.audio.samples.reserve((size_t(minutes * 60 * kAlignSampleRate) / samples + 1) * samples);
  while (joined.audio.duration() < minutes * 60)
    for (const auto& u : utterances) {
      joined.audio.samples.insert(joined.audio.samples.end(), u.audio.samples.begin(), u.audio.samples.end());
      joined.text += u.text + " ";
    }
  return joined;
}

// Confidence of matched pairs against pairs of one utterance's audio and the next one's transcript.
void print_confidence(Aligner& aligner, const EnglishFrontEnd& english, const std::vector<Utterance>& utterances) {
  std::printf("\n| %-34s | %5s | %8s | %8s | %-20s |\n", "confidence (nats per frame)", "pairs", "lowest", "highest",
              "low_confidence/error");
  std::printf("|%s|-------|----------|----------|----------------------|\n", std::string(36, '-').c_str());
  for (const bool matched : {true, false}) {
    double lowest = INFINITY, highest = -INFINITY;
    int flagged = 0, rejected = 0;
    for (size_t i = 0; i < utterances.size(); ++i) {
      const std::string& text = utterances[matched ? i : (i + 1) % utterances.size()].text;
      try {
        const Timeline timeline = aligner.align(utterances[i].audio, english.read(text));
        lowest = std::min(lowest, timeline.confidence), highest = std::max(highest, timeline.confidence);
        flagged += timeline.low_confidence;
      } catch (const Error&) {
        ++rejected;
      }
    }
    std::printf("| %-34s | %5zu | %8.2f | %8.2f | %6d / %-5d        |\n", matched ? "own transcript" : "next utterance's transcript",
                utterances.size(), lowest, highest, flagged, rejected);
  }
}

struct Options {
  fs::path shared_data, librivox, tables;
  double long_minutes = 0;
  bool verbose = false;
  bool japanese_only = false;
};

Options parse_options(int argc, char** argv) {
  Options options{VOCALIP_SHARED_DATA_DEFAULT, "/usr/share/pocketsphinx/test/data/librivox", VOCALIP_BENCH_DATA_DIR};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw Error(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--shared-data") options.shared_data = value();
    else if (arg == "--librivox") options.librivox = value();
    else if (arg == "--long-minutes") options.long_minutes = std::stod(value());
    else if (arg == "--verbose") options.verbose = true;
    else if (arg == "--japanese-only") options.japanese_only = true;
    else throw Error("usage: alignment_accuracy [--shared-data DIR] [--librivox DIR] [--long-minutes N] [--verbose] [--japanese-only]");
  }
  return options;
}

// The English rows of the accuracy table; returns the utterances with their transcripts.
std::vector<Utterance> print_english_accuracy(Aligner& aligner, const EnglishFrontEnd& english, const Options& options) {
  const fs::path emur = options.shared_data / "emuR-ae-andosl";
  const LabelMap emur_map(options.tables / "emur_to_arpabet.tsv", false);
  BoundaryErrors emur_errors;
  std::vector<Utterance> all;
  for (const auto& entry : fs::directory_iterator(emur / "wav")) {
    const std::string id = entry.path().stem().string();
    all.push_back({load_audio(entry.path()), read_text(emur / "txt" / (id + ".txt"))});
    const Timeline timeline = aligner.align(all.back().audio, english.read(all.back().text));
    const auto reference = emur_map.apply(read_esps_lab(emur / "lab" / (id + ".lab"), all.back().audio.duration()), id);
    emur_errors.add(score_boundaries(reference, timeline, id, options.verbose));
  }
  print_accuracy_row("emuR-ae-andosl (hand labels)", int(all.size()), emur_errors);

  const fs::path arctic = options.shared_data / "cmu-arctic";
  const LabelMap arctic_map(options.tables / "arctic_to_arpabet.tsv", true);
  all.push_back({load_audio(arctic / "arctic_a0009.wav"), "He turned sharply, and faced Gregson across the table."});
  const Timeline arctic_timeline = aligner.align(all.back().audio, english.read(all.back().text));
  const auto arctic_reference =
      arctic_map.apply(parse_lab_intervals(read_text(arctic / "arctic_a0009_phone.lab")), "arctic_a0009");
  print_accuracy_row("cmu-arctic a0009 (HTS labels)", 1,
                     score_boundaries(arctic_reference, arctic_timeline, "a0009", options.verbose));
  return all;
}

// ---- Japanese: speech synthesised by Open JTalk -------------------------------------------------------

struct JapaneseText {
  std::string name, text;
};

// The transcripts of ja-speech (not their .reading.txt romanisations), in a fixed order.
std::vector<JapaneseText> ja_speech_texts(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.path().extension() == ".txt" && entry.path().stem().extension() != ".reading") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::vector<JapaneseText> texts;
  for (const auto& file : files) texts.push_back({file.stem().string(), read_text(file)});
  return texts;
}

// One sentence a line (# starts a comment line), named by its number.
std::vector<JapaneseText> sentence_lines(const fs::path& file) {
  std::vector<JapaneseText> sentences;
  std::istringstream lines(read_text(file));
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] != '#') sentences.push_back({"own" + std::to_string(sentences.size() + 1), line});
  return sentences;
}

// Open JTalk's labels laid onto the transcript's phones. Where the transcript has a phone Open JTalk
// lacks, the laid timeline gives it a duration from statistics, which moves the times after it off the
// labels' 5 ms grid: a boundary is known only where its time is one of the labels' own.
std::vector<ReferencePhone> open_jtalk_reference(const Timeline& labels, const Transcript& transcript) {
  std::vector<double> label_ends;
  for (const auto& segment : labels.segments) label_ends.push_back(segment.end);
  auto is_label_boundary = [&](double time) {
    const auto at = std::lower_bound(label_ends.begin(), label_ends.end(), time - 1e-6);
    return at != label_ends.end() && *at <= time + 1e-6;
  };
  std::vector<ReferencePhone> reference;
  for (const auto& segment : timeline_from_open_jtalk_labels(labels, transcript).segments)
    reference.push_back({segment.start, segment.end, segment.phone, {segment.phone}, is_label_boundary(segment.end)});
  return reference;
}

// A folder for the synthesised wavs, removed at the end.
struct ScratchFolder {
  fs::path path = fs::temp_directory_path() / ("vocalip-alignment-accuracy-" + std::to_string(::getpid()));
  ScratchFolder() { fs::create_directories(path); }
  ~ScratchFolder() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

// Open JTalk's duration model breaks down on a breath group far longer than its training sentences
// (fleurs_ja_1837: over 50 morae without a pause, whose last 17 phones last 0.5 s each, closures of stops
// included): such speech is no test of alignment. No phone of ordinary speech lasts this long (a long
// vowel is two phones in Open JTalk's labels).
constexpr double kLongestOpenJTalkPhone = 0.3;

size_t overlong_phones(const Timeline& labels) {
  return size_t(std::count_if(labels.segments.begin(), labels.segments.end(), [](const PhoneSegment& segment) {
    return segment.phone != kPause && segment.end - segment.start > kLongestOpenJTalkPhone;
  }));
}

struct OpenJTalkScores {
  BoundaryErrors errors;
  int utterances = 0;
  std::vector<std::string> left_out;  // one line for each text whose synthesis broke down
};

OpenJTalkScores open_jtalk_scores(Aligner& aligner, const JapaneseFrontEnd& japanese, const std::vector<JapaneseText>& texts,
                                  bool verbose) {
  const ScratchFolder scratch;
  OpenJTalkScores scores;
  for (const JapaneseText& text : texts) {
    const SynthesisedSpeech speech = open_jtalk_speak(text.text, scratch.path / "speech.wav");
    if (const size_t overlong = overlong_phones(speech.labels); overlong > 0) {
      scores.left_out.push_back(text.name + ": left out, Open JTalk made " + std::to_string(overlong) +
                                " phones longer than " + std::to_string(int(kLongestOpenJTalkPhone * 1000)) + " ms");
      continue;
    }
    const Transcript transcript = japanese.read(text.text);
    const Timeline timeline = aligner.align(load_audio(speech.wav), transcript);
    scores.errors.add(score_boundaries(open_jtalk_reference(speech.labels, transcript), timeline, text.name, verbose));
    ++scores.utterances;
  }
  return scores;
}

// Real speech without reference timing: that it aligns, and to what.
void print_real_japanese_sample(Aligner& aligner, const JapaneseFrontEnd& japanese, const fs::path& dir) {
  const Audio audio = load_audio(dir / "sample.wav");
  const Timeline timeline = aligner.align(audio, japanese.read(read_text(dir / "sample.txt")));
  std::printf("\njulius-segkit-sample-ja (real speech, no reference timing): %.2f s aligned, confidence %.2f%s\n ",
              audio.duration(), timeline.confidence, timeline.low_confidence ? " (LOW)" : "");
  for (const auto& segment : timeline.segments) std::printf(" %s %.2f-%.2f", segment.phone.c_str(), segment.start, segment.end);
  std::printf("\n");
}

void print_japanese(Aligner& aligner, const Options& options) {
  if (!open_jtalk_available()) {
    std::printf("| %-34s | Open JTalk or its voice is not installed: skipped |\n", "Japanese (Open JTalk speech)");
    return;
  }
  const JapaneseFrontEnd japanese;
  const OpenJTalkScores real =
      open_jtalk_scores(aligner, japanese, ja_speech_texts(options.shared_data / "ja-speech"), options.verbose);
  print_accuracy_row("Open JTalk: ja-speech texts", real.utterances, real.errors);
  const OpenJTalkScores own =
      open_jtalk_scores(aligner, japanese, sentence_lines(options.tables / "ja_sentences.txt"), options.verbose);
  print_accuracy_row("Open JTalk: own sentences (tuning)", own.utterances, own.errors);
  for (const OpenJTalkScores* scores : {&real, &own})
    for (const std::string& line : scores->left_out) std::printf("\n%s", line.c_str());
  print_real_japanese_sample(aligner, japanese, options.shared_data / "julius-segkit-sample-ja");
}

}  // namespace

int main(int argc, char** argv) try {
  const Options options = parse_options(argc, argv);
  const EnglishFrontEnd english;
  const double load0 = wall_seconds();
  Aligner aligner;
  const double model_seconds = wall_seconds() - load0;

  std::printf("| %-34s | %4s | %-11s | %8s | %8s | %9s | %9s | %9s |\n", "reference", "utts", "scored/all", "<= 20 ms",
              "<= 50 ms", "mean |err|", "median", "mean err (aligned later +)");
  std::printf("|%s|------|-------------|----------|----------|-----------|-----------|-----------|\n",
              std::string(36, '-').c_str());

  std::vector<Utterance> all;  // every utterance with its transcript, for the confidence table
  if (!options.japanese_only) all = print_english_accuracy(aligner, english, options);
  print_japanese(aligner, options);
  if (options.japanese_only) return 0;

  const auto books = librivox(options.librivox);
  all.insert(all.end(), books.begin(), books.end());
  print_confidence(aligner, english, all);

  std::printf("\n| %-34s | %5s | %10s | %9s | %9s | %7s | %7s | %9s | %s |\n", "speed (one core)", "files", "audio",
              "model load", "align CPU", "RTF CPU", "RTF wall", "peak RSS", "flagged");
  std::printf("|%s|-------|------------|-----------|-----------|---------|---------|-----------|---------|\n",
              std::string(36, '-').c_str());
  print_speed(aligner, english, books, "LibriVox (pocketsphinx-testdata)", model_seconds);
  if (options.long_minutes > 0) {
    std::vector<Utterance> long_input;
    long_input.push_back(repeated(books, options.long_minutes));
    print_speed(aligner, english, long_input,
                "LibriVox repeated to " + std::to_string(int(options.long_minutes)) + " min", model_seconds);
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "alignment_accuracy: %s\n", e.what());
  return 1;
}
