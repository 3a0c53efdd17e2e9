// Praat TextGrid files, long and short text formats.
//
// Both formats hold the same values in the same order; the long one adds "key =" names and "[n]" indices.
// So one tokenizer keeps only the values (quoted strings, numbers, <flags>) and one reader walks them:
//   "ooTextFile" "TextGrid" xmin xmax <exists> tier-count
//   per tier: class name xmin xmax count, then count x (xmin xmax text) or, for a TextTier, (time mark).
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>

#include "core/error.h"
#include "core/utf8.h"
#include "labels/label_formats.h"

namespace vocalip::label_detail {
namespace {

// Phone and word tiers by name, best first, as MFA, WebMAUS, EMU and hand labellers name them.
constexpr std::array<std::string_view, 8> kPhoneTierNames = {"phones",   "phone",    "phonetic", "phoneme",
                                                             "phonemes", "segments", "segment",  "mau"};
constexpr std::array<std::string_view, 4> kWordTierNames = {"words", "word", "ort", "orthography"};

// Praat writes UTF-16 (with a byte order mark) whenever a label is not plain ASCII.
std::string utf16_to_utf8(std::string_view bytes, bool big_endian) {
  auto unit_at = [&](size_t i) {
    auto high = unsigned(static_cast<unsigned char>(bytes[i])), low = unsigned(static_cast<unsigned char>(bytes[i + 1]));
    return char32_t(big_endian ? (high << 8 | low) : (low << 8 | high));
  };
  std::string out;
  out.reserve(bytes.size() / 2);
  for (size_t i = 0; i + 1 < bytes.size(); i += 2) {
    char32_t code = unit_at(i);
    bool surrogate_pair = code >= 0xD800 && code < 0xDC00 && i + 3 < bytes.size();
    if (surrogate_pair) {
      char32_t next = unit_at(i + 2);
      code = 0x10000 + ((code - 0xD800) << 10) + (next - 0xDC00);
      i += 2;
    }
    append_utf8(out, code);
  }
  return out;
}

std::string decoded_text(std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF")) return std::string(text.substr(3));
  if (text.starts_with("\xFF\xFE")) return utf16_to_utf8(text.substr(2), false);
  if (text.starts_with("\xFE\xFF")) return utf16_to_utf8(text.substr(2), true);
  return std::string(text);
}

struct Token {
  enum Kind { Text, Number, Flag } kind;
  std::string text;
  double number = 0;
  int line = 0;
};

class Tokenizer {
 public:
  explicit Tokenizer(std::string_view text) : text_(text) {}

  std::vector<Token> tokens() {
    std::vector<Token> tokens;
    while (skip_to_value()) tokens.push_back(value());
    return tokens;
  }

 private:
  static bool starts_number(char c) { return std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.'; }
  static bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)); }

  void advance() {
    if (text_[position_] == '\n') ++line_;
    ++position_;
  }

  // Skips white space, key names ("xmin =", "intervals:") and indices ("[3]"); false at the end of the text.
  bool skip_to_value() {
    while (position_ < text_.size()) {
      char c = text_[position_];
      if (c == '"' || c == '<' || starts_number(c)) return true;
      if (c == '[') {
        while (position_ < text_.size() && text_[position_] != ']') advance();
      } else if (!is_space(c)) {
        while (position_ < text_.size() && !is_space(text_[position_]) && text_[position_] != '"' &&
               text_[position_] != '[')
          advance();
        continue;
      }
      if (position_ < text_.size()) advance();
    }
    return false;
  }

  Token value() {
    char c = text_[position_];
    if (c == '"') return quoted();
    if (c == '<') return flag();
    return number();
  }

  // A string literal; "" inside it is one quote. It may span lines.
  Token quoted() {
    Token token{Token::Text, "", 0, line_};
    advance();
    while (true) {
      if (position_ >= text_.size()) throw Error("line " + std::to_string(token.line) + ": unterminated text in quotes");
      if (text_[position_] == '"') {
        advance();
        if (position_ >= text_.size() || text_[position_] != '"') return token;
      }
      token.text += text_[position_];
      advance();
    }
  }

  Token flag() {
    Token token{Token::Flag, "", 0, line_};
    while (position_ < text_.size() && text_[position_] != '>' && !is_space(text_[position_])) token.text += text_[position_++];
    if (position_ < text_.size() && text_[position_] == '>') token.text += text_[position_++];
    return token;
  }

  Token number() {
    Token token{Token::Number, "", 0, line_};
    size_t start = position_;
    while (position_ < text_.size() && !is_space(text_[position_])) ++position_;
    token.text = std::string(text_.substr(start, position_ - start));
    std::string_view digits = token.text;
    if (digits.starts_with('+')) digits.remove_prefix(1);
    auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), token.number);
    if (error != std::errc() || end != digits.data() + digits.size())
      throw Error("line " + std::to_string(line_) + ": '" + token.text + "' is not a number");
    return token;
  }

  std::string_view text_;
  size_t position_ = 0;
  int line_ = 1;
};

// Walks the tokens in file order, naming what it expected when the file is not a TextGrid.
class TokenReader {
 public:
  explicit TokenReader(std::vector<Token> tokens) : tokens_(std::move(tokens)) {}

  const Token& next(Token::Kind kind, const char* what) {
    if (index_ >= tokens_.size())
      throw Error("line " + std::to_string(tokens_.empty() ? 1 : tokens_.back().line) +
                  ": the TextGrid ends early; expected " + what);
    const Token& token = tokens_[index_++];
    if (token.kind != kind) throw Error("line " + std::to_string(token.line) + ": expected " + what + ", found '" + token.text + "'");
    return token;
  }
  double number(const char* what) { return next(Token::Number, what).number; }
  const std::string& text(const char* what) { return next(Token::Text, what).text; }

  size_t count(const char* what) {
    const Token& token = next(Token::Number, what);
    // Range first: converting a double beyond size_t's range is undefined behaviour.
    if (!(token.number >= 0 && token.number < 0x1p53) || token.number != std::floor(token.number))
      throw Error("line " + std::to_string(token.line) + ": " + what + " must be a whole number, found '" + token.text + "'");
    return size_t(token.number);
  }

 private:
  std::vector<Token> tokens_;
  size_t index_ = 0;
};

void read_header(TokenReader& reader) {
  const std::string& file_type = reader.text("File type = \"ooTextFile\"");
  if (file_type == "ooBinaryFile")
    throw Error("binary TextGrids are not supported; in Praat use Save as text file");
  if (!file_type.starts_with("ooTextFile"))
    throw Error("not a Praat text file (File type is '" + file_type + "', expected 'ooTextFile')");
  const std::string& object_class = reader.text("Object class = \"TextGrid\"");
  if (object_class != "TextGrid") throw Error("not a TextGrid (the Praat object class is '" + object_class + "')");
  reader.number("the TextGrid's xmin");
  reader.number("the TextGrid's xmax");
}

SourcedTier read_tier(TokenReader& reader) {
  SourcedTier sourced;
  TextGridTier& tier = sourced.tier;
  const std::string& tier_class = reader.text("a tier class (\"IntervalTier\" or \"TextTier\")");
  if (tier_class != "IntervalTier" && tier_class != "TextTier")
    throw Error("unknown TextGrid tier class '" + tier_class + "'; expected IntervalTier or TextTier");
  tier.is_interval_tier = tier_class == "IntervalTier";
  tier.name = reader.text("the tier name");
  reader.number("the tier's xmin");
  reader.number("the tier's xmax");
  size_t count = reader.count(tier.is_interval_tier ? "the number of intervals" : "the number of points");
  for (size_t i = 0; i < count; ++i) {
    LabelInterval interval;
    interval.start = reader.number(tier.is_interval_tier ? "an interval's xmin" : "a point's time");
    interval.end = tier.is_interval_tier ? reader.number("an interval's xmax") : interval.start;
    const Token& label = reader.next(Token::Text, tier.is_interval_tier ? "an interval's text" : "a point's mark");
    interval.label = label.text;
    sourced.lines.push_back(label.line);
    tier.intervals.push_back(std::move(interval));
  }
  return sourced;
}

std::string tier_role_name(const std::string& name) {
  // MFA names the tiers of each speaker "<speaker> - phones".
  size_t separator = name.rfind(" - ");
  std::string role = separator == std::string::npos ? name : name.substr(separator + 3);
  std::transform(role.begin(), role.end(), role.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return role;
}

template <size_t N>
const SourcedTier* tier_named(const std::vector<SourcedTier>& tiers, const std::array<std::string_view, N>& names) {
  for (std::string_view name : names)
    for (const SourcedTier& tier : tiers)
      if (tier.tier.is_interval_tier && tier_role_name(tier.tier.name) == name) return &tier;
  return nullptr;
}

const SourcedTier& phone_tier(const std::vector<SourcedTier>& tiers) {
  if (const SourcedTier* named = tier_named(tiers, kPhoneTierNames)) return *named;
  const SourcedTier* fullest = nullptr;
  for (const SourcedTier& tier : tiers)
    if (tier.tier.is_interval_tier && (!fullest || tier.tier.intervals.size() > fullest->tier.intervals.size()))
      fullest = &tier;
  if (!fullest) throw Error("the TextGrid has no interval tier to read phones from");
  return *fullest;
}

// Finds the word interval that holds the middle of each phone. Phones come in time order, so a cursor
// that only moves forward makes the whole lookup linear.
class WordLookup {
 public:
  explicit WordLookup(const SourcedTier* words) : words_(words) {}

  std::string word_at(double start, double end) {
    if (!words_) return "";
    const auto& intervals = words_->tier.intervals;
    double middle = (start + end) / 2;
    if (cursor_ < intervals.size() && middle < intervals[cursor_].start) cursor_ = 0;  // out of order: rescan
    while (cursor_ < intervals.size() && intervals[cursor_].end <= middle) ++cursor_;
    bool inside = cursor_ < intervals.size() && intervals[cursor_].start <= middle;
    return inside ? intervals[cursor_].label : "";
  }

 private:
  const SourcedTier* words_;
  size_t cursor_ = 0;
};

// Intervals from xmin to xmax: the labelled ones, with empty intervals in the gaps, adjacent empty ones merged.
std::vector<LabelInterval> covering_intervals(const std::vector<LabelInterval>& labelled, double xmin, double xmax) {
  std::vector<LabelInterval> covered;
  auto add = [&](LabelInterval interval) {
    if (interval.end <= interval.start) return;
    if (!covered.empty() && covered.back().label.empty() && interval.label.empty()) {
      covered.back().end = interval.end;
      return;
    }
    covered.push_back(std::move(interval));
  };
  double time = xmin;
  for (const LabelInterval& interval : labelled) {
    add({time, interval.start, ""});
    add(interval);
    time = interval.end;
  }
  add({time, xmax, ""});
  return covered;
}

std::vector<LabelInterval> word_intervals(const Timeline& timeline) {
  std::vector<LabelInterval> words;
  for (const PhoneSegment& segment : timeline.segments) {
    if (segment.word.empty()) continue;
    bool continues_word = !words.empty() && words.back().label == segment.word && words.back().end == segment.start;
    if (continues_word)
      words.back().end = segment.end;
    else
      words.push_back({segment.start, segment.end, segment.word});
  }
  return words;
}

std::vector<LabelInterval> phone_intervals(const Timeline& timeline) {
  std::vector<LabelInterval> phones;
  for (const PhoneSegment& segment : timeline.segments)
    phones.push_back({segment.start, segment.end, segment.phone == kPause ? "" : segment.phone});
  return phones;
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

void append_tier(std::string& out, int index, const char* name, const std::vector<LabelInterval>& intervals,
                 double xmin, double xmax) {
  out += "    item [" + std::to_string(index) + "]:\n";
  out += "        class = \"IntervalTier\"\n";
  out += "        name = " + quoted(name) + "\n";
  out += "        xmin = " + number_text(xmin) + "\n";
  out += "        xmax = " + number_text(xmax) + "\n";
  out += "        intervals: size = " + std::to_string(intervals.size()) + "\n";
  for (size_t i = 0; i < intervals.size(); ++i) {
    out += "        intervals [" + std::to_string(i + 1) + "]:\n";
    out += "            xmin = " + number_text(intervals[i].start) + "\n";
    out += "            xmax = " + number_text(intervals[i].end) + "\n";
    out += "            text = " + quoted(intervals[i].label) + "\n";
  }
}

}  // namespace

std::vector<SourcedTier> read_textgrid_tiers(std::string_view text) {
  std::string decoded = decoded_text(text);
  TokenReader reader(Tokenizer(decoded).tokens());
  read_header(reader);
  const Token& exists = reader.next(Token::Flag, "tiers? <exists>");
  std::vector<SourcedTier> tiers;
  if (exists.text == "<absent>") return tiers;
  size_t count = reader.count("the number of tiers");
  for (size_t i = 0; i < count; ++i) tiers.push_back(read_tier(reader));
  return tiers;
}

Timeline read_textgrid(std::string_view text) {
  std::vector<SourcedTier> tiers = read_textgrid_tiers(text);
  const SourcedTier& phones = phone_tier(tiers);
  WordLookup words(tier_named(tiers, kWordTierNames));
  std::vector<SourcedInterval> intervals;
  for (size_t i = 0; i < phones.tier.intervals.size(); ++i) {
    const LabelInterval& phone = phones.tier.intervals[i];
    intervals.push_back({phone, "line " + std::to_string(phones.lines[i]) + " (tier '" + phones.tier.name + "')",
                         words.word_at(phone.start, phone.end)});
  }
  if (intervals.empty()) throw Error("the TextGrid's tier '" + phones.tier.name + "' has no intervals");
  return timeline_from_intervals(intervals, std::nullopt);
}

std::string write_textgrid(const Timeline& timeline) {
  double xmin = std::min(0.0, timeline.segments.front().start);
  double xmax = timeline.segments.back().end;
  std::string out = "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n";
  out += "xmin = " + number_text(xmin) + "\n";
  out += "xmax = " + number_text(xmax) + "\n";
  out += "tiers? <exists>\nsize = 2\nitem []:\n";
  append_tier(out, 1, "words", covering_intervals(word_intervals(timeline), xmin, xmax), xmin, xmax);
  append_tier(out, 2, "phones", covering_intervals(phone_intervals(timeline), xmin, xmax), xmin, xmax);
  return out;
}

}  // namespace vocalip::label_detail
