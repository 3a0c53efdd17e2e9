#pragma once
// Label files of a phone timeline: HTK/Julius .lab (start end phone, seconds or 100 ns units as VOICEVOX and
// CeVIO write them), Praat TextGrid (phones tier, plus words tier on write), and a JSON timeline.
//
// Reading, all formats:
// - Pause labels (sil silB silE sp pau spn # h# H# <sil>, any case, and the empty label) become "sil";
//   adjacent pauses merge into one. spn (MFA's "spoken noise") has no phones to animate, so it is a pause.
// - English phones may be lower case and carry stress digits (MFA writes AH0); TIMIT/Festival extras map to
//   their CMU ARPAbet equal (ax -> AH, axr -> ER, ix -> IH, dx -> D, ...). Japanese phones are the Open JTalk
//   set; Julius's q (geminate closure) reads as cl.
// - Without a language in the file (JSON has one), it is the language whose phone set reads more of the
//   labels (Japanese vowels are a i u e o, English ones ARPAbet). A tie means only consonants both sets
//   share (k s t n ...): English, unless N stands among lower-case phones, as only Japanese writes it.
// - Gaps between segments of up to 1 ms (rounding) are closed; longer gaps are filled with "sil", so a read
//   timeline covers its span without holes. Overlaps of up to 1 ms are clamped; longer ones are errors.
//
// Writing: .lab in seconds with 7 decimals (the Julius segmentation-kit form: "0.0000000 0.1250000 sil");
// TextGrid in Praat's long text format, tiers "words" and "phones" from 0 to the last end, pauses and gaps
// as empty intervals (consecutive phones of the same word form one word interval); JSON as documented at
// format_labels.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/timeline.h"

namespace vocalip {

enum class LabelFormat { Lab, TextGrid, Json };

// By extension: .lab, .TextGrid (any case), .json. Throws Error naming the supported extensions.
LabelFormat label_format_for(const std::filesystem::path& path);

// JSON: {"version":1,"language":"en"|"ja","duration":S,"confidence":C,"low_confidence":B,
//        "phonemes":[{"start":S,"end":S,"phone":"AH","group":"a","word":"hello"}, ...]}
// duration is the last end; group is lip_group() (derived, ignored on read). Throws Error for an empty
// timeline or a phone outside the language's set.
std::string format_labels(const Timeline& timeline, LabelFormat format);
// Parses labels; the language is taken from the JSON "language" field, or guessed from the phones.
// Throws Error with the line (lab, TextGrid) or the entry (JSON) for malformed input, end <= start, unsorted
// or overlapping segments, unknown phones (naming phone and language), and for an empty file.
Timeline parse_labels(std::string_view text, LabelFormat format);

// Throws Error naming the file; messages of parse_labels are prefixed with the path.
Timeline read_labels(const std::filesystem::path& path);
// Writes atomically: a temporary file next to the target, renamed into place. On any failure the temporary
// file is removed, an existing target is left untouched, and Error says why (missing or unwritable folder).
void write_labels(const Timeline& timeline, const std::filesystem::path& path);

// Raw label files, for tools that map foreign label sets (benchmarks against hand labels) themselves.

// One labelled interval as it stands in a file; a point of a TextGrid point tier has start == end.
struct LabelInterval {
  double start = 0;  // seconds
  double end = 0;    // seconds
  std::string label;
  bool operator==(const LabelInterval&) const = default;
};

struct TextGridTier {
  std::string name;
  bool is_interval_tier = true;  // false: a point tier ("TextTier")
  std::vector<LabelInterval> intervals;
};

// The lines of an HTK/Julius .lab in seconds (unit detected: all-integer times beyond 1e5 are 100 ns units),
// HTS full-context labels reduced to their monophone; labels are not checked. Throws Error for malformed lines.
std::vector<LabelInterval> parse_lab_intervals(std::string_view text);

// Every tier of a Praat TextGrid, long or short text format, UTF-8 or UTF-16 (with byte order mark).
std::vector<TextGridTier> parse_textgrid(std::string_view text);
// The intervals of the tier with this exact name; throws Error listing the tiers if there is none.
std::vector<LabelInterval> parse_textgrid_tier(std::string_view text, std::string_view tier_name);

}  // namespace vocalip
